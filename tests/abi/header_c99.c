/* Compiled with -std=c99 -Wall -Wextra -Wpedantic -Werror: the header is pure C99. */
#include "facetrack.h"

int header_c99_uses_every_type(void);
int header_c99_uses_every_type(void) {
  ft_config c;
  ft_frame f;
  ft_state s;
  ft_landmarks l;
  ft_stats st;
  ft_camera_config cc;
  ft_camera_info ci;
  ft_mouse_config mc;
  ft_mouse_event me;
  return (int)(sizeof c + sizeof f + sizeof s + sizeof l + sizeof st + sizeof cc + sizeof ci + sizeof mc +
               sizeof me) + FT_AU_COUNT + FT_LANDMARK_COUNT;
}

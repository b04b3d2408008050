/* A program built against the installed facetrack package. */
#include <stdio.h>

#include <facetrack.h>

int main(void) {
  ft_tracker *t = NULL;
  ft_status s = ft_create(NULL, &t);
  if (ft_version() != FT_VERSION) {
    fprintf(stderr, "header %u != library %u\n", FT_VERSION, ft_version());
    return 1;
  }
  if (s != FT_OK) {
    fprintf(stderr, "ft_create: %s\n", ft_last_error());
    return 1;
  }
  ft_destroy(t);
  printf("consumer ok: facetrack %u.%u.%u\n", FT_VERSION_MAJOR, FT_VERSION_MINOR, FT_VERSION_PATCH);
  return 0;
}

/*
 * minimal.c - the smallest facetrack program: create a tracker, push frames,
 * print the head pose of each one.
 *
 * Frames arrive as a stream of binary PPM images (P6) on stdin or in a file,
 * the format `facetrack decode` writes (ffmpeg writes it too:
 * `ffmpeg -i clip.mp4 -f image2pipe -c:v ppm -`), so this file needs nothing
 * but the C library:
 *
 *     facetrack decode clip.mp4 | ./minimal -
 *
 * Build: cc -std=c99 minimal.c $(pkg-config --cflags --libs facetrack)
 */
#include <stdio.h>
#include <stdlib.h>

#include <facetrack.h>

/* Reads one "P6\n<width> <height>\n255\n<RGB bytes>" frame into *pixels
 * (grown as needed). Returns 1 for a frame, 0 at the end, -1 on bad input. */
static int read_ppm(FILE *in, unsigned char **pixels, size_t *capacity, int *width, int *height) {
  int maxval;
  size_t bytes;
  if (fscanf(in, " P6 %d %d %d", width, height, &maxval) != 3) return feof(in) ? 0 : -1;
  if (fgetc(in) == EOF || *width <= 0 || *height <= 0 || maxval != 255 ||
      *width > FT_MAX_DIMENSION || *height > FT_MAX_DIMENSION)
    return -1;
  bytes = (size_t)*width * (size_t)*height * 3;
  if (bytes > *capacity) {
    unsigned char *grown = realloc(*pixels, bytes);
    if (grown == NULL) return -1;
    *pixels = grown;
    *capacity = bytes;
  }
  return fread(*pixels, 1, bytes, in) == bytes ? 1 : -1;
}

int main(int argc, char **argv) {
  FILE *in = stdin;
  ft_tracker *tracker = NULL;
  ft_frame frame;
  ft_state state;
  unsigned char *pixels = NULL;
  size_t capacity = 0;
  int width, height, got, frames = 0;
  ft_status status;

  if (argc != 2) {
    fprintf(stderr, "usage: %s FRAMES.ppm|-   (a stream of binary PPM frames)\n", argv[0]);
    return 2;
  }
  if (argv[1][0] != '-' && (in = fopen(argv[1], "rb")) == NULL) {
    perror(argv[1]);
    return 1;
  }

  status = ft_create(NULL, &tracker); /* NULL config: every default */
  if (status != FT_OK) {
    fprintf(stderr, "ft_create: %s (%s)\n", ft_last_error(), ft_status_string(status));
    return 1;
  }

  while ((got = read_ppm(in, &pixels, &capacity, &width, &height)) == 1) {
    ft_frame_init(&frame);
    frame.data = pixels;
    frame.width = width;
    frame.height = height;
    frame.stride = width * 3;
    frame.format = FT_PIXEL_RGB24; /* PPM stores R, G, B */
    frame.timestamp_us = 0;        /* 0: the library uses the arrival time */
    status = ft_push_frame(tracker, &frame);
    if (status != FT_OK) {
      fprintf(stderr, "ft_push_frame: %s\n", ft_tracker_error(tracker));
      break;
    }
    state.struct_size = sizeof state; /* only fields this size covers are written */
    if (ft_get_state(tracker, &state) != FT_OK) break;
    if (state.tracking == FT_TRACKING_TRACKING)
      printf("frame %llu: yaw %6.1f pitch %6.1f roll %6.1f deg  t = (%.0f, %.0f, %.0f) mm  jaw %.2f\n",
             (unsigned long long)state.frame_index, state.rotation_deg[0], state.rotation_deg[1],
             state.rotation_deg[2], state.translation_mm[0], state.translation_mm[1],
             state.translation_mm[2], state.au[FT_AU_JAW_DROP]);
    else
      printf("frame %llu: %s\n", (unsigned long long)state.frame_index,
             state.tracking == FT_TRACKING_SEARCHING ? "searching for a face" : "no face model output");
    ++frames;
  }

  ft_destroy(tracker);
  free(pixels);
  if (in != stdin) fclose(in);
  if (got < 0) {
    fprintf(stderr, "bad PPM input after %d frames\n", frames);
    return 1;
  }
  return status == FT_OK && frames > 0 ? 0 : 1;
}

/* Every bad input at the C ABI gets its own status and a message naming the
 * problem, and leaves the outputs untouched. One function per case; ctest runs
 * each case as its own test: test_capi_bad_input <case>. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "facetrack.h"

static int failures = 0;

#define CHECK(cond)                                                        \
  do {                                                                     \
    if (!(cond)) {                                                         \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      failures++;                                                          \
    }                                                                      \
  } while (0)

/* The call failed with `expected` and the thread's message mentions `word`. */
static void expect_status(ft_status got, ft_status expected, const char *word) {
  if (got != expected) {
    fprintf(stderr, "status %d (%s), expected %d (%s); message: %s\n", got, ft_status_string(got), expected,
            ft_status_string(expected), ft_last_error());
    failures++;
    return;
  }
  if (strstr(ft_last_error(), word) == NULL) {
    fprintf(stderr, "message \"%s\" does not mention \"%s\"\n", ft_last_error(), word);
    failures++;
  }
}

static unsigned char pixels[64 * 64 * 4];

static ft_tracker *make_tracker(void) {
  ft_tracker *t = NULL;
  ft_status s = ft_create(NULL, &t);
  if (s != FT_OK) {
    fprintf(stderr, "ft_create failed: %s\n", ft_last_error());
    exit(2);
  }
  return t;
}

static ft_frame good_frame(void) {
  ft_frame f;
  ft_frame_init(&f);
  f.data = pixels;
  f.width = 64;
  f.height = 64;
  f.stride = 64;
  f.format = FT_PIXEL_GRAY8;
  return f;
}

/* Pushes a frame and checks the status, the message, and that the published
 * state did not change (outputs untouched on error). */
static void expect_push_refused(ft_frame f, ft_status expected, const char *word) {
  ft_tracker *t = make_tracker();
  ft_state before, after;
  before.struct_size = after.struct_size = sizeof(ft_state);
  CHECK(ft_get_state(t, &before) == FT_OK);
  expect_status(ft_push_frame(t, &f), expected, word);
  CHECK(strstr(ft_tracker_error(t), word) != NULL);
  CHECK(ft_get_state(t, &after) == FT_OK);
  CHECK(after.frame_index == before.frame_index);
  ft_destroy(t);
}

#define CASE(name) static void case_##name(void)

CASE(create_null_out) { expect_status(ft_create(NULL, NULL), FT_ERR_NULL_POINTER, "out"); }

CASE(create_config_struct_size_zero) {
  ft_config c;
  ft_tracker *t = (ft_tracker *)0x1;
  ft_config_init(&c);
  c.struct_size = 0;
  expect_status(ft_create(&c, &t), FT_ERR_STRUCT_SIZE, "ft_config.struct_size");
  CHECK(t == (ft_tracker *)0x1);
}

CASE(create_bad_ipd) {
  ft_config c;
  ft_tracker *t = NULL;
  ft_config_init(&c);
  c.interpupillary_mm = -4.0f;
  expect_status(ft_create(&c, &t), FT_ERR_INVALID_ARGUMENT, "interpupillary_mm");
  CHECK(t == NULL);
}

CASE(create_nan_focal) {
  ft_config c;
  ft_tracker *t = NULL;
  ft_config_init(&c);
  c.focal_length_px = NAN;
  expect_status(ft_create(&c, &t), FT_ERR_INVALID_ARGUMENT, "focal_length_px");
}

CASE(create_bad_motion_model) {
  ft_config c;
  ft_tracker *t = NULL;
  ft_config_init(&c);
  c.motion_model = 42;
  expect_status(ft_create(&c, &t), FT_ERR_INVALID_ARGUMENT, "motion_model");
}

CASE(create_bad_alpha) {
  ft_config c;
  ft_tracker *t = NULL;
  ft_config_init(&c);
  c.fading_alpha = 0.5f;
  expect_status(ft_create(&c, &t), FT_ERR_INVALID_ARGUMENT, "fading_alpha");
}

CASE(create_bad_threading) {
  ft_config c;
  ft_tracker *t = NULL;
  ft_config_init(&c);
  c.threading = -3;
  expect_status(ft_create(&c, &t), FT_ERR_INVALID_ARGUMENT, "threading");
}

CASE(create_bad_landmark_views) {
  ft_config c;
  ft_tracker *t = NULL;
  ft_config_init(&c);
  if (c.landmark_views != 1) {
    fprintf(stderr, "ft_config_init: landmark_views = %d, expected the default 1\n", (int)c.landmark_views);
    failures++;
  }
  c.landmark_views = 0;
  expect_status(ft_create(&c, &t), FT_ERR_INVALID_ARGUMENT, "landmark_views");
  c.landmark_views = 3;
  expect_status(ft_create(&c, &t), FT_ERR_INVALID_ARGUMENT, "landmark_views");
}

CASE(push_null_tracker) {
  ft_frame f = good_frame();
  expect_status(ft_push_frame(NULL, &f), FT_ERR_NULL_POINTER, "tracker");
}

CASE(push_null_frame) {
  ft_tracker *t = make_tracker();
  expect_status(ft_push_frame(t, NULL), FT_ERR_NULL_POINTER, "ft_frame");
  ft_destroy(t);
}

CASE(push_null_data) {
  ft_frame f = good_frame();
  f.data = NULL;
  expect_push_refused(f, FT_ERR_NULL_POINTER, "data");
}

CASE(push_struct_size_small) {
  ft_frame f = good_frame();
  f.struct_size = 8;
  expect_push_refused(f, FT_ERR_STRUCT_SIZE, "struct_size");
}

CASE(push_zero_width) {
  ft_frame f = good_frame();
  f.width = 0;
  expect_push_refused(f, FT_ERR_BAD_DIMENSIONS, "width");
}

CASE(push_negative_height) {
  ft_frame f = good_frame();
  f.height = -64;
  expect_push_refused(f, FT_ERR_BAD_DIMENSIONS, "height");
}

CASE(push_absurd_size) {
  ft_frame f = good_frame();
  f.width = 100000;
  f.stride = 100000;
  expect_push_refused(f, FT_ERR_BAD_DIMENSIONS, "exceeds");
}

CASE(push_stride_too_small) {
  ft_frame f = good_frame();
  f.format = FT_PIXEL_RGB24;
  f.stride = 64 * 3 - 1;
  expect_push_refused(f, FT_ERR_BAD_STRIDE, "stride");
}

CASE(push_negative_stride) {
  ft_frame f = good_frame();
  f.stride = -64;
  expect_push_refused(f, FT_ERR_BAD_STRIDE, "stride");
}

CASE(push_unknown_format) {
  ft_frame f = good_frame();
  f.format = 99;
  expect_push_refused(f, FT_ERR_UNSUPPORTED_FORMAT, "format");
}

CASE(push_yuyv_odd_width) {
  ft_frame f = good_frame();
  f.format = FT_PIXEL_YUYV;
  f.width = 63;
  f.stride = 128;
  expect_push_refused(f, FT_ERR_BAD_DIMENSIONS, "even width");
}

CASE(push_nv12_odd_height) {
  ft_frame f = good_frame();
  f.format = FT_PIXEL_NV12;
  f.height = 31;
  expect_push_refused(f, FT_ERR_BAD_DIMENSIONS, "even height");
}

CASE(push_i420_odd_width) {
  ft_frame f = good_frame();
  f.format = FT_PIXEL_I420;
  f.width = 31;
  expect_push_refused(f, FT_ERR_BAD_DIMENSIONS, "even width");
}

CASE(get_state_null) {
  ft_tracker *t = make_tracker();
  expect_status(ft_get_state(t, NULL), FT_ERR_NULL_POINTER, "ft_state");
  expect_status(ft_get_state(NULL, NULL), FT_ERR_NULL_POINTER, "tracker");
  ft_destroy(t);
}

CASE(get_state_struct_size_small) {
  ft_tracker *t = make_tracker();
  ft_state s;
  memset(&s, 0xAB, sizeof(s));
  s.struct_size = 4;
  expect_status(ft_get_state(t, &s), FT_ERR_STRUCT_SIZE, "struct_size");
  CHECK(s.frame_index == 0xABABABABABABABABull); /* untouched */
  ft_destroy(t);
}

CASE(push_landmarks_bad_count) {
  ft_tracker *t = make_tracker();
  ft_landmarks lm;
  ft_landmarks_init(&lm);
  lm.image_width = 640;
  lm.image_height = 480;
  lm.count = 5;
  expect_status(ft_push_landmarks(t, &lm), FT_ERR_INVALID_ARGUMENT, "count");
  ft_destroy(t);
}

CASE(push_landmarks_no_image_size) {
  ft_tracker *t = make_tracker();
  ft_landmarks lm;
  ft_landmarks_init(&lm);
  expect_status(ft_push_landmarks(t, &lm), FT_ERR_BAD_DIMENSIONS, "image size");
  ft_destroy(t);
}

CASE(destroy_null) { ft_destroy(NULL); }

CASE(status_strings) {
  ft_status s;
  for (s = -18; s <= 0; s++) CHECK(strcmp(ft_status_string(s), "unknown status") != 0);
  CHECK(strcmp(ft_status_string(12345), "unknown status") == 0);
  CHECK(ft_version() == FT_VERSION);
  CHECK(ft_au_name(FT_AU_JAW_DROP) != NULL && strcmp(ft_au_name(FT_AU_JAW_DROP), "jaw_drop") == 0);
  CHECK(ft_au_name(FT_AU_COUNT) == NULL && ft_au_name(-1) == NULL);
}

CASE(good_frame_accepted) {
  ft_tracker *t = make_tracker();
  ft_frame f = good_frame();
  ft_state s;
  CHECK(ft_push_frame(t, &f) == FT_OK);
  s.struct_size = sizeof(s);
  CHECK(ft_get_state(t, &s) == FT_OK);
  CHECK(s.frame_index == 1);
  ft_destroy(t);
}

struct named_case {
  const char *name;
  void (*run)(void);
};

#define ENTRY(name) {#name, case_##name}
static const struct named_case cases[] = {
    ENTRY(create_null_out),       ENTRY(create_config_struct_size_zero), ENTRY(create_bad_ipd),
    ENTRY(create_nan_focal),      ENTRY(create_bad_motion_model),        ENTRY(create_bad_alpha),
    ENTRY(create_bad_threading),  ENTRY(create_bad_landmark_views),      ENTRY(push_null_tracker),              ENTRY(push_null_frame),
    ENTRY(push_null_data),        ENTRY(push_struct_size_small),         ENTRY(push_zero_width),
    ENTRY(push_negative_height),  ENTRY(push_absurd_size),               ENTRY(push_stride_too_small),
    ENTRY(push_negative_stride),  ENTRY(push_unknown_format),            ENTRY(push_yuyv_odd_width),
    ENTRY(push_nv12_odd_height),  ENTRY(push_i420_odd_width),            ENTRY(get_state_null),
    ENTRY(get_state_struct_size_small), ENTRY(push_landmarks_bad_count), ENTRY(push_landmarks_no_image_size),
    ENTRY(destroy_null),          ENTRY(status_strings),                 ENTRY(good_frame_accepted),
};

int main(int argc, char **argv) {
  size_t i;
  int ran = 0;
  for (i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
    if (argc < 2 || strcmp(argv[1], cases[i].name) == 0) {
      cases[i].run();
      ran++;
    }
  }
  if (ran == 0) {
    fprintf(stderr, "no case named %s\n", argc > 1 ? argv[1] : "");
    return 2;
  }
  return failures == 0 ? 0 : 1;
}

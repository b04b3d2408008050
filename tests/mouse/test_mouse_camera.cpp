// A head mouse on a tracker driven by a camera (the scripted fake camera on the
// tracker's real capture and processing threads): updated after every frame
// without any ft_mouse_update call, and safe to destroy - or to outlive its
// tracker - while frames flow. Labelled tsan.
#include <gtest/gtest.h>

#include <atomic>

#include "../tracker/camera_test_util.h"
#include "facetrack.h"

namespace {

void count(const ft_mouse_event* e, void* user) {
  static_cast<std::atomic<int>*>(user)->fetch_add(e->frozen ? 1 : 1000000);  // no face: frozen
}

ft::FakeCameraScript fast_camera() {
  ft::FakeCameraScript script;
  script.fps = 200;
  return script;
}

TEST(MouseCamera, ACameraUpdatesTheMouseAfterEveryFrame) {
  ft_tracker* t = ft_test::make_tracker();
  ft_mouse* m = nullptr;
  ASSERT_EQ(ft_mouse_create(t, nullptr, &m), FT_OK) << ft_last_error();
  std::atomic<int> events{0};
  ASSERT_EQ(ft_mouse_set_callback(m, count, &events), FT_OK);
  ft_test::start_fake(t, fast_camera());
  // Five frames' updates show the camera drives the mouse; under TSan on a loaded machine a blank
  // frame's full detection takes seconds, so more would only test the machine (17 of 20 came in
  // the 60 s wait on one clean-clone run beside a training job).
  EXPECT_TRUE(ft_test::wait_for([&] { return events.load() >= 5; })) << events.load();
  EXPECT_LT(events.load(), 1000000) << "a blank frame moved the pointer";
  EXPECT_EQ(ft_camera_close(t), FT_OK) << ft_tracker_error(t);
  int after_close = events.load();
  EXPECT_LE(after_close, static_cast<int>(ft_test::stats_of(t).frames_processed));
  ft_mouse_destroy(m);
  ft_destroy(t);
}

TEST(MouseCamera, DestroyingTheTrackerWhileItStreamsDetachesTheMouse) {
  ft_tracker* t = ft_test::make_tracker();
  ft_mouse* m = nullptr;
  ASSERT_EQ(ft_mouse_create(t, nullptr, &m), FT_OK) << ft_last_error();
  std::atomic<int> events{0};
  ft_mouse_set_callback(m, count, &events);
  ft_test::start_fake(t, fast_camera());
  EXPECT_TRUE(ft_test::wait_for([&] { return events.load() >= 5; }));
  ft_destroy(t);  // camera thread stops; the mouse is detached, not freed
  int seen = events.load();
  ft_state s{};
  s.struct_size = sizeof(s);
  EXPECT_EQ(ft_mouse_update(m, &s, nullptr), FT_OK) << ft_mouse_error(m);
  EXPECT_EQ(events.load(), seen + 1);  // only our own update now
  ft_mouse_destroy(m);
}

}  // namespace

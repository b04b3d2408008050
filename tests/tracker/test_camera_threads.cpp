// TSan target (label tsan): the camera's capture thread and processing thread
// run while two more threads call ft_get_state, ft_get_stats and
// ft_camera_get_info in a loop, across a mid-stream unplug and reconnect.
// Every state read must be whole and frame indices must never go back.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "camera_test_util.h"

namespace {

TEST(CameraThreads, ReadersDuringCaptureProcessingAndReconnect) {
  ft_tracker* t = ft_test::make_tracker();
  ft::FakeCameraScript script;
  script.fps = 1000;
  script.unplug_after = 200;
  script.failed_reopens = 2;
  script.drop_every = 7;
  script.capture_delay_us = 1000;
  auto cam = ft_test::start_fake(t, script, /*reconnect_ms=*/10);
  std::atomic<bool> done{false};
  std::atomic<int> bad{0}, backwards{0}, reads{0};
  std::atomic<bool> saw_reconnecting{false};
  auto reader = [&] {
    uint64_t last = 0;
    while (!done.load()) {
      ft_state s;
      s.struct_size = sizeof(s);
      ASSERT_EQ(ft_get_state(t, &s), FT_OK);
      if (s.frame_index < last) backwards++;
      // Fields of one frame agree: a reset state is all zero, a frame's state carries
      // its timestamp and at least the camera's 1 ms capture delay as latency.
      if (s.timestamp_us == 0 ? s.latency_us != 0 : s.latency_us < 1000) bad++;
      if (s.camera_status == FT_CAMERA_RECONNECTING) saw_reconnecting = true;
      if (s.camera_status < FT_CAMERA_NONE || s.camera_status > FT_CAMERA_RECONNECTING) bad++;
      last = s.frame_index;
      ft_stats st;
      st.struct_size = sizeof(st);
      ASSERT_EQ(ft_get_stats(t, &st), FT_OK);
      ft_camera_info info;
      info.struct_size = sizeof(info);
      ASSERT_EQ(ft_camera_get_info(t, &info), FT_OK);
      reads++;
    }
  };
  std::thread r1(reader), r2(reader);
  ASSERT_TRUE(ft_test::wait_for([&] { return cam->delivered.load() >= 600 && cam->opens.load() >= 4; }, 60000));
  done = true;
  r1.join();
  r2.join();
  EXPECT_EQ(ft_camera_close(t), FT_OK);
  EXPECT_EQ(bad.load(), 0);
  EXPECT_EQ(backwards.load(), 0);
  EXPECT_GT(reads.load(), 10);
  EXPECT_TRUE(saw_reconnecting.load());
  ft_destroy(t);
}

TEST(CameraThreads, AsyncPushWhileReading) {
  ft_tracker* t = ft_test::make_tracker(FT_THREADING_ASYNC);
  std::atomic<bool> done{false};
  std::atomic<int> backwards{0};
  auto reader = [&] {
    uint64_t last = 0;
    while (!done.load()) {
      ft_state s = ft_test::state_of(t);
      if (s.frame_index < last) backwards++;
      last = s.frame_index;
      // A render loop reads once per tick; a reader spinning with no pause at
      // all could starve the writer of the publish mutex under TSan.
      std::this_thread::yield();
    }
  };
  std::thread r1(reader), r2(reader);
  std::vector<unsigned char> px(48 * 32, 60);
  for (int i = 1; i <= 3000; ++i) {
    ft_frame f;
    ft_frame_init(&f);
    f.data = px.data();
    f.width = 48;
    f.height = 32;
    f.stride = 48;
    f.format = FT_PIXEL_GRAY8;
    ASSERT_EQ(ft_push_frame(t, &f), FT_OK);
    if (i % 1000 == 0) {
      ASSERT_EQ(ft_reset(t), FT_OK);
    }
  }
  done = true;
  r1.join();
  r2.join();
  EXPECT_EQ(backwards.load(), 0);
  ft_destroy(t);
}

}  // namespace

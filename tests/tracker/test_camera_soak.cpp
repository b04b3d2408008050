// Soak: 100 000 small frames through the camera pipeline and through
// FT_THREADING_ASYNC; resident memory may grow by at most 1 MB after warm-up
// and no file descriptor may leak (also across camera open/close cycles).
// Not timed: tiny frames keep it fast.
#include <gtest/gtest.h>

#include <cstdio>

#include "../capture/process_probe.h"
#include "camera_test_util.h"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define FT_SANITIZED 1  // sanitizer allocators keep freed memory in quarantine
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define FT_SANITIZED 1
#endif
#endif

namespace {

using ft_test::open_fd_count;
using ft_test::rss_kb;

void expect_bounded_growth(long before_kb, long after_kb) {
#ifdef FT_SANITIZED
  (void)before_kb;
  (void)after_kb;
  std::printf("RSS check skipped under a sanitizer (quarantine)\n");
#else
  EXPECT_LE(after_kb - before_kb, 1024) << "RSS grew from " << before_kb << " kB to " << after_kb << " kB";
#endif
}

TEST(CameraSoak, HundredThousandCameraFrames) {
  const uint64_t total = 100000, warmup = 2000;
  int fds_before = open_fd_count();
  ft_tracker* t = ft_test::make_tracker();
  ft::FakeCameraScript script;
  script.width = 32;
  script.height = 24;
  script.drop_every = 50;
  script.unplug_after = static_cast<int64_t>(total / 2);  // one reconnect in the middle
  auto cam = ft_test::start_fake(t, script, /*reconnect_ms=*/10);
  ASSERT_TRUE(ft_test::wait_for([&] { return cam->delivered.load() >= warmup; }, 60000));
  long rss_before = rss_kb();
  ASSERT_TRUE(ft_test::wait_for([&] { return cam->delivered.load() >= total; }, 600000));
  ASSERT_EQ(ft_camera_close(t), FT_OK);
  long rss_after = rss_kb();
  ft_stats st = ft_test::stats_of(t);
  EXPECT_GE(st.frames_processed + st.frames_dropped + 1, cam->delivered.load());
  EXPECT_GT(st.frames_processed, 0u);
  expect_bounded_growth(rss_before, rss_after);
  ft_destroy(t);
  EXPECT_EQ(open_fd_count(), fds_before);
}

TEST(CameraSoak, HundredThousandAsyncFrames) {
  ft_tracker* t = ft_test::make_tracker(FT_THREADING_ASYNC);
  std::vector<unsigned char> px(32 * 24, 70);
  auto push = [&](int n) {
    for (int i = 0; i < n; ++i) {
      ft_frame f;
      ft_frame_init(&f);
      f.data = px.data();
      f.width = 32;
      f.height = 24;
      f.stride = 32;
      f.format = FT_PIXEL_GRAY8;
      ASSERT_EQ(ft_push_frame(t, &f), FT_OK);
    }
  };
  push(2000);
  long rss_before = rss_kb();
  push(98000);
  ASSERT_TRUE(ft_test::wait_for([&] {
    ft_stats s = ft_test::stats_of(t);
    return s.frames_processed + s.frames_dropped == 100000;
  }));
  expect_bounded_growth(rss_before, rss_kb());
  ft_destroy(t);
}

TEST(CameraSoak, OpenCloseCyclesLeakNoFd) {
  ft_tracker* t = ft_test::make_tracker();
  int fds_before = open_fd_count();
  long rss_before = rss_kb();
  for (int i = 0; i < 300; ++i) {
    auto cam = ft_test::start_fake(t, {});
    ASSERT_TRUE(ft_test::wait_for([&] { return cam->delivered.load() >= 3; }));
    ASSERT_EQ(ft_camera_close(t), FT_OK);
  }
  EXPECT_EQ(open_fd_count(), fds_before);
  expect_bounded_growth(rss_before, rss_kb());
  ft_destroy(t);
}

}  // namespace

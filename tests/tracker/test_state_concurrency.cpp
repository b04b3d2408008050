// ft_get_state from other threads while frames are pushed: every state read is
// whole (its fields belong to one frame) and frame indices never go back.
// Run under TSan in `make test` (label tsan).
#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "facetrack.h"

namespace {

TEST(StateConcurrency, ReadersSeeWholeMonotonicStates) {
  ft_tracker* t = nullptr;
  ASSERT_EQ(ft_create(nullptr, &t), FT_OK) << ft_last_error();
  std::vector<unsigned char> pixels(80 * 60, 90);
  std::atomic<bool> done{false};
  std::atomic<int> torn{0}, backwards{0}, reads{0};

  auto reader = [&] {
    uint64_t last = 0;
    while (!done.load()) {
      ft_state s;
      s.struct_size = sizeof(s);
      if (ft_get_state(t, &s) != FT_OK) continue;
      // The writer stamps frame i with timestamp i * 1000: a torn copy breaks it.
      if (s.frame_index != 0 && s.timestamp_us != static_cast<int64_t>(s.frame_index) * 1000) torn++;
      if (s.frame_index < last) backwards++;
      last = s.frame_index;
      reads++;
    }
  };
  std::thread r1(reader), r2(reader);
  while (reads.load() < 2) std::this_thread::yield();  // both readers run before frames flow
  for (int i = 1; i <= 2000; ++i) {
    ft_frame f;
    ft_frame_init(&f);
    f.data = pixels.data();
    f.width = 80;
    f.height = 60;
    f.stride = 80;
    f.format = FT_PIXEL_GRAY8;
    f.timestamp_us = static_cast<int64_t>(i) * 1000;
    ASSERT_EQ(ft_push_frame(t, &f), FT_OK) << ft_last_error();
  }
  done = true;
  r1.join();
  r2.join();
  EXPECT_EQ(torn.load(), 0);
  EXPECT_EQ(backwards.load(), 0);
  EXPECT_GT(reads.load(), 0);
  ft_destroy(t);
}

}  // namespace

// ft_get_state / ft_get_stats honour struct_size both ways (C ABI rule 2) and
// report nothing that was not measured.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstring>
#include <vector>

#include "facetrack.h"

namespace {

struct TrackerDeleter {
  void operator()(ft_tracker* t) const { ft_destroy(t); }
};
using TrackerPtr = std::unique_ptr<ft_tracker, TrackerDeleter>;

TrackerPtr make_tracker() {
  ft_tracker* t = nullptr;
  EXPECT_EQ(ft_create(nullptr, &t), FT_OK) << ft_last_error();
  return TrackerPtr(t);
}

void push_blank_gray(ft_tracker* t, int64_t ts) {
  std::vector<unsigned char> pixels(64 * 48, 128);
  ft_frame f;
  ft_frame_init(&f);
  f.data = pixels.data();
  f.width = 64;
  f.height = 48;
  f.stride = 64;
  f.format = FT_PIXEL_GRAY8;
  f.timestamp_us = ts;
  ASSERT_EQ(ft_push_frame(t, &f), FT_OK) << ft_last_error();
}

TEST(CapiState, NewerCallerStructLargerThanOursKeepsItsTail) {
  auto t = make_tracker();
  push_blank_gray(t.get(), 1000);
  std::vector<unsigned char> buffer(sizeof(ft_state) + 32, 0xCD);
  auto* s = reinterpret_cast<ft_state*>(buffer.data());
  s->struct_size = static_cast<uint32_t>(buffer.size());
  ASSERT_EQ(ft_get_state(t.get(), s), FT_OK);
  EXPECT_EQ(s->struct_size, buffer.size());
  EXPECT_EQ(s->frame_index, 1u);
  EXPECT_EQ(s->timestamp_us, 1000);
  for (size_t i = sizeof(ft_state); i < buffer.size(); ++i) EXPECT_EQ(buffer[i], 0xCD) << "byte " << i;
}

// Callers built against 0.0 (up to shape_registered) and 0.1.0 (up to
// camera_status) get their fields and nothing past them; below 0.0 is refused.
TEST(CapiState, OlderCallerLayoutsStillWork) {
  auto t = make_tracker();
  push_blank_gray(t.get(), 1000);
  auto padded = [](size_t n) { return (n + alignof(ft_state) - 1) / alignof(ft_state) * alignof(ft_state); };
  const size_t v0_0 = padded(offsetof(ft_state, detected));
  const size_t v0_1 = padded(offsetof(ft_state, camera_status) + sizeof(int32_t));
  EXPECT_LT(v0_1, sizeof(ft_state));
  for (size_t size : {v0_0, v0_1}) {
    std::vector<unsigned char> buffer(sizeof(ft_state) + 8, 0xCD);
    auto* s = reinterpret_cast<ft_state*>(buffer.data());
    s->struct_size = static_cast<uint32_t>(size);
    ASSERT_EQ(ft_get_state(t.get(), s), FT_OK) << ft_last_error();
    EXPECT_EQ(s->frame_index, 1u);
    EXPECT_EQ(s->timestamp_us, 1000);
    for (size_t i = size; i < buffer.size(); ++i) ASSERT_EQ(buffer[i], 0xCD) << "size " << size << " byte " << i;
  }
  ft_state small;
  small.struct_size = static_cast<uint32_t>(offsetof(ft_state, detected) - 4);
  EXPECT_EQ(ft_get_state(t.get(), &small), FT_ERR_STRUCT_SIZE);
}

TEST(CapiState, BlankImageReportsNoPoseAndNoLandmarks) {
  auto t = make_tracker();
  push_blank_gray(t.get(), 5);
  ft_state s;
  s.struct_size = sizeof(s);
  ASSERT_EQ(ft_get_state(t.get(), &s), FT_OK);
  EXPECT_NE(s.tracking, FT_TRACKING_TRACKING);
  for (float v : s.rotation_deg) EXPECT_EQ(v, 0.0f);
  for (float v : s.translation_mm) EXPECT_EQ(v, 0.0f);
  for (float v : s.au) EXPECT_EQ(v, 0.0f);
  for (auto& p : s.landmarks) EXPECT_EQ(p[0] + p[1], 0.0f);
  EXPECT_EQ(s.shape_registered, 0);
}

TEST(CapiState, TimestampZeroMeansArrivalTime) {
  auto t = make_tracker();
  push_blank_gray(t.get(), 0);
  ft_state s;
  s.struct_size = sizeof(s);
  ASSERT_EQ(ft_get_state(t.get(), &s), FT_OK);
  EXPECT_GT(s.timestamp_us, 0);
}

TEST(CapiState, StatsCountFrames) {
  auto t = make_tracker();
  for (int i = 1; i <= 3; ++i) push_blank_gray(t.get(), i * 1000);
  ft_stats st;
  st.struct_size = sizeof(st);
  ASSERT_EQ(ft_get_stats(t.get(), &st), FT_OK);
  EXPECT_EQ(st.frames_processed, 3u);
  EXPECT_GE(st.total_ms, 0.0);
}

TEST(CapiState, CallbackSeesEveryPublishedState) {
  auto t = make_tracker();
  std::vector<uint64_t> seen;
  auto cb = [](const ft_state* s, void* user) { static_cast<std::vector<uint64_t>*>(user)->push_back(s->frame_index); };
  ASSERT_EQ(ft_set_state_callback(t.get(), cb, &seen), FT_OK);
  push_blank_gray(t.get(), 10);
  push_blank_gray(t.get(), 20);
  ASSERT_EQ(ft_set_state_callback(t.get(), nullptr, nullptr), FT_OK);
  push_blank_gray(t.get(), 30);
  EXPECT_EQ(seen, (std::vector<uint64_t>{1, 2}));
}

}  // namespace

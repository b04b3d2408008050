// The head mouse against a tracker's processing thread: automatic updates,
// recentring and a callback swap from the app's thread at the same time, then
// destroying the mouse while frames keep coming. Run under TSan (label tsan).
#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "capi/frame_map.h"
#include "capi/handle.h"
#include "facetrack.h"
#include "mouse_script.h"

namespace {

void count(const ft_mouse_event*, void* user) { static_cast<std::atomic<int>*>(user)->fetch_add(1); }

TEST(MouseThreads, AutomaticUpdatesRaceNeitherRecenterNorDestroy) {
  ft_tracker* t = nullptr;
  ASSERT_EQ(ft_create(nullptr, &t), FT_OK);
  t->impl->set_camera_status(ft::CameraStatus::kStreaming);
  std::atomic<bool> stop{false};
  std::atomic<int> calls{0};
  std::thread camera([&] {  // stands in for the capture thread
    ft::test::BlankFrame blank;
    while (!stop) t->impl->push_frame(ft::core_frame(blank.frame));
  });
  for (int round = 0; round < 20; ++round) {
    ft_mouse* m = nullptr;
    ASSERT_EQ(ft_mouse_create(t, nullptr, &m), FT_OK) << ft_last_error();
    ft_mouse_set_callback(m, count, &calls);
    for (int i = 0; i < 50; ++i) ft_mouse_recenter(m);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    ft_mouse_destroy(m);
  }
  stop = true;
  camera.join();
  EXPECT_GT(calls.load(), 0);
  ft_destroy(t);
}

}  // namespace

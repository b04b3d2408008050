// Helpers for the threaded-pipeline tests: a tracker handle with a scripted
// fake camera running on its real capture + processing threads.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include "capi/capi_camera.h"
#include "capture/fake_camera.h"
#include "facetrack.h"

namespace ft_test {

inline ft_tracker* make_tracker(int32_t threading = FT_THREADING_SYNC) {
  ft_config c;
  ft_config_init(&c);
  c.threading = threading;
  ft_tracker* t = nullptr;
  ft_status s = ft_create(&c, &t);
  // Thrown, so the test stops here (gtest reports it) instead of using a NULL handle.
  if (s != FT_OK) throw std::runtime_error(std::string("ft_create failed: ") + ft_last_error());
  return t;
}

using FakeCounters = std::shared_ptr<const ft::FakeCamera::Counters>;

// Starts the fake camera on the tracker (which then owns it); returns its
// counters, valid also after ft_camera_close.
inline FakeCounters start_fake(ft_tracker* t, ft::FakeCameraScript script, int reconnect_ms = 20,
                               int timeout_ms = 200) {
  auto cam = std::make_unique<ft::FakeCamera>(script);
  FakeCounters counters = cam->counters();
  cam->open();
  ft::start_camera(*t, std::move(cam), {reconnect_ms, timeout_ms});
  return counters;
}

inline ft_stats stats_of(ft_tracker* t) {
  ft_stats s;
  s.struct_size = sizeof(s);
  EXPECT_EQ(ft_get_stats(t, &s), FT_OK);
  return s;
}

inline ft_state state_of(ft_tracker* t) {
  ft_state s;
  s.struct_size = sizeof(s);
  EXPECT_EQ(ft_get_state(t, &s), FT_OK);
  return s;
}

inline ft_camera_info info_of(ft_tracker* t) {
  ft_camera_info i;
  i.struct_size = sizeof(i);
  EXPECT_EQ(ft_camera_get_info(t, &i), FT_OK) << ft_last_error();
  return i;
}

// Polls until pred() holds; false after timeout (tests then fail with context).
// The timeout only guards against a hang (a passing wait returns as soon as the
// predicate holds): under TSan with the suite running in parallel, a frame whose
// detection cycle runs the CNN detector can take a second or more.
inline bool wait_for(const std::function<bool()>& pred, int timeout_ms = 60000) {
  auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return pred();
}

}  // namespace ft_test

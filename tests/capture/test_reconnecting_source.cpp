// ft::ReconnectingSource over the scripted fake camera: an unplug mid-stream is
// ridden out (frames resume, the callback hears the loss and the return, open()
// is retried the scripted number of times), and a camera that stays away ends
// the wait with the last error once the bound or a stop request says so.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "capture/fake_camera.h"
#include "capture/reconnecting_source.h"
#include "common/error.h"

namespace {

using ft::ReconnectEvent;
using ft::ReconnectNotice;

// Records every notice and every requested sleep; sleeps for no real time.
// stop_after_sleeps >= 0 makes that many sleeps succeed, the next one asks to stop.
struct Harness {
  explicit Harness(ft::FakeCameraScript script, ft::ReconnectPolicy policy = {10, -1}, int stop_after_sleeps = -1) {
    auto fake = std::make_unique<ft::FakeCamera>(script);
    camera = fake.get();
    source = std::make_unique<ft::ReconnectingSource>(
        std::move(fake), policy, [this](const ReconnectNotice& n) { notices.push_back(n); },
        [this, stop_after_sleeps](int ms) {
          if (stop_after_sleeps >= 0 && static_cast<int>(sleeps.size()) == stop_after_sleeps) return false;
          sleeps.push_back(ms);
          return true;
        });
  }
  ft::FakeCamera* camera = nullptr;  // owned by source
  std::unique_ptr<ft::ReconnectingSource> source;
  std::vector<ReconnectNotice> notices;
  std::vector<int> sleeps;
};

// The fake writes the 1-based delivery count into the first pixel row.
uint64_t frame_number(const ft::CapturedFrame& f) {
  uint64_t k = 0;
  for (int i = 0; i < 8; ++i) k |= static_cast<uint64_t>(f.storage.at<uint8_t>(0, i)) << (8 * i);
  return k;
}

ft::Status grab_status(ft::ReconnectingSource& source) {
  ft::CapturedFrame f;
  try {
    source.grab(f, 50);
  } catch (const ft::Error& e) {
    return e.status();
  }
  return ft::Status::kOk;
}

TEST(CaptureReconnect, FramesResumeAfterUnplugAndCallbackSeesBothEnds) {
  ft::FakeCameraScript script;
  script.unplug_after = 5;
  script.failed_reopens = 3;
  Harness h(script);
  h.source->open();
  ft::CapturedFrame f;
  int64_t last_us = 0;
  for (uint64_t k = 1; k <= 12; ++k) {
    ASSERT_NO_THROW(h.source->grab(f, 50)) << "frame " << k;
    EXPECT_EQ(frame_number(f), k);  // no frame lost or repeated across the outage
    EXPECT_GE(f.frame.timestamp_us, last_us) << "frame " << k;
    last_us = f.frame.timestamp_us;
  }
  EXPECT_EQ(h.camera->opens(), 1 + 3 + 1);  // first open, three failed retries, the successful one
  EXPECT_EQ(h.camera->closes(), 1);         // closed at the unplug
  EXPECT_EQ(h.sleeps, std::vector<int>(4, 10));
  EXPECT_EQ(h.source->reconnects(), 1);
  ASSERT_EQ(h.notices.size(), 2u);
  EXPECT_EQ(h.notices[0].event, ReconnectEvent::kLost);
  EXPECT_EQ(h.notices[0].status, ft::Status::kDeviceGone);
  EXPECT_NE(h.notices[0].message.find("unplugged"), std::string::npos) << h.notices[0].message;
  EXPECT_EQ(h.notices[1].event, ReconnectEvent::kReconnected);
  EXPECT_EQ(h.notices[1].status, ft::Status::kOk);
  EXPECT_EQ(h.notices[1].attempts, 4);
  EXPECT_EQ(h.notices[1].message, h.camera->name());
}

TEST(CaptureReconnect, ImmediateReopenTakesOneAttempt) {
  ft::FakeCameraScript script;
  script.unplug_after = 2;
  Harness h(script);
  h.source->open();
  ft::CapturedFrame f;
  for (int i = 0; i < 4; ++i) h.source->grab(f, 50);
  EXPECT_EQ(frame_number(f), 4u);
  EXPECT_EQ(h.camera->opens(), 2);
  ASSERT_EQ(h.notices.size(), 2u);
  EXPECT_EQ(h.notices[1].attempts, 1);
}

TEST(CaptureReconnect, PermanentUnplugGivesUpAfterMaxWaitWithLastError) {
  ft::FakeCameraScript script;
  script.unplug_after = 3;
  script.failed_reopens = 1000;  // never comes back
  Harness h(script, {10, 50});
  h.source->open();
  ft::CapturedFrame f;
  for (int i = 0; i < 3; ++i) h.source->grab(f, 50);
  EXPECT_EQ(grab_status(*h.source), ft::Status::kNotFound);  // the last failed open(), as the fake scripts it
  EXPECT_EQ(h.camera->opens(), 1 + 5);                   // 50 ms of 10 ms intervals
  EXPECT_EQ(h.sleeps.size(), 5u);
  ASSERT_EQ(h.notices.size(), 1u);
  EXPECT_EQ(h.notices[0].event, ReconnectEvent::kLost);
  EXPECT_EQ(h.source->reconnects(), 0);
}

TEST(CaptureReconnect, ZeroWaitRethrowsTheGrabFaultWithoutRetrying) {
  ft::FakeCameraScript script;
  script.unplug_after = 1;
  Harness h(script, {10, 0});
  h.source->open();
  ft::CapturedFrame f;
  h.source->grab(f, 50);
  EXPECT_EQ(grab_status(*h.source), ft::Status::kDeviceGone);
  EXPECT_EQ(h.camera->opens(), 1);
  EXPECT_EQ(h.camera->closes(), 1);
  EXPECT_TRUE(h.sleeps.empty());
}

TEST(CaptureReconnect, StopRequestEndsTheWait) {
  ft::FakeCameraScript script;
  script.unplug_after = 0;
  script.failed_reopens = 1000;
  Harness h(script, {10, -1}, /*stop_after_sleeps=*/2);
  h.source->open();
  EXPECT_EQ(grab_status(*h.source), ft::Status::kNotFound);
  EXPECT_EQ(h.camera->opens(), 1 + 2);  // two retries, then the sleeper said stop
  EXPECT_EQ(h.sleeps.size(), 2u);
}

TEST(CaptureReconnect, TimeoutPassesThroughWithoutReopening) {
  ft::FakeCameraScript script;
  script.timeout_after = 2;
  Harness h(script);
  h.source->open();
  ft::CapturedFrame f;
  h.source->grab(f, 1);
  h.source->grab(f, 1);
  EXPECT_EQ(grab_status(*h.source), ft::Status::kTimeout);
  EXPECT_EQ(grab_status(*h.source), ft::Status::kOk);  // the stream goes on
  EXPECT_EQ(h.camera->opens(), 1);
  EXPECT_EQ(h.camera->closes(), 0);
  EXPECT_TRUE(h.notices.empty());
}

TEST(CaptureReconnect, OpenFailureAtStartIsNotRetried) {
  ft::FakeCameraScript script;
  script.open_error = ft::Status::kBusy;
  Harness h(script);
  try {
    h.source->open();
    FAIL() << "open() should throw";
  } catch (const ft::Error& e) {
    EXPECT_EQ(e.status(), ft::Status::kBusy);
  }
  EXPECT_EQ(h.camera->opens(), 1);
  EXPECT_EQ(grab_status(*h.source), ft::Status::kWrongState);  // grab() before open(): a caller bug, passed through
  EXPECT_EQ(h.camera->opens(), 1);
  EXPECT_TRUE(h.sleeps.empty());
}

TEST(CaptureReconnect, DefaultSleeperRetriesOnTheSteadyClock) {
  ft::FakeCameraScript script;
  script.unplug_after = 1;
  script.failed_reopens = 2;
  auto fake = std::make_unique<ft::FakeCamera>(script);
  auto counters = fake->counters();
  ft::ReconnectingSource source(std::move(fake), {1, -1});
  source.open();
  ft::CapturedFrame f;
  source.grab(f, 50);
  source.grab(f, 50);
  EXPECT_EQ(frame_number(f), 2u);
  EXPECT_EQ(counters->opens.load(), 1 + 2 + 1);
}

TEST(CaptureReconnect, RejectsBadArguments) {
  EXPECT_THROW(ft::ReconnectingSource(nullptr, {}), ft::Error);
  EXPECT_THROW(ft::ReconnectingSource(std::make_unique<ft::FakeCamera>(ft::FakeCameraScript{}), {0, -1}), ft::Error);
}

}  // namespace

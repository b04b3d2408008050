// ft::FakeCamera - a scripted FrameSource that behaves like a webcam.
//
// Represents: a camera for tests and for trying the threaded pipeline on a
// machine without one. It paces frames at a frame rate (or as fast as asked
// with fps = 0), stamps them on the steady clock with a simulated exposure
// delay, loses frames on a schedule (sequence gaps, counted as skipped), times
// out once on request, and can be unplugged mid-stream: grab() then throws
// Status::kDeviceGone and a number of open() calls fail with Status::kNotFound
// before the device comes back.
// Requires: open() before grab(), like a real camera.
// Promises: frame k (1-based delivery count) is a GRAY8 image whose first pixel
// row holds k's low bytes, so tests can tell frames apart.
// Thread safety: grab/open/close from one thread; the counters are atomics that
// any thread may read.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>

#include "common/status.h"
#include "capture/frame_source.h"

namespace ft {

struct FakeCameraScript {
  int width = 64, height = 48;
  float fps = 0.0f;                 // 0 = no pacing
  int64_t capture_delay_us = 0;     // timestamps lie this far in the past (exposure + USB)
  int64_t unplug_after = -1;        // delivered frames before grab() reports the unplug; -1 = never
  int failed_reopens = 0;           // open() calls that fail after the unplug
  int drop_every = 0;               // every Nth device frame is lost; 0 = none
  int64_t timeout_after = -1;       // one grab() times out after this many delivered frames
  Status open_error = Status::kOk;     // every open() fails with this status (a missing/busy device)
};

class FakeCamera : public FrameSource {
 public:
  explicit FakeCamera(FakeCameraScript script);

  void open() override;
  void close() override;
  void grab(CapturedFrame& out, int timeout_ms) override;
  CameraMode mode() const override;
  std::string name() const override { return "facetrack fake camera"; }

  // What the camera did; shared so a test can still read it after the pipeline
  // that owns the camera has destroyed it.
  struct Counters {
    std::atomic<uint64_t> delivered{0};
    std::atomic<int> opens{0}, closes{0};
  };
  std::shared_ptr<const Counters> counters() const { return counters_; }
  uint64_t delivered() const { return counters_->delivered.load(); }
  int opens() const { return counters_->opens.load(); }
  int closes() const { return counters_->closes.load(); }

 private:
  void pace();

  FakeCameraScript script_;
  bool open_ = false;
  bool unplugged_ = false;
  bool timed_out_ = false;
  int reopen_failures_left_ = 0;
  uint64_t sequence_ = 0;
  int64_t next_frame_us_ = 0;
  std::shared_ptr<Counters> counters_ = std::make_shared<Counters>();
};

}  // namespace ft

#include "capture/fake_camera.h"

#include <linux/videodev2.h>

#include <chrono>
#include <thread>

#include "common/clock.h"
#include "common/error.h"

namespace ft {

FakeCamera::FakeCamera(FakeCameraScript script) : script_(script) {}

CameraMode FakeCamera::mode() const {
  return {V4L2_PIX_FMT_YUYV, script_.width, script_.height, script_.fps};
}

void FakeCamera::open() {
  counters_->opens++;
  if (script_.open_error != Status::kOk) throw Error(script_.open_error, "fake camera: scripted open failure");
  if (unplugged_) {
    if (reopen_failures_left_ > 0) {
      --reopen_failures_left_;
      throw Error(Status::kNotFound, "fake camera: still unplugged");
    }
    unplugged_ = false;
  }
  open_ = true;
  next_frame_us_ = steady_clock_us();
}

void FakeCamera::close() {
  if (!open_) return;
  open_ = false;
  counters_->closes++;
}

void FakeCamera::pace() {
  if (script_.fps <= 0.0f) return;
  int64_t now = steady_clock_us();
  if (next_frame_us_ > now) std::this_thread::sleep_for(std::chrono::microseconds(next_frame_us_ - now));
  next_frame_us_ += static_cast<int64_t>(1e6f / script_.fps);
}

void FakeCamera::grab(CapturedFrame& out, int timeout_ms) {
  if (!open_) throw Error(Status::kWrongState, "fake camera: grab() before open()");
  uint64_t done = counters_->delivered.load();
  if (script_.unplug_after >= 0 && !unplugged_ && done == static_cast<uint64_t>(script_.unplug_after)) {
    unplugged_ = true;
    script_.unplug_after = -1;  // one unplug per script
    reopen_failures_left_ = script_.failed_reopens;
    throw Error(Status::kDeviceGone, "fake camera: unplugged");
  }
  if (script_.timeout_after >= 0 && !timed_out_ && done == static_cast<uint64_t>(script_.timeout_after)) {
    timed_out_ = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(timeout_ms));
    throw Error(Status::kTimeout, "fake camera: scripted timeout");
  }
  pace();
  uint32_t skipped = 0;
  ++sequence_;
  if (script_.drop_every > 0 && sequence_ % static_cast<uint64_t>(script_.drop_every) == 0) {
    ++sequence_;  // that frame never reached us: a gap in the sequence
    ++skipped;
  }
  out.storage.create(script_.height, script_.width, CV_8UC1);
  out.storage.setTo(cv::Scalar(100));
  uint64_t k = done + 1;
  for (int i = 0; i < 8 && i < script_.width; ++i)
    out.storage.at<uint8_t>(0, i) = static_cast<uint8_t>((k >> (8 * i)) & 0xFF);
  out.set_view(PixelFormat::kGray8, steady_clock_us() - script_.capture_delay_us);
  out.sequence = sequence_;
  out.skipped = skipped;
  counters_->delivered++;
}

}  // namespace ft

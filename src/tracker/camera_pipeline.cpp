#include "tracker/camera_pipeline.h"

#include <algorithm>
#include <chrono>

#include "common/error.h"

namespace ft {

namespace {

// Grabs wait at most this long so that a stop request is seen quickly; a real
// timeout is only declared after timing.timeout_ms of such slices.
constexpr int kPollSliceMs = 100;

}  // namespace

CameraPipeline::CameraPipeline(Tracker& tracker, std::unique_ptr<FrameSource> source, CameraTiming timing)
    : tracker_(tracker), source_(std::move(source)), timing_(timing), worker_(tracker) {
  report_.mode = source_->mode();
  report_.card = source_->name();
  tracker_.set_camera_status(CameraStatus::kStreaming);
  capture_thread_ = std::thread([this] { capture_loop(); });
}

CameraPipeline::~CameraPipeline() {
  {
    std::lock_guard<std::mutex> lock(stop_mutex_);
    stop_ = true;
  }
  stop_cv_.notify_all();
  capture_thread_.join();
  source_->close();
  tracker_.set_camera_status(CameraStatus::kNone);
  // worker_ is destroyed after this body: its thread ends before the tracker is touched again.
}

CameraReport CameraPipeline::report() const {
  std::lock_guard<std::mutex> lock(report_mutex_);
  return report_;
}

bool CameraPipeline::sleep_unless_stopped(int ms) {
  std::unique_lock<std::mutex> lock(stop_mutex_);
  return !stop_cv_.wait_for(lock, std::chrono::milliseconds(ms), [this] { return stop_; });
}

void CameraPipeline::record_fault(Status status, const std::string& message) {
  std::lock_guard<std::mutex> lock(report_mutex_);
  report_.last_fault = status;
  report_.fault_message = message;
  if (status == Status::kTimeout) report_.timeouts++;
}

void CameraPipeline::set_status(CameraStatus status) {
  {
    std::lock_guard<std::mutex> lock(report_mutex_);
    report_.status = status;
  }
  tracker_.set_camera_status(status);
}

void CameraPipeline::grab_one(CapturedFrame& frame, int& waited_ms) {
  int slice = std::min(kPollSliceMs, timing_.timeout_ms);
  try {
    source_->grab(frame, slice);
  } catch (const Error& e) {
    if (e.status() != Status::kTimeout) throw;
    waited_ms += slice;
    if (waited_ms >= timing_.timeout_ms) {
      record_fault(Status::kTimeout, e.what());
      waited_ms = 0;
    }
    return;
  }
  waited_ms = 0;
  {
    std::lock_guard<std::mutex> lock(report_mutex_);
    report_.frames_captured++;
  }
  worker_.submit(frame);
}

void CameraPipeline::reconnect() {
  source_->close();
  // The tracked face belongs to the old stream; the state shows the camera gone.
  // A frame still waiting is dropped first, and the reset waits for one in flight,
  // so nothing from the old stream is published after it.
  worker_.discard_pending();
  worker_.exclusive([](Tracker& t) { t.reset(); });
  set_status(CameraStatus::kReconnecting);
  while (sleep_unless_stopped(timing_.reconnect_interval_ms)) {
    try {
      source_->open();
    } catch (const Error& e) {
      record_fault(e.status(), e.what());
      continue;
    } catch (const std::exception& e) {
      record_fault(Status::kDevice, e.what());
      continue;
    }
    {
      std::lock_guard<std::mutex> lock(report_mutex_);
      report_.reconnects++;
      report_.mode = source_->mode();
      report_.card = source_->name();
    }
    set_status(CameraStatus::kStreaming);
    return;
  }
}

void CameraPipeline::capture_loop() {
  CapturedFrame frame;
  int waited_ms = 0;
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(stop_mutex_);
      if (stop_) return;
    }
    try {
      grab_one(frame, waited_ms);
    } catch (const Error& e) {
      record_fault(e.status(), e.what());
      reconnect();
    } catch (const std::exception& e) {
      record_fault(Status::kDevice, e.what());
      reconnect();
    }
  }
}

}  // namespace ft

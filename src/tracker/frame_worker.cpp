#include "tracker/frame_worker.h"

#include <cstring>
#include <exception>

#include "common/clock.h"
#include "common/error.h"
#include "image/gray_image.h"

namespace ft {

FrameWorker::FrameWorker(Tracker& tracker) : tracker_(tracker), thread_([this] { run(); }) {}

FrameWorker::~FrameWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void FrameWorker::submit(CapturedFrame& frame) {
  uint64_t dropped = frame.skipped;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (has_pending_) ++dropped;  // the waiting frame never gets processed: the newest wins
    std::swap(pending_, frame);
    has_pending_ = true;
  }
  wake_.notify_one();
  if (dropped > 0) tracker_.count_dropped(dropped);
}

void FrameWorker::submit_copy(const Frame& frame) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (deferred_status_ != Status::kOk) {
      Error e(deferred_status_, "processing an earlier frame failed: " + deferred_error_);
      deferred_status_ = Status::kOk;
      deferred_error_.clear();
      throw e;
    }
  }
  validate_frame(frame);
  size_t bytes = frame_byte_size(frame);
  spare_.storage.create(1, static_cast<int>(bytes), CV_8UC1);  // reuses the buffer when the size repeats
  std::memcpy(spare_.storage.data, frame.data, bytes);
  spare_.frame = frame;
  spare_.frame.data = spare_.storage.data;
  if (spare_.frame.timestamp_us == 0) {
    // Arrival time, kept strictly increasing: the kernel refuses repeated timestamps.
    int64_t now = steady_clock_us();
    spare_.frame.timestamp_us = now > last_arrival_us_ ? now : last_arrival_us_ + 1;
    last_arrival_us_ = spare_.frame.timestamp_us;
  }
  spare_.skipped = 0;
  submit(spare_);
}

void FrameWorker::wait_idle() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [this] { return (!has_pending_ && !busy_) || stop_; });
}

void FrameWorker::discard_pending() {
  bool dropped;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    dropped = has_pending_;
    has_pending_ = false;
    if (!busy_) idle_.notify_all();
  }
  if (dropped) tracker_.count_dropped(1);
}

void FrameWorker::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return has_pending_ || stop_; });
    if (stop_) break;
    std::swap(current_, pending_);
    has_pending_ = false;
    busy_ = true;
    lock.unlock();
    process(current_);
    lock.lock();
    busy_ = false;
    if (!has_pending_) idle_.notify_all();
  }
  busy_ = false;
  idle_.notify_all();
}

void FrameWorker::process(CapturedFrame& frame) {
  Status status = Status::kOk;
  std::string message;
  try {
    std::lock_guard<std::mutex> lock(tracker_mutex_);
    tracker_.push_frame(frame.frame);
  } catch (const Error& e) {
    status = e.status();
    message = e.what();
  } catch (const std::bad_alloc&) {
    status = Status::kOutOfMemory;
    message = "out of memory while processing a frame";
  } catch (const std::exception& e) {
    status = Status::kInternal;
    message = e.what();
  } catch (...) {
    status = Status::kInternal;
    message = "unknown exception while processing a frame";
  }
  if (status == Status::kOk) return;
  std::lock_guard<std::mutex> lock(mutex_);
  deferred_status_ = status;
  deferred_error_ = message;
}

}  // namespace ft

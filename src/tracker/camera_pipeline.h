// ft::CameraPipeline - the tracker's own capture + processing threads while a
// camera is open.
//
// Represents: a FrameSource read by a capture thread that hands every frame to
// a FrameWorker (the processing thread) around one ft::Tracker. The newest
// frame always wins. Faults do not end the stream: a timeout is recorded and
// waiting goes on; an unplug (or any other device failure) sets the camera
// status to CameraStatus::kReconnecting in the published state, resets the tracker
// (the face it tracked is stale) and retries open() every
// reconnect_interval_ms until the device is back.
// Requires: a source that is already open (so the caller gets open errors
// synchronously); the Tracker outlives the pipeline.
// Promises: the destructor stops both threads within about one poll slice
// (100 ms) and closes the source.
// Thread safety: report() and worker() from any thread; construction and
// destruction from the thread that owns the tracker handle.
#pragma once

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "common/status.h"
#include "capture/frame_source.h"
#include "tracker/frame_worker.h"
#include "tracker/tracker.h"

namespace ft {

struct CameraTiming {
  int reconnect_interval_ms = 1000;
  int timeout_ms = 2000;
};

// A snapshot of the capture side, for ft_camera_get_info.
struct CameraReport {
  CameraMode mode;
  std::string card;
  CameraStatus status = CameraStatus::kStreaming;
  uint64_t frames_captured = 0;
  uint32_t reconnects = 0;
  uint64_t timeouts = 0;
  Status last_fault = Status::kOk;          // latest capture fault, Status::kOk if none
  std::string fault_message;
};

class CameraPipeline {
 public:
  CameraPipeline(Tracker& tracker, std::unique_ptr<FrameSource> source, CameraTiming timing);
  ~CameraPipeline();
  CameraPipeline(const CameraPipeline&) = delete;
  CameraPipeline& operator=(const CameraPipeline&) = delete;

  CameraReport report() const;
  FrameWorker& worker() { return worker_; }

 private:
  void capture_loop();
  void grab_one(CapturedFrame& frame, int& waited_ms);
  void reconnect();
  void record_fault(Status status, const std::string& message);
  void set_status(CameraStatus status);
  bool sleep_unless_stopped(int ms);  // false when asked to stop

  Tracker& tracker_;
  std::unique_ptr<FrameSource> source_;
  CameraTiming timing_;
  FrameWorker worker_;

  mutable std::mutex report_mutex_;  // guards report_ (copies only)
  CameraReport report_;

  std::mutex stop_mutex_;
  std::condition_variable stop_cv_;
  bool stop_ = false;
  std::thread capture_thread_;  // last: starts once everything above exists
};

}  // namespace ft

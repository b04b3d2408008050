// ft::ReconnectingSource - a FrameSource that rides out an unplugged camera.
//
// Represents: another FrameSource (a V4l2Camera, a FakeCamera) wrapped so that
// a grab() fault closes it, waits, re-opens it and grabs again, instead of
// ending the caller's loop. It is the single-threaded counterpart of
// CameraPipeline::reconnect, for callers such as the CLI that grab in their own
// loop.
// Requires: a non-null inner source; open() (which is not retried: a camera
// that is missing at start is the caller's error) before grab();
// policy.retry_interval_ms > 0.
// Promises: grab() returns a frame or throws. Status::kTimeout and
// Status::kWrongState pass through untouched (the device may still recover, or
// the caller forgot open()). Any other ft::Error (Status::kDeviceGone, ...)
// closes the inner source, reports kLost with its status and message, then
// calls sleep(retry_interval_ms) and inner open() in turn until open() succeeds
// (reports kReconnected with the number of open() attempts, then grabs again),
// sleep() returns false (a stop request), or policy.max_wait_ms of retry
// intervals have been slept; the last two rethrow the last error seen (the
// last failed open(), or the grab fault when no open() was tried). Frames keep
// the inner source's timestamps, so a steady-clock source stays monotonic
// across a reconnect. Exceptions other than ft::Error pass through.
// Thread safety: as FrameSource (one capture thread). The callback and the
// sleeper run on that thread, inside grab().
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "capture/frame_source.h"
#include "common/error.h"

namespace ft {

struct ReconnectPolicy {
  int retry_interval_ms = 1000;  // sleep before each open() attempt
  int64_t max_wait_ms = -1;      // give up after sleeping this long in one outage; -1 = never
};

enum class ReconnectEvent { kLost, kReconnected };

struct ReconnectNotice {
  ReconnectEvent event = ReconnectEvent::kLost;
  Status status = Status::kOk;  // kLost: the grab fault; kReconnected: Status::kOk
  std::string message;       // kLost: the fault's message; kReconnected: the source's name()
  int attempts = 0;          // kReconnected: open() calls this outage took, the successful one included
};

class ReconnectingSource : public FrameSource {
 public:
  using Callback = std::function<void(const ReconnectNotice&)>;
  // Sleeps about ms milliseconds; returns false to stop retrying.
  using Sleeper = std::function<bool(int ms)>;

  // An empty sleeper sleeps on the steady clock and never asks to stop.
  ReconnectingSource(std::unique_ptr<FrameSource> inner, ReconnectPolicy policy, Callback on_event = {},
                     Sleeper sleep = {});

  void open() override { inner_->open(); }
  void close() override { inner_->close(); }
  void grab(CapturedFrame& out, int timeout_ms) override;
  CameraMode mode() const override { return inner_->mode(); }
  std::string name() const override { return inner_->name(); }

  FrameSource& inner() { return *inner_; }
  const FrameSource& inner() const { return *inner_; }
  int reconnects() const { return reconnects_; }  // outages survived so far

 private:
  void reconnect(const Error& fault);
  void notify(ReconnectEvent event, Status status, const std::string& message, int attempts);

  std::unique_ptr<FrameSource> inner_;
  ReconnectPolicy policy_;
  Callback on_event_;
  Sleeper sleep_;
  int reconnects_ = 0;
};

}  // namespace ft

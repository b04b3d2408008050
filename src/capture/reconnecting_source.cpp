#include "capture/reconnecting_source.h"

#include <chrono>
#include <thread>
#include <utility>

#include "common/error.h"

namespace ft {

namespace {

bool sleep_on_steady_clock(int ms) {
  std::this_thread::sleep_for(std::chrono::milliseconds(ms));
  return true;
}

// Faults that say nothing about the device being gone.
bool passes_through(Status status) { return status == Status::kTimeout || status == Status::kWrongState; }

}  // namespace

ReconnectingSource::ReconnectingSource(std::unique_ptr<FrameSource> inner, ReconnectPolicy policy, Callback on_event,
                                       Sleeper sleep)
    : inner_(std::move(inner)), policy_(policy), on_event_(std::move(on_event)), sleep_(std::move(sleep)) {
  if (!inner_) throw Error(Status::kInvalidArgument, "ReconnectingSource needs a source to wrap");
  if (policy_.retry_interval_ms <= 0) throw Error(Status::kInvalidArgument, "retry_interval_ms must be positive");
  if (!sleep_) sleep_ = sleep_on_steady_clock;
}

void ReconnectingSource::grab(CapturedFrame& out, int timeout_ms) {
  for (;;) {
    try {
      inner_->grab(out, timeout_ms);
      return;
    } catch (const Error& e) {
      if (passes_through(e.status())) throw;
      reconnect(e);  // returns once the source is open again, else throws
    }
  }
}

void ReconnectingSource::reconnect(const Error& fault) {
  inner_->close();
  notify(ReconnectEvent::kLost, fault.status(), fault.what(), 0);
  Error last = fault;
  int64_t waited_ms = 0;
  for (int attempts = 1;; ++attempts) {
    if (policy_.max_wait_ms >= 0 && waited_ms >= policy_.max_wait_ms) throw last;
    if (!sleep_(policy_.retry_interval_ms)) throw last;
    waited_ms += policy_.retry_interval_ms;
    try {
      inner_->open();
    } catch (const Error& e) {
      last = e;
      continue;
    }
    ++reconnects_;
    notify(ReconnectEvent::kReconnected, Status::kOk, inner_->name(), attempts);
    return;
  }
}

void ReconnectingSource::notify(ReconnectEvent event, Status status, const std::string& message, int attempts) {
  if (!on_event_) return;
  ReconnectNotice n;
  n.event = event;
  n.status = status;
  n.message = message;
  n.attempts = attempts;
  on_event_(n);
}

}  // namespace ft

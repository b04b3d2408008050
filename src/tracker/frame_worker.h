// ft::FrameWorker - the processing thread in front of one ft::Tracker.
//
// Represents: a one-frame mailbox plus the thread that empties it. Producers
// (the camera's capture thread, or ft_push_frame with FT_THREADING_ASYNC) hand
// frames over with submit(); the worker runs Tracker::push_frame on the newest
// one. A frame still waiting when a newer one arrives is replaced and counted
// in ft_stats.frames_dropped: the tracker never works through a queue of stale
// frames.
// Requires: the Tracker outlives the worker; submit() and submit_copy() from
// one producer thread at a time.
// Promises: no lock is held while a frame is processed except tracker_mutex_,
// which only exclusive() callers (reset, push_landmarks) wait on, never
// ft_get_state. The destructor stops and joins the thread; a frame still
// waiting then is discarded.
// Thread safety: as stated per function.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

#include "common/status.h"
#include "capture/frame_source.h"
#include "tracker/tracker.h"

namespace ft {

class FrameWorker {
 public:
  explicit FrameWorker(Tracker& tracker);
  ~FrameWorker();
  FrameWorker(const FrameWorker&) = delete;
  FrameWorker& operator=(const FrameWorker&) = delete;

  // Swaps `frame` into the mailbox; `frame` gets a spare buffer back (its
  // contents are stale and only good for reuse). Frames the source skipped
  // (frame.skipped) count as dropped too.
  void submit(CapturedFrame& frame);

  // FT_THREADING_ASYNC: validates the caller's frame (errors are thrown here, on
  // the caller's thread), copies it, resolves a zero timestamp to the arrival
  // time and submits it. A processing failure of an earlier frame is thrown
  // here as well, so it reaches the caller.
  void submit_copy(const Frame& frame);

  // Runs fn(tracker) while no frame is being processed. Any thread.
  template <typename Fn>
  void exclusive(Fn&& fn) {
    std::lock_guard<std::mutex> lock(tracker_mutex_);
    fn(tracker_);
  }

  // Blocks until every submitted frame has been processed or dropped. Any thread.
  void wait_idle();

  // Drops the frame waiting in the mailbox, if any (counted as dropped): after
  // an unplug, a frame from the old stream must not be published later. Any thread.
  void discard_pending();

  // True on the worker thread itself (inside the state callback).
  bool on_worker_thread() const { return std::this_thread::get_id() == thread_.get_id(); }

 private:
  void run();
  void process(CapturedFrame& frame);

  Tracker& tracker_;
  std::mutex mutex_;  // guards the mailbox and the flags below
  std::condition_variable wake_, idle_;
  CapturedFrame pending_;
  bool has_pending_ = false, busy_ = false, stop_ = false;
  std::string deferred_error_;  // processing failure, reported by the next submit_copy
  Status deferred_status_ = Status::kOk;

  CapturedFrame current_;  // worker thread only
  CapturedFrame spare_;    // producer thread only (submit_copy)
  int64_t last_arrival_us_ = 0;  // producer thread only
  std::mutex tracker_mutex_;
  std::thread thread_;     // last: starts after every member above exists
};

}  // namespace ft

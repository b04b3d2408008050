// ft::SenderHub - the senders attached to one tracker and their thread.
//
// Represents: a one-frame mailbox filled by the tracker's processing thread
// (submit) and a thread that offers each frame to every sender. The
// processing thread only copies the frame and signals: it never waits for an
// encoder or a socket. A frame still in the mailbox when a newer one arrives
// is replaced (counted in frames_replaced): senders always get the newest.
// Requires: nothing; senders are added and removed at any time.
// Promises: remove() and the destructor return only once the sender is no
// longer used; the destructor joins the thread.
// Thread safety: submit() from one thread (the processing thread); the other
// functions from any thread.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "output/sender.h"

namespace ft {

struct SenderTotals {
  uint64_t frames_sent = 0, frames_skipped = 0, packets_sent = 0, send_errors = 0, bytes_sent = 0;
  uint64_t frames_replaced = 0;  // frames a newer one replaced before the sender thread took them
};

struct SenderInfo {
  SenderProtocol protocol = SenderProtocol::kVmc;
  std::string address;
  SenderCounters counters;
};

class SenderHub {
 public:
  SenderHub();
  ~SenderHub();
  SenderHub(const SenderHub&) = delete;
  SenderHub& operator=(const SenderHub&) = delete;

  // Opens a sender (throws what Sender's constructor throws); returns its id (>= 1).
  int32_t add(const SenderSettings& settings);
  // False when no sender has that id.
  bool remove(int32_t id);
  bool info(int32_t id, SenderInfo& out) const;
  SenderTotals totals() const;
  bool empty() const;

  void submit(const OutputFrame& frame);
  // Blocks until the frame in the mailbox (if any) has been offered. Any thread.
  void wait_idle();

 private:
  void run();

  mutable std::mutex senders_mutex_;  // guards senders_ and their counters; held while offering
  std::vector<std::pair<int32_t, std::unique_ptr<Sender>>> senders_;
  int32_t next_id_ = 1;
  uint64_t removed_totals_[5] = {0, 0, 0, 0, 0};  // counters of removed senders stay in the totals

  std::mutex mailbox_mutex_;  // guards the mailbox and the flags
  std::condition_variable wake_, idle_;
  OutputFrame pending_;
  bool has_pending_ = false, busy_ = false, stop_ = false;
  std::atomic<uint64_t> replaced_{0};
  std::thread thread_;  // last: starts after every member above exists
};

}  // namespace ft

#include "output/sender_hub.h"

namespace ft {

SenderHub::SenderHub() : thread_([this] { run(); }) {}

SenderHub::~SenderHub() {
  {
    std::lock_guard<std::mutex> lock(mailbox_mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

int32_t SenderHub::add(const SenderSettings& settings) {
  auto sender = std::make_unique<Sender>(settings);  // resolves and connects outside the lock
  std::lock_guard<std::mutex> lock(senders_mutex_);
  int32_t id = next_id_++;
  senders_.emplace_back(id, std::move(sender));
  return id;
}

bool SenderHub::remove(int32_t id) {
  std::lock_guard<std::mutex> lock(senders_mutex_);
  for (auto it = senders_.begin(); it != senders_.end(); ++it)
    if (it->first == id) {
      const SenderCounters& c = it->second->counters();
      removed_totals_[0] += c.frames_sent;
      removed_totals_[1] += c.frames_skipped;
      removed_totals_[2] += c.packets_sent;
      removed_totals_[3] += c.send_errors;
      removed_totals_[4] += c.bytes_sent;
      senders_.erase(it);
      return true;
    }
  return false;
}

bool SenderHub::info(int32_t id, SenderInfo& out) const {
  std::lock_guard<std::mutex> lock(senders_mutex_);
  for (const auto& [sid, sender] : senders_)
    if (sid == id) {
      out.protocol = sender->protocol();
      out.address = sender->address();
      out.counters = sender->counters();
      return true;
    }
  return false;
}

SenderTotals SenderHub::totals() const {
  SenderTotals t;
  {
    std::lock_guard<std::mutex> lock(senders_mutex_);
    t.frames_sent = removed_totals_[0];
    t.frames_skipped = removed_totals_[1];
    t.packets_sent = removed_totals_[2];
    t.send_errors = removed_totals_[3];
    t.bytes_sent = removed_totals_[4];
    for (const auto& entry : senders_) {
      const SenderCounters& c = entry.second->counters();
      t.frames_sent += c.frames_sent;
      t.frames_skipped += c.frames_skipped;
      t.packets_sent += c.packets_sent;
      t.send_errors += c.send_errors;
      t.bytes_sent += c.bytes_sent;
    }
  }
  t.frames_replaced = replaced_.load();
  return t;
}

bool SenderHub::empty() const {
  std::lock_guard<std::mutex> lock(senders_mutex_);
  return senders_.empty();
}

void SenderHub::submit(const OutputFrame& frame) {
  {
    std::lock_guard<std::mutex> lock(mailbox_mutex_);
    if (has_pending_) replaced_.fetch_add(1);
    pending_ = frame;
    has_pending_ = true;
  }
  wake_.notify_one();
}

void SenderHub::wait_idle() {
  std::unique_lock<std::mutex> lock(mailbox_mutex_);
  idle_.wait(lock, [this] { return (!has_pending_ && !busy_) || stop_; });
}

void SenderHub::run() {
  OutputFrame current;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mailbox_mutex_);
      busy_ = false;
      idle_.notify_all();
      wake_.wait(lock, [this] { return has_pending_ || stop_; });
      if (stop_) return;
      current = pending_;
      has_pending_ = false;
      busy_ = true;
    }
    std::lock_guard<std::mutex> lock(senders_mutex_);
    for (auto& entry : senders_) entry.second->offer(current);
  }
}

}  // namespace ft

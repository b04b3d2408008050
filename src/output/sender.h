// ft::Sender - one UDP destination fed with every published frame.
//
// Represents: a parsed and resolved URL (vmc://, opentrack://, osf://), a
// non-blocking UDP socket connected to it, a rate limit and the counters.
// offer() applies the rate limit on the frames' capture timestamps (so a file
// replayed faster than real time is still sent at its own rate), encodes the
// frame in the URL's protocol and hands the datagrams to the OS without ever
// waiting: a full socket buffer, a refused datagram (nothing listening: the
// kernel reports the ICMP "port unreachable" of an earlier datagram) or no
// route count as send errors, keep the message, and sending goes on, so a
// receiver that goes away and comes back is simply fed again.
// Requires: settings whose URL parses (the constructor throws ft::Error with
// Status::kInvalidArgument for a bad URL, Status::kNotFound for a host that
// does not resolve, Status::kIo when no socket can be opened or the host is
// unreachable).
// Thread safety: none; ft::SenderHub serialises every call.
#pragma once

#include <cstdint>
#include <string>

#include "common/status.h"
#include "output/output_frame.h"
#include "output/packets.h"
#include "output/sender_url.h"

namespace ft {

struct SenderSettings {
  std::string url;
  float max_rate_hz = 60;  // 0 = every frame
  VmcOptions vmc;
};

struct SenderCounters {
  uint64_t frames_sent = 0;     // frames with at least one datagram accepted by the OS
  uint64_t frames_skipped = 0;  // over the rate limit, or nothing to send (no face)
  uint64_t packets_sent = 0;
  uint64_t send_errors = 0;     // datagrams the OS refused
  uint64_t bytes_sent = 0;
  Status last_error = Status::kOk;  // the latest refusal, kOk if none
  std::string error_message;
};

class Sender {
 public:
  explicit Sender(const SenderSettings& settings);
  ~Sender();
  Sender(const Sender&) = delete;
  Sender& operator=(const Sender&) = delete;

  void offer(const OutputFrame& frame);

  SenderProtocol protocol() const { return url_.protocol; }
  const std::string& address() const { return address_.text; }
  const SenderCounters& counters() const { return counters_; }

 private:
  bool due(int64_t timestamp_us);
  std::vector<Datagram> encode(const OutputFrame& frame);
  void send(const Datagram& datagram);

  SenderSettings settings_;
  SenderUrl url_;
  ResolvedAddress address_;
  int socket_ = -1;
  SenderCounters counters_;
  bool has_due_ = false;
  int64_t next_due_us_ = 0, last_timestamp_us_ = 0, first_timestamp_us_ = 0;
};

}  // namespace ft

#include "output/sender.h"

#include <fcntl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

#include "common/error.h"

namespace ft {

namespace {

std::string refusal_message(int err, const std::string& address) {
  switch (err) {
    case ECONNREFUSED:
      return "the receiver at " + address + " refused a datagram (nothing listening on that port?); still sending";
    case EAGAIN:
      return "the socket buffer toward " + address + " is full; datagram dropped";
    case ENETUNREACH:
    case EHOSTUNREACH:
      return "no route to " + address + "; still sending";
    default:
      return "sending to " + address + ": " + std::strerror(err);
  }
}

}  // namespace

Sender::Sender(const SenderSettings& settings) : settings_(settings), url_(parse_sender_url(settings.url)) {
  if (!std::isfinite(settings.max_rate_hz) || settings.max_rate_hz < 0 || settings.max_rate_hz > 1000)
    throw Error(Status::kInvalidArgument,
                format("sender max_rate_hz = %g: must be 0 (every frame) or up to 1000", settings.max_rate_hz));
  address_ = resolve(url_);
  socket_ = ::socket(address_.family, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (socket_ < 0)
    throw Error(Status::kIo, format("%s sender: cannot open a UDP socket: %s", protocol_name(url_.protocol),
                                  std::strerror(errno)));
  // Connected, so the kernel reports "port unreachable" back to us (counted)
  // and a destination without a route fails here, at once.
  if (::connect(socket_, reinterpret_cast<const sockaddr*>(&address_.address), address_.length) != 0) {
    int err = errno;
    ::close(socket_);
    throw Error(Status::kIo, format("%s sender: cannot reach %s: %s", protocol_name(url_.protocol),
                                  address_.text.c_str(), std::strerror(err)));
  }
}

Sender::~Sender() {
  if (socket_ >= 0) ::close(socket_);
}

bool Sender::due(int64_t t) {
  if (settings_.max_rate_hz <= 0) return true;
  const int64_t interval = static_cast<int64_t>(1e6 / settings_.max_rate_hz);
  const int64_t slack = interval / 4;  // camera jitter: a frame a little early still counts as on time
  if (has_due_ && t + 1000000 < last_timestamp_us_) has_due_ = false;  // the clock went back (new source)
  last_timestamp_us_ = t;
  if (has_due_ && t < next_due_us_ - slack) return false;
  next_due_us_ = (has_due_ ? std::max(next_due_us_, t - slack) : t) + interval;
  has_due_ = true;
  return true;
}

std::vector<Datagram> Sender::encode(const OutputFrame& frame) {
  switch (url_.protocol) {
    case SenderProtocol::kVmc: {
      if (first_timestamp_us_ == 0) first_timestamp_us_ = frame.state.timestamp_us;
      float time_s = static_cast<float>(static_cast<double>(frame.state.timestamp_us - first_timestamp_us_) / 1e6);
      return encode_vmc(frame, settings_.vmc, time_s);
    }
    case SenderProtocol::kOpentrack: {
      Datagram d = encode_opentrack(frame);
      return d.empty() ? std::vector<Datagram>{} : std::vector<Datagram>{d};
    }
    case SenderProtocol::kOsf: {
      Datagram d = encode_osf(frame);
      return d.empty() ? std::vector<Datagram>{} : std::vector<Datagram>{d};
    }
  }
  return {};
}

void Sender::send(const Datagram& d) {
  ssize_t n = ::send(socket_, d.data(), d.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
  if (n == static_cast<ssize_t>(d.size())) {
    counters_.packets_sent++;
    counters_.bytes_sent += d.size();
    return;
  }
  int err = n < 0 ? errno : EMSGSIZE;
  counters_.send_errors++;
  counters_.last_error = Status::kIo;
  counters_.error_message = refusal_message(err, address_.text);
}

void Sender::offer(const OutputFrame& frame) {
  if (!due(frame.state.timestamp_us)) {
    counters_.frames_skipped++;
    return;
  }
  std::vector<Datagram> datagrams = encode(frame);
  if (datagrams.empty()) {
    counters_.frames_skipped++;
    return;
  }
  uint64_t before = counters_.packets_sent;
  for (const Datagram& d : datagrams) send(d);
  if (counters_.packets_sent > before) counters_.frames_sent++;
}

}  // namespace ft

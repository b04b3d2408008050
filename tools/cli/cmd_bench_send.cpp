// `facetrack bench-send`: what the senders cost the processing loop, and a
// soak of one sender whose receiver goes away and comes back.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "cli/capi_check.h"
#include "cli/command.h"
#include "cli/cpu_clock.h"
#include "common/error.h"
#include "facetrack.h"
#include "landmarks/pts_io.h"

namespace {

using ft::cli::check_call;

constexpr const char* kUsage =
    "usage: facetrack bench-send [--face PTS] [--frames N] [--rounds R] [--soak-frames M] [--away-every K]\n"
    "  Cost: R interleaved rounds of N frames (default 3000 x 6) pushed as landmarks (ft_push_landmarks,\n"
    "  the 3D kernel and blendshapes in the loop), alternately with no sender and with a vmc://, an\n"
    "  osf:// and an opentrack:// sender to a receiver on 127.0.0.1; the processing thread's CPU time\n"
    "  per frame (median of the rounds' means) and the difference: what sending adds to the loop.\n"
    "  Soak: M frames (default 100000) with 60 fps capture timestamps and a vmc:// sender at 60 Hz; the\n"
    "  receiver closes its port for K frames (default 5000) every 2K frames and reopens it. Reports\n"
    "  frames processed, datagrams received while present, send errors while away, and fails (exit 1)\n"
    "  if any frame failed, a present period received nothing, or the frames sent fall short.\n";

using ft::cli::thread_cpu_ms;


// A UDP port on 127.0.0.1 that a thread empties; close() makes it absent, open() brings it back.
class Receiver {
 public:
  Receiver() { open(0); }
  ~Receiver() { close(); }
  void open(uint16_t port) {
    fd_ = socket(AF_INET, SOCK_DGRAM, 0);
    int one = 1;
    setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(port);
    if (bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0) throw ft::Error(ft::Status::kIo, "cannot bind a UDP port");
    socklen_t len = sizeof(a);
    getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    timeval tv{0, 20000};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
    stop_ = false;
    thread_ = std::thread([this] {
      char buf[2048];
      while (!stop_)
        if (recv(fd_, buf, sizeof(buf), 0) > 0) received_++;
    });
  }
  void close() {
    if (fd_ < 0) return;
    stop_ = true;
    thread_.join();
    ::close(fd_);
    fd_ = -1;
  }
  uint16_t port() const { return port_; }
  uint64_t received() const { return received_.load(); }

 private:
  int fd_ = -1;
  uint16_t port_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> received_{0};
  std::thread thread_;
};

// The test face moving a little, so the kernel tracks real motion every frame.
class MovingFace {
 public:
  explicit MovingFace(const std::string& pts) {
    ft::Shape s = ft::read_pts(pts);
    ft_landmarks_init(&lm_);
    for (int i = 0; i < FT_LANDMARK_COUNT; ++i) {
      base_[i][0] = s[static_cast<size_t>(i)].x;
      base_[i][1] = s[static_cast<size_t>(i)].y;
    }
    lm_.image_width = lm_.image_height = 448;
  }
  const ft_landmarks& frame(uint64_t n) {
    double shift = 6.0 * std::sin(static_cast<double>(n) * 0.05);
    for (int i = 0; i < FT_LANDMARK_COUNT; ++i) {
      lm_.points[i][0] = base_[i][0] + static_cast<float>(shift);
      lm_.points[i][1] = base_[i][1];
    }
    lm_.timestamp_us = static_cast<int64_t>(n) * 16667 + 1;  // 60 fps of capture time
    return lm_;
  }

 private:
  ft_landmarks lm_;
  float base_[FT_LANDMARK_COUNT][2];
};

struct TrackerHandle {
  ft_tracker* t = nullptr;
  TrackerHandle() { check_call(ft_create(nullptr, &t), nullptr, "creating a tracker"); }
  ~TrackerHandle() { ft_destroy(t); }
};

int32_t add_sender(ft_tracker* t, const std::string& url, float rate) {
  ft_sender_config c;
  ft_sender_config_init(&c);
  c.url = url.c_str();
  c.max_rate_hz = rate;
  int32_t id = 0;
  check_call(ft_sender_add(t, &c, &id), t, url.c_str());
  return id;
}

double round_cpu_ms(bool with_senders, long frames, MovingFace& face, Receiver& rx) {
  TrackerHandle tr;
  if (with_senders) {
    std::string port = std::to_string(rx.port());
    add_sender(tr.t, "vmc://127.0.0.1:" + port, 0);
    add_sender(tr.t, "osf://127.0.0.1:" + port, 0);
    add_sender(tr.t, "opentrack://127.0.0.1:" + port, 0);
  }
  for (uint64_t n = 1; n <= 60; ++n) check_call(ft_push_landmarks(tr.t, &face.frame(n)), tr.t, "warm-up");
  double start = thread_cpu_ms();
  for (long n = 0; n < frames; ++n)
    check_call(ft_push_landmarks(tr.t, &face.frame(static_cast<uint64_t>(61 + n))), tr.t, "pushing");
  return (thread_cpu_ms() - start) / static_cast<double>(frames);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void run_cost(MovingFace& face, long frames, long rounds) {
  Receiver rx;
  std::vector<double> off, on;
  for (long r = 0; r < rounds; ++r) {
    off.push_back(round_cpu_ms(false, frames, face, rx));
    on.push_back(round_cpu_ms(true, frames, face, rx));
    std::printf("round %ld: no sender %.4f ms/frame, 3 senders %.4f ms/frame (processing thread CPU)\n", r + 1,
                off.back(), on.back());
  }
  std::printf("cost: median no sender %.4f ms, with vmc+osf+opentrack %.4f ms, added %.4f ms per frame "
              "(target <= 0.02); datagrams received %llu\n",
              median(off), median(on), median(on) - median(off), static_cast<unsigned long long>(rx.received()));
}

int run_soak(MovingFace& face, long frames, long away_every) {
  Receiver rx;
  uint16_t port = rx.port();
  TrackerHandle tr;
  int32_t id = add_sender(tr.t, "vmc://127.0.0.1:" + std::to_string(port), 60);
  bool present = true, ok = true;
  uint64_t received_before = 0, empty_present_periods = 0, periods = 0;
  auto info = [&] {
    ft_sender_info i;
    i.struct_size = sizeof(i);
    check_call(ft_sender_get_info(tr.t, id, &i), tr.t, "sender info");
    return i;
  };
  uint64_t errors_when_away = 0, errors_mark = 0;
  for (long n = 0; n < frames; ++n) {
    if (n > 0 && n % away_every == 0) {
      if (present) {  // present period ends: it must have received something
        ++periods;
        if (rx.received() == received_before) ++empty_present_periods;
        rx.close();
        errors_mark = info().send_errors;
      } else {
        errors_when_away += info().send_errors - errors_mark;
        rx.open(port);
        received_before = rx.received();
      }
      present = !present;
    }
    if (ft_push_landmarks(tr.t, &face.frame(static_cast<uint64_t>(n + 1))) != FT_OK) {
      std::printf("frame %ld failed: %s\n", n, ft_tracker_error(tr.t));
      ok = false;
      break;
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ft_stats st;
  st.struct_size = sizeof(st);
  check_call(ft_get_stats(tr.t, &st), tr.t, "stats");
  ft_sender_info i = info();
  std::printf("soak: %llu frames processed, sender: %llu frames sent, %llu datagrams, %llu skipped, %llu replaced, "
              "%llu send errors (%llu while the receiver was away), %llu of %llu present periods received "
              "nothing; receiver got %llu datagrams\n",
              static_cast<unsigned long long>(st.frames_processed), static_cast<unsigned long long>(i.frames_sent),
              static_cast<unsigned long long>(i.packets_sent), static_cast<unsigned long long>(i.frames_skipped),
              static_cast<unsigned long long>(st.sender_frames_replaced),
              static_cast<unsigned long long>(i.send_errors), static_cast<unsigned long long>(errors_when_away),
              static_cast<unsigned long long>(empty_present_periods), static_cast<unsigned long long>(periods),
              static_cast<unsigned long long>(rx.received()));
  const double handled = static_cast<double>(i.frames_sent + i.frames_skipped + st.sender_frames_replaced);
  if (st.frames_processed != static_cast<uint64_t>(frames) || empty_present_periods > 0 ||
      handled < 0.999 * static_cast<double>(frames))
    ok = false;
  std::printf("soak %s\n", ok ? "passed" : "FAILED");
  return ok ? 0 : 1;
}

int run_bench_send(int argc, char** argv) {
  ft::cli::Args args(argc, argv, {"--face", "--frames", "--rounds", "--soak-frames", "--away-every"});
  if (args.has("--help")) {
    std::printf("%s", kUsage);
    return 0;
  }
  std::string face_path = args.get("--face", std::string(FT_SOURCE_TEST_DATA) + "/lfpw_image_0001.pts");
  MovingFace face(face_path);
  long frames = args.get_int("--frames", 3000), rounds = args.get_int("--rounds", 6);
  long soak = args.get_int("--soak-frames", 100000), away = args.get_int("--away-every", 5000);
  if (frames < 1 || rounds < 1 || soak < 0 || away < 1) throw ft::cli::UsageError(kUsage);
  run_cost(face, frames, rounds);
  return soak > 0 ? run_soak(face, soak, away) : 0;
}

FT_REGISTER_COMMAND("bench-send", "what the senders cost the loop; receiver-away-and-back soak", run_bench_send);

}  // namespace

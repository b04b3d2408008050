// The senders through the C ABI: bad URLs and hosts, a receiver that is
// absent, goes away and comes back, the counters, old ft_stats sizes, and
// (label tsan) sending while other threads read stats and sender info.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstring>
#include <string>
#include <thread>

#include "facetrack.h"
#include "landmarks/pts_io.h"

namespace {

struct Tracker {
  ft_tracker* t = nullptr;
  Tracker() { EXPECT_EQ(ft_create(nullptr, &t), FT_OK) << ft_last_error(); }
  ~Tracker() { ft_destroy(t); }
};

// A UDP socket on 127.0.0.1 (port 0 = any free one).
struct Receiver {
  int fd = -1;
  uint16_t port = 0;
  explicit Receiver(uint16_t wanted = 0) {
    fd = socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(wanted);
    int one = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
    EXPECT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)), 0);
    socklen_t len = sizeof(a);
    getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    port = ntohs(a.sin_port);
    timeval tv{0, 200000};
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
  }
  ~Receiver() { close(); }
  void close() {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
  int drain() {
    int n = 0;
    char buf[2048];
    while (recv(fd, buf, sizeof(buf), n == 0 ? 0 : MSG_DONTWAIT) > 0) ++n;
    return n;
  }
};

// The face of tests/data, pushed as landmarks at 60 frames per second of capture time.
class FacePusher {
 public:
  FacePusher() {
    ft::Shape shape = ft::read_pts(std::string(FT_TEST_DATA_DIR) + "/lfpw_image_0001.pts");
    ft_landmarks_init(&lm_);
    for (int i = 0; i < FT_LANDMARK_COUNT; ++i) {
      lm_.points[i][0] = shape[static_cast<size_t>(i)].x;
      lm_.points[i][1] = shape[static_cast<size_t>(i)].y;
    }
    lm_.image_width = 448;
    lm_.image_height = 448;
  }
  void push(ft_tracker* t, int frames) {
    for (int i = 0; i < frames; ++i) {
      lm_.timestamp_us = (next_++) * 16667 + 1;
      ASSERT_EQ(ft_push_landmarks(t, &lm_), FT_OK) << ft_tracker_error(t);
    }
  }

 private:
  ft_landmarks lm_;
  int64_t next_ = 1;
};

ft_sender_config config_for(const std::string& url) {
  ft_sender_config c;
  ft_sender_config_init(&c);
  static thread_local std::string keep;
  keep = url;
  c.url = keep.c_str();
  c.max_rate_hz = 0;
  return c;
}

ft_stats stats_of(ft_tracker* t) {
  ft_stats s;
  s.struct_size = sizeof(s);
  EXPECT_EQ(ft_get_stats(t, &s), FT_OK);
  return s;
}

void wait_sent(ft_tracker* t, uint64_t frames) {
  for (int i = 0; i < 200; ++i) {
    ft_stats s = stats_of(t);
    if (s.sender_frames_sent + s.sender_frames_skipped + s.sender_frames_replaced >= frames) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

TEST(Senders, BadUrlsAndHostsAreRefusedWithClearMessages) {
  Tracker tr;
  int32_t id = -1;
  ft_sender_config c = config_for("vmc://127.0.0.1:99999");
  EXPECT_EQ(ft_sender_add(tr.t, &c, &id), FT_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(ft_tracker_error(tr.t)).find("port must be a number in 1..65535"), std::string::npos);
  c = config_for("tcp://127.0.0.1");
  EXPECT_EQ(ft_sender_add(tr.t, &c, &id), FT_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(ft_tracker_error(tr.t)).find("unknown protocol 'tcp'"), std::string::npos);
  c = config_for("osf://no-such-host.invalid");
  EXPECT_EQ(ft_sender_add(tr.t, &c, &id), FT_ERR_NOT_FOUND);
  EXPECT_NE(std::string(ft_tracker_error(tr.t)).find("cannot resolve host"), std::string::npos);
  c = config_for("vmc://127.0.0.1");
  c.max_rate_hz = -1;
  EXPECT_EQ(ft_sender_add(tr.t, &c, &id), FT_ERR_INVALID_ARGUMENT);
  c.url = nullptr;
  EXPECT_EQ(ft_sender_add(tr.t, &c, &id), FT_ERR_NULL_POINTER);
  EXPECT_EQ(id, -1);
  EXPECT_EQ(ft_sender_add(tr.t, nullptr, &id), FT_ERR_NULL_POINTER);
  EXPECT_EQ(ft_sender_remove(tr.t, 7), FT_ERR_NOT_FOUND);
  ft_sender_info info;
  info.struct_size = sizeof(info);
  EXPECT_EQ(ft_sender_get_info(tr.t, 7, &info), FT_ERR_NOT_FOUND);
  EXPECT_EQ(ft_sender_check_url("opentrack://[::1]:4242"), FT_OK);
  EXPECT_EQ(ft_sender_check_url("opentrack://[::1]:4242/x"), FT_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(ft_last_error()).find("no path"), std::string::npos);
  EXPECT_EQ(ft_sender_check_url(nullptr), FT_ERR_NULL_POINTER);
}

TEST(Senders, ReceiverAbsentThenBackThenGone) {
  Tracker tr;
  FacePusher face;
  Receiver probe;  // find a free port, then leave it empty
  uint16_t port = probe.port;
  probe.close();
  int32_t id = 0;
  ft_sender_config c = config_for("opentrack://127.0.0.1:" + std::to_string(port));
  ASSERT_EQ(ft_sender_add(tr.t, &c, &id), FT_OK) << ft_tracker_error(tr.t);
  face.push(tr.t, 40);
  wait_sent(tr.t, 40);
  ft_sender_info info;
  info.struct_size = sizeof(info);
  ASSERT_EQ(ft_sender_get_info(tr.t, id, &info), FT_OK);
  EXPECT_EQ(info.protocol, FT_SENDER_OPENTRACK);
  EXPECT_EQ(std::string(info.address), "127.0.0.1:" + std::to_string(port));
  EXPECT_GT(info.send_errors, 0u) << "nothing listening: the kernel's refusals are counted";
  EXPECT_EQ(info.last_error, FT_ERR_IO);
  EXPECT_NE(std::string(info.error_message).find("refused"), std::string::npos) << info.error_message;

  Receiver back(port);
  face.push(tr.t, 20);
  EXPECT_GT(back.drain(), 0) << "the receiver came back and gets datagrams again";
  back.close();
  face.push(tr.t, 20);
  ft_stats s = stats_of(tr.t);
  EXPECT_GT(s.sender_packets_sent, 0u);
  EXPECT_GE(s.sender_bytes_sent, 48u * s.sender_packets_sent);
  EXPECT_EQ(ft_sender_remove(tr.t, id), FT_OK);
  EXPECT_EQ(ft_sender_get_info(tr.t, id, &info), FT_ERR_NOT_FOUND);
  face.push(tr.t, 5);  // no sender: nothing breaks
}

TEST(Senders, RateLimitFollowsTheCaptureTimestamps) {
  Tracker tr;
  FacePusher face;
  Receiver rx;
  ft_sender_config c = config_for("opentrack://127.0.0.1:" + std::to_string(rx.port));
  c.max_rate_hz = 30;  // frames come at 60 per second of capture time
  int32_t id = 0;
  ASSERT_EQ(ft_sender_add(tr.t, &c, &id), FT_OK);
  for (int i = 0; i < 60; ++i) {
    face.push(tr.t, 1);
    wait_sent(tr.t, static_cast<uint64_t>(i + 1));
  }
  ft_sender_info info;
  info.struct_size = sizeof(info);
  ASSERT_EQ(ft_sender_get_info(tr.t, id, &info), FT_OK);
  EXPECT_NEAR(static_cast<double>(info.frames_sent), 30.0, 1.0);
  EXPECT_NEAR(static_cast<double>(info.frames_skipped), 30.0, 1.0);
}

TEST(Senders, OldStatsSizeStillWorks) {
  Tracker tr;
  ft_stats old;
  std::memset(&old, 0xab, sizeof(old));
  old.struct_size = static_cast<uint32_t>(offsetof(ft_stats, sender_frames_sent));
  ASSERT_EQ(ft_get_stats(tr.t, &old), FT_OK);
  EXPECT_EQ(old.sender_frames_sent, 0xababababababababull) << "wrote past the caller's struct";
  ft_blendshapes b;
  b.struct_size = sizeof(b);
  ASSERT_EQ(ft_get_blendshapes(tr.t, &b), FT_OK);
  EXPECT_EQ(b.valid, 0);
  EXPECT_EQ(ft_struct_size(FT_STRUCT_BLENDSHAPES), sizeof(ft_blendshapes));
  EXPECT_EQ(ft_struct_size(FT_STRUCT_SENDER_INFO), sizeof(ft_sender_info));
  EXPECT_STREQ(ft_blendshape_name(FT_BS_JAW_OPEN), "jawOpen");
  EXPECT_EQ(ft_blendshape_observed(FT_BS_TONGUE_OUT), 0);
  EXPECT_EQ(ft_blendshape_observed(FT_BS_EYE_BLINK_LEFT), 1);
  EXPECT_EQ(ft_blendshape_observed(52), -1);
}

TEST(Senders, BlendshapesOfATrackedFaceAtRestReadNearZero) {
  Tracker tr;
  FacePusher face;
  face.push(tr.t, 60 + FT_BLENDSHAPE_NEUTRAL_FRAMES + 10);  // registration takes at most 60 frames
  ft_blendshapes b;
  b.struct_size = sizeof(b);
  ASSERT_EQ(ft_get_blendshapes(tr.t, &b), FT_OK);
  ASSERT_EQ(b.valid, 1);
  for (int i = 0; i < FT_BLENDSHAPE_COUNT; ++i) EXPECT_LT(b.values[i], 0.1f) << ft_blendshape_name(i);
  ASSERT_EQ(ft_capture_neutral(tr.t), FT_OK);
  face.push(tr.t, 1);
  ASSERT_EQ(ft_get_blendshapes(tr.t, &b), FT_OK);
  EXPECT_EQ(b.valid, 0);
  EXPECT_EQ(b.neutral_frames, 1);
}

// TSan: frames processed and sent while another thread reads the counters and
// the pushing thread adds and removes a second sender between frames.
TEST(Senders, ConcurrentStatsAndInfoWhileSending) {
  Tracker tr;
  FacePusher face;
  Receiver rx;
  std::string url = "vmc://127.0.0.1:" + std::to_string(rx.port);
  ft_sender_config c = config_for(url);
  int32_t id = 0;
  ASSERT_EQ(ft_sender_add(tr.t, &c, &id), FT_OK);
  std::atomic<bool> stop{false};
  std::thread reader([&] {
    while (!stop) {
      ft_stats s;
      s.struct_size = sizeof(s);
      ft_get_stats(tr.t, &s);
      ft_sender_info i;
      i.struct_size = sizeof(i);
      ft_sender_get_info(tr.t, id, &i);
    }
  });
  std::thread drainer([&] {
    while (!stop) rx.drain();
  });
  for (int round = 0; round < 10; ++round) {
    ft_sender_config extra = config_for("osf://127.0.0.1:" + std::to_string(rx.port));
    int32_t extra_id = 0;
    ASSERT_EQ(ft_sender_add(tr.t, &extra, &extra_id), FT_OK);
    face.push(tr.t, 20);
    ASSERT_EQ(ft_sender_remove(tr.t, extra_id), FT_OK);
  }
  stop = true;
  reader.join();
  drainer.join();
  ft_stats s = stats_of(tr.t);
  EXPECT_GT(s.sender_frames_sent, 0u);
}

}  // namespace

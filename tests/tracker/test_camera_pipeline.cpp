// The tracker's capture + processing threads, driven by a fake camera that
// behaves like a webcam (pacing, timestamps, drops, timeouts, an unplug), and
// FT_THREADING_ASYNC for pushed frames.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <thread>
#include <vector>

#include "camera_test_util.h"

namespace {

using ft_test::info_of;
using ft_test::make_tracker;
using ft_test::start_fake;
using ft_test::state_of;
using ft_test::stats_of;
using ft_test::wait_for;

ft_frame gray_frame(const std::vector<unsigned char>& px, int w, int h, int64_t ts) {
  ft_frame f;
  ft_frame_init(&f);
  f.data = px.data();
  f.width = w;
  f.height = h;
  f.stride = w;
  f.format = FT_PIXEL_GRAY8;
  f.timestamp_us = ts;
  return f;
}

TEST(CameraPipeline, FramesFlowWithLatencyFromCaptureTimestamp) {
  ft_tracker* t = make_tracker();
  ft::FakeCameraScript script;
  script.fps = 200;
  script.capture_delay_us = 5000;  // the driver stamped the frame 5 ms before we got it
  start_fake(t, script);
  ASSERT_TRUE(wait_for([&] { return stats_of(t).frames_processed >= 20; }));
  ft_state s = state_of(t);
  EXPECT_EQ(s.camera_status, FT_CAMERA_STREAMING);
  EXPECT_GE(s.latency_us, 5000);
  EXPECT_LT(s.latency_us, 5000 + 1000000);
  ft_stats st = stats_of(t);
  EXPECT_GE(st.last_latency_us, 5000);
  EXPECT_GE(st.mean_latency_us, 5000.0);
  ft_camera_info info = info_of(t);
  EXPECT_EQ(info.status, FT_CAMERA_STREAMING);
  EXPECT_EQ(info.width, 64);
  EXPECT_EQ(info.height, 48);
  EXPECT_EQ(info.format, FT_CAMERA_FORMAT_YUYV);
  EXPECT_STREQ(info.card, "facetrack fake camera");
  EXPECT_GE(info.frames_captured, 20u);
  EXPECT_EQ(info.last_fault, FT_OK);
  EXPECT_EQ(ft_camera_close(t), FT_OK) << ft_tracker_error(t);
  EXPECT_EQ(state_of(t).camera_status, FT_CAMERA_NONE);
  EXPECT_EQ(ft_camera_close(t), FT_ERR_WRONG_STATE);
  ft_destroy(t);
}

TEST(CameraPipeline, PushWhileCameraOpenIsWrongStateAndWorksAfterClose) {
  ft_tracker* t = make_tracker();
  start_fake(t, {});
  std::vector<unsigned char> px(32 * 32, 50);
  ft_frame f = gray_frame(px, 32, 32, 0);
  EXPECT_EQ(ft_push_frame(t, &f), FT_ERR_WRONG_STATE);
  EXPECT_NE(std::string(ft_tracker_error(t)).find("camera is open"), std::string::npos);
  ft_landmarks lm;
  ft_landmarks_init(&lm);
  lm.image_width = lm.image_height = 100;
  EXPECT_EQ(ft_push_landmarks(t, &lm), FT_ERR_WRONG_STATE);
  EXPECT_EQ(ft_reset(t), FT_OK);  // serialised with the processing thread
  ft_camera_config cc;
  ft_camera_config_init(&cc);
  EXPECT_EQ(ft_camera_open(t, &cc), FT_ERR_WRONG_STATE);  // one camera per tracker
  ASSERT_EQ(ft_camera_close(t), FT_OK);
  EXPECT_EQ(ft_push_frame(t, &f), FT_OK) << ft_tracker_error(t);
  ft_destroy(t);
}

TEST(CameraPipeline, NewestFrameWinsAndDropsAreCounted) {
  ft_tracker* t = make_tracker();
  // A slow consumer: the state callback sleeps, so frames pile up at the mailbox.
  std::atomic<int> calls{0};
  ASSERT_EQ(ft_set_state_callback(
                t,
                [](const ft_state*, void* user) {
                  static_cast<std::atomic<int>*>(user)->fetch_add(1);
                  std::this_thread::sleep_for(std::chrono::milliseconds(5));
                },
                &calls),
            FT_OK);
  ft::FakeCameraScript script;
  script.drop_every = 10;  // the "driver" loses every 10th frame as well
  auto cam = start_fake(t, script);
  ASSERT_TRUE(wait_for([&] { return cam->delivered.load() >= 2000; }));
  ASSERT_EQ(ft_camera_close(t), FT_OK);
  ft_stats st = stats_of(t);
  double delivered = static_cast<double>(cam->delivered.load());
  double processed = static_cast<double>(st.frames_processed), dropped = static_cast<double>(st.frames_dropped);
  EXPECT_EQ(static_cast<uint64_t>(calls.load()), st.frames_processed);
  EXPECT_LT(processed, delivered / 4);  // the consumer could not keep up: most frames were replaced
  // Every delivered frame was processed or replaced (one may still wait at close);
  // on top of that the "driver" lost one frame in ten, i.e. one per 9 delivered.
  double driver_losses = processed + dropped - delivered;
  EXPECT_GE(driver_losses, -1.0);
  EXPECT_NEAR(driver_losses, delivered / 9.0, 2.0);
  ft_destroy(t);
}

TEST(CameraPipeline, UnplugReconnectsAndStateSaysSoMeanwhile) {
  ft_tracker* t = make_tracker();
  ft::FakeCameraScript script;
  script.fps = 500;
  script.unplug_after = 30;
  script.failed_reopens = 3;
  auto cam = start_fake(t, script, /*reconnect_ms=*/40);
  ASSERT_TRUE(wait_for([&] { return state_of(t).camera_status == FT_CAMERA_RECONNECTING; }));
  ft_camera_info gone = info_of(t);
  EXPECT_EQ(gone.status, FT_CAMERA_RECONNECTING);
  EXPECT_TRUE(gone.last_fault == FT_ERR_DEVICE_GONE || gone.last_fault == FT_ERR_NOT_FOUND) << gone.last_fault;
  EXPECT_GT(std::strlen(gone.fault_message), 0u);
  ft_state during = state_of(t);
  if (during.camera_status == FT_CAMERA_RECONNECTING) {  // (not yet back, which takes >= 4 x 40 ms)
    EXPECT_EQ(during.tracking, FT_TRACKING_NONE);       // the tracker was reset: nothing stale is reported
  }
  ASSERT_TRUE(wait_for([&] { return info_of(t).reconnects == 1; }));
  ASSERT_TRUE(wait_for([&] { return state_of(t).camera_status == FT_CAMERA_STREAMING; }));
  uint64_t after = stats_of(t).frames_processed;
  ASSERT_TRUE(wait_for([&] { return stats_of(t).frames_processed > after + 10; }));
  EXPECT_EQ(cam->opens.load(), 1 + 3 + 1);  // the first open, three failed retries, the successful one
  ASSERT_EQ(ft_camera_close(t), FT_OK);
  EXPECT_EQ(cam->closes.load(), 2);  // at the unplug and at close
  ft_destroy(t);
}

TEST(CameraPipeline, TimeoutIsRecordedAndStreamGoesOn) {
  ft_tracker* t = make_tracker();
  ft::FakeCameraScript script;
  script.fps = 500;
  script.timeout_after = 10;
  start_fake(t, script, 20, /*timeout_ms=*/50);
  ASSERT_TRUE(wait_for([&] { return info_of(t).last_fault == FT_ERR_TIMEOUT; }));
  uint64_t after = stats_of(t).frames_processed;
  ASSERT_TRUE(wait_for([&] { return stats_of(t).frames_processed > after + 10; }));
  EXPECT_EQ(info_of(t).status, FT_CAMERA_STREAMING);
  EXPECT_EQ(info_of(t).reconnects, 0u);
  ft_destroy(t);  // destroy with the camera still open closes it
}

TEST(CameraPipeline, CloseFromStateCallbackIsRefused) {
  ft_tracker* t = make_tracker();
  struct Ctx {
    ft_tracker* t;
    std::atomic<int> status{1};
  } ctx{t};
  ASSERT_EQ(ft_set_state_callback(
                t,
                [](const ft_state*, void* user) {
                  auto* c = static_cast<Ctx*>(user);
                  int expected = 1;
                  if (c->status.load() == 1) {
                    int s = ft_camera_close(c->t);
                    c->status.compare_exchange_strong(expected, s);
                  }
                },
                &ctx),
            FT_OK);
  start_fake(t, {});
  ASSERT_TRUE(wait_for([&] { return ctx.status.load() != 1; }));
  EXPECT_EQ(ctx.status.load(), FT_ERR_WRONG_STATE);
  ASSERT_EQ(ft_set_state_callback(t, nullptr, nullptr), FT_OK);
  ft_destroy(t);
}

TEST(AsyncThreading, PushReturnsAtOnceAndEveryFrameIsProcessedOrDropped) {
  ft_tracker* t = make_tracker(FT_THREADING_ASYNC);
  std::vector<unsigned char> px(64 * 48, 80);
  const int n = 5000;
  for (int i = 1; i <= n; ++i) {
    px[0] = static_cast<unsigned char>(i);
    ft_frame f = gray_frame(px, 64, 48, 0);
    ASSERT_EQ(ft_push_frame(t, &f), FT_OK) << ft_tracker_error(t);
  }
  ASSERT_TRUE(wait_for([&] {
    ft_stats s = stats_of(t);
    return s.frames_processed + s.frames_dropped == static_cast<uint64_t>(n);
  }));
  ft_state s = state_of(t);
  EXPECT_EQ(s.frame_index, stats_of(t).frames_processed);
  EXPECT_GT(s.timestamp_us, 0);  // arrival time stamped at push
  EXPECT_GE(s.latency_us, 0);
  ft_destroy(t);
}

TEST(AsyncThreading, BadFrameFailsOnTheCallersThread) {
  ft_tracker* t = make_tracker(FT_THREADING_ASYNC);
  std::vector<unsigned char> px(64 * 48, 80);
  ft_frame f = gray_frame(px, 64, 48, 0);
  f.stride = 10;
  EXPECT_EQ(ft_push_frame(t, &f), FT_ERR_BAD_STRIDE);
  f = gray_frame(px, 64, 48, 0);
  f.data = nullptr;
  EXPECT_EQ(ft_push_frame(t, &f), FT_ERR_NULL_POINTER);
  f = gray_frame(px, 64, 48, 0);
  f.format = 42;
  EXPECT_EQ(ft_push_frame(t, &f), FT_ERR_UNSUPPORTED_FORMAT);
  EXPECT_EQ(stats_of(t).frames_processed, 0u);
  ft_destroy(t);
}

TEST(AsyncThreading, CopiesTheFrameSoTheCallerMayReuseItsBuffer) {
  ft_tracker* t = make_tracker(FT_THREADING_ASYNC);
  std::vector<unsigned char> nv12(64 * 48 * 3 / 2, 0);
  {
    std::vector<unsigned char> px(nv12);
    ft_frame f;
    ft_frame_init(&f);
    f.data = px.data();
    f.width = 64;
    f.height = 48;
    f.stride = 64;
    f.format = FT_PIXEL_NV12;
    f.timestamp_us = 777;
    ASSERT_EQ(ft_push_frame(t, &f), FT_OK) << ft_tracker_error(t);
    std::fill(px.begin(), px.end(), 0xFF);
  }  // the caller's buffer is gone; ASan would flag a read of it
  ASSERT_TRUE(wait_for([&] { return stats_of(t).frames_processed == 1; }));
  EXPECT_EQ(state_of(t).timestamp_us, 777);
  ft_destroy(t);
}

}  // namespace

// The eye closure measured on the lid landmarks (EyeClosureMeter) and its
// events (BlinkEvents) on drawn eyes; and the whole tracker on a few labelled
// ZJU frames (tests/data/zju_*.png): open reads open, shut reads shut, and the
// state counts the blink.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "../push_gray.h"
#include "facetrack.h"
#include "kernel/eye_closure.h"

namespace {

using Points = std::array<std::array<float, 2>, 68>;

// Two eyes 30 px wide whose lid gaps are `left` and `right` times the width
// (index 0 = the subject's left eye, iBUG 42-47, on the image's right).
Points eyes(double left, double right) {
  Points p{};
  for (auto& q : p) q = {100.0f, 100.0f};
  auto eye = [&](int first, float x0, double ratio) {
    const float h = static_cast<float>(0.5 * ratio * 30.0);
    p[first] = {x0, 100};
    p[first + 3] = {x0 + 30, 100};
    p[first + 1] = {x0 + 10, 100 - h};
    p[first + 2] = {x0 + 20, 100 - h};
    p[first + 5] = {x0 + 10, 100 + h};
    p[first + 4] = {x0 + 20, 100 + h};
  };
  eye(36, 50, right);
  eye(42, 120, left);
  return p;
}

std::array<double, 68> sigma(double px) {
  std::array<double, 68> s{};
  s.fill(px);
  return s;
}

TEST(EyeClosureMeter, ReadsTheLidsAgainstTheUsersOwnNeutral) {
  ft::EyeClosureMeter meter;
  for (int k = 0; k < 60; ++k) meter.measure(eyes(0.25, 0.30), sigma(0.5));
  auto open = meter.measure(eyes(0.25, 0.30), sigma(0.5));
  EXPECT_NEAR(open[0].closure, 0.0, 1e-9);
  EXPECT_NEAR(open[1].closure, 0.0, 1e-9);
  EXPECT_NEAR(open[0].neutral, 0.25, 1e-6);  // each eye its own neutral
  auto half = meter.measure(eyes(0.125, 0.15), sigma(0.5));
  EXPECT_NEAR(half[0].closure, 0.5, 1e-6);  // half the gap: half closed, the same for both eyes
  EXPECT_NEAR(half[1].closure, 0.5, 1e-6);
  auto shut = meter.measure(eyes(0.0, 0.0), sigma(0.5));
  EXPECT_NEAR(shut[0].closure, 1.0, 1e-9);
  auto wide = meter.measure(eyes(0.40, 0.30), sigma(0.5));
  EXPECT_LT(wide[0].closure, -0.5);  // wider than neutral
  EXPECT_GT(wide[0].closure_std, 0.0);
}

TEST(EyeClosureMeter, AStillWinkReadsAsAWink) {
  // One frame only, no history: the shut eye is measured against the open one.
  ft::EyeClosureMeter meter;
  auto r = meter.measure(eyes(0.03, 0.30), sigma(0.5));
  EXPECT_GE(r[0].closure, FT_EYE_CLOSED_AT);
  EXPECT_LT(r[1].closure, 0.1);
  // Both shut from the first frame: the population floor still reads them shut.
  ft::EyeClosureMeter fresh;
  auto both = fresh.measure(eyes(0.02, 0.02), sigma(0.5));
  EXPECT_GE(both[0].closure, FT_EYE_CLOSED_AT);
  EXPECT_GE(both[1].closure, FT_EYE_CLOSED_AT);
}

TEST(EyeClosureMeter, ABlinkDoesNotMoveTheNeutral) {
  ft::EyeClosureMeter meter;
  for (int k = 0; k < 100; ++k) meter.measure(eyes(0.3, 0.3), sigma(0.5));
  for (int k = 0; k < 10; ++k) meter.measure(eyes(0.0, 0.0), sigma(0.5));  // a long blink, 10 frames
  auto r = meter.measure(eyes(0.3, 0.3), sigma(0.5));
  EXPECT_NEAR(r[0].neutral, 0.3, 1e-6);
  EXPECT_NEAR(r[0].closure, 0.0, 1e-6);
}

TEST(EyeClosureMeter, GainAndStdScaleAreTheSources) {
  ft::EyeClosureMeter meter;
  for (int k = 0; k < 30; ++k) meter.measure(eyes(0.3, 0.3), sigma(1.0));
  const auto plain = meter.measure(eyes(0.2, 0.2), sigma(1.0));
  meter.set_source(1.5, 0.1);
  const auto scaled = meter.measure(eyes(0.2, 0.2), sigma(1.0));
  EXPECT_NEAR(scaled[0].closure, 1.5 * plain[0].closure, 1e-6);
  EXPECT_NEAR(scaled[0].closure_std, 0.15 * plain[0].closure_std, 1e-6);
  // Noisier landmarks give a larger std.
  const auto noisy = meter.measure(eyes(0.2, 0.2), sigma(2.0));
  EXPECT_GT(noisy[0].closure_std, 1.9 * scaled[0].closure_std);
}

TEST(EyeClosureMeter, AMissingLidPointLeavesThatEyeUnmeasured) {
  ft::EyeClosureMeter meter;
  Points p = eyes(0.3, 0.3);
  p[44][1] = NAN;  // subject's left eye
  auto r = meter.measure(p, sigma(0.5));
  EXPECT_FALSE(r[0].measured);
  EXPECT_TRUE(r[1].measured);
  EXPECT_TRUE(std::isfinite(r[1].closure));
}

TEST(BlinkEvents, CountsClosuresWhenTheyEndWithTheirLength) {
  ft::BlinkEvents ev;
  int64_t t = 0;
  auto step = [&](bool l, bool r) { ev.update({l, r}, t += 33333); };
  step(false, false);
  step(true, true);
  EXPECT_TRUE(ev.eyes()[0].closed_now);
  EXPECT_EQ(ev.eyes()[0].count, 0u);
  const int64_t start = t;
  step(true, true);
  step(true, false);  // the right eye opens first
  EXPECT_EQ(ev.eyes()[1].count, 1u);
  EXPECT_NEAR(ev.eyes()[1].last_ms, 66.666, 0.01);
  step(false, false);
  EXPECT_EQ(ev.eyes()[0].count, 1u);
  EXPECT_EQ(ev.eyes()[0].last_start_us, start);
  EXPECT_NEAR(ev.eyes()[0].last_ms, 99.999, 0.01);
  EXPECT_FALSE(ev.eyes()[0].closed_now);
  // A closure cut by a tracking loss is not counted.
  step(true, false);
  ev.lost();
  step(false, false);
  EXPECT_EQ(ev.eyes()[0].count, 1u);
  EXPECT_FALSE(ev.eyes()[0].closed_now);
}

// The tracker on real labelled frames: each clip's open frame for 1.5 s (the
// neutral), its frame with both eyes labelled shut, then open again.

void open_shut_open(const char* clip) {
  SCOPED_TRACE(clip);
  const std::string base = std::string(FT_TEST_DATA_DIR) + "/zju_" + clip;
  const cv::Mat open = cv::imread(base + "_open.png", cv::IMREAD_GRAYSCALE);
  const cv::Mat shut = cv::imread(base + "_shut.png", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(open.empty());
  ASSERT_FALSE(shut.empty());
  ft_tracker* t = nullptr;
  ASSERT_EQ(ft_create(nullptr, &t), FT_OK) << ft_last_error();
  std::unique_ptr<ft_tracker, void (*)(ft_tracker*)> guard(t, ft_destroy);
  int64_t ts = 0;
  ft_state s{};
  for (int k = 0; k < 45; ++k) s = ft::test::push_gray(t, open, ts += 33333);
  ASSERT_EQ(s.tracking, FT_TRACKING_TRACKING);
  for (int e : {FT_AU_LEFT_EYE_CLOSED, FT_AU_RIGHT_EYE_CLOSED}) {
    EXPECT_LT(std::abs(s.au[e]), 0.2f) << clip << " open, AU " << e;
    EXPECT_GT(s.au_std[e], 0.0f);
  }
  EXPECT_EQ(s.eye_closed_now[0] + s.eye_closed_now[1], 0);
  const float open_mm = s.eyelid_mm[0];
  EXPECT_GT(open_mm, 0.0f);
  s = ft::test::push_gray(t, shut, ts += 33333);
  ASSERT_EQ(s.tracking, FT_TRACKING_TRACKING);
  for (int e : {FT_AU_LEFT_EYE_CLOSED, FT_AU_RIGHT_EYE_CLOSED})
    EXPECT_GE(s.au[e], FT_EYE_CLOSED_AT) << clip << " shut, AU " << e;
  EXPECT_EQ(s.eye_closed_now[0], 1);
  EXPECT_EQ(s.eye_closed_now[1], 1);
  EXPECT_LT(s.eyelid_mm[0], 0.4f * open_mm);
  EXPECT_EQ(s.last_closure_start_us[0], ts);
  s = ft::test::push_gray(t, open, ts += 33333);
  for (int e = 0; e < 2; ++e) {
    EXPECT_EQ(s.eye_closed_now[e], 0);
    EXPECT_EQ(s.blink_count[e], 1u);
    EXPECT_NEAR(s.last_closure_ms[e], 33.333f, 0.01f);
  }
  ASSERT_EQ(ft_reset(t), FT_OK);
  s = ft::test::push_gray(t, open, ts += 33333);
  EXPECT_EQ(s.blink_count[0], 0u);
}

TEST(EyeClosureFrames, FrontalNoGlasses) { open_shut_open("000001M_FNN"); }
TEST(EyeClosureFrames, CameraBelowTheFace) { open_shut_open("000004M_UNN"); }
TEST(EyeClosureFrames, BlackFrameGlasses) { open_shut_open("000006M_FBN"); }

}  // namespace

// Pose -> pointer mapping on scripted states: dead zone, gain curve, speed
// limit, direction, recentre, auto-recentre, absolute mode, smoothing lag,
// freeze on loss and low confidence.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "mouse_script.h"

namespace ft::test {
namespace {

// A linear curve with no smoothing, so expected speeds are easy to state.
MouseConfig linear_config() {
  MouseConfig c = default_mouse_config();
  c.dead_zone_deg = 2.0f;
  c.range_deg = 10.0f;
  c.exponent = 1.0f;
  c.max_speed_px_s = 1000.0f;
  c.smoothing = 0.0f;
  c.screen_width = 100000;  // wide enough that no test motion reaches an edge
  c.screen_height = 100000;
  return c;
}

TEST(MouseMapping, InsideTheDeadZoneThePointerStaysStill) {
  Script s(linear_config());
  s.settle(0, 0);  // neutral
  MouseEvent sum = s.hold(50, 1.9f, -1.9f);
  EXPECT_EQ(sum.dx, 0);
  EXPECT_EQ(sum.dy, 0);
}

TEST(MouseMapping, TurningLeftOrLookingUpMovesThePointerLeftOrUp) {
  Script s(linear_config());
  s.settle(0, 0);
  MouseEvent left_up = s.hold(10, 6.0f, 6.0f);  // own left, up
  EXPECT_LT(left_up.dx, 0);
  EXPECT_LT(left_up.dy, 0);
  MouseEvent right_down = s.hold(10, -6.0f, -6.0f);
  EXPECT_GT(right_down.dx, 0);
  EXPECT_GT(right_down.dy, 0);
}

TEST(MouseMapping, SpeedFollowsTheGainCurveAndStopsAtMaxSpeed) {
  Script s(linear_config());
  s.settle(0, 0);
  // 25 frames = 1 s. 7 deg = 5 past the dead zone of a 10 deg range: half speed.
  EXPECT_NEAR(s.hold(25, -7.0f, 0).dx, 500, 2);
  EXPECT_NEAR(s.hold(25, -12.0f, 0).dx, 1000, 2);  // the whole range
  EXPECT_NEAR(s.hold(25, -40.0f, 0).dx, 1000, 2);  // beyond it: clamped to max speed
}

TEST(MouseMapping, ExponentBendsTheCurve) {
  MouseConfig c = linear_config();
  c.exponent = 2.0f;
  Script s(c);
  s.settle(0, 0);
  EXPECT_NEAR(s.hold(25, 0, -7.0f).dy, 250, 2);  // (0.5)^2 of max speed
}

TEST(MouseMapping, SlowSpeedsStillMoveThroughCarriedSubpixels) {
  MouseConfig c = linear_config();
  c.max_speed_px_s = 10.0f;  // 0.4 px per frame at full range
  Script s(c);
  s.settle(0, 0);
  EXPECT_NEAR(s.hold(50, -12.0f, 0).dx, 20, 1);
}

TEST(MouseMapping, TheFirstTrackedPoseIsNeutralAndRecenterTakesANewOne) {
  Script s(linear_config());
  s.settle(10.0f, 5.0f);  // the user sits turned: that is neutral
  EXPECT_EQ(s.hold(25, 10.0f, 5.0f).dx, 0);
  EXPECT_LT(s.hold(25, 20.0f, 5.0f).dx, 0);  // turned 10 deg further
  s.mouse().recenter();
  MouseEvent after = s.hold(25, 20.0f, 5.0f);
  EXPECT_EQ(after.dx, 0);
  EXPECT_EQ(after.dy, 0);
}

TEST(MouseMapping, NeutralIsTheMeanOfTheFirstFramesNotOneNoisyFrame) {
  Script s(linear_config());
  for (int i = 0; i < 10; ++i) s.frame(i % 2 ? 3.0f : -3.0f, 0);  // jitter around 0
  EXPECT_EQ(s.hold(25, 0, 0).dx, 0);  // the first frame alone (-3 deg) would be past the dead zone
}

TEST(MouseMapping, AnglesWrapAroundTheCircle) {
  Script s(linear_config());
  s.settle(179.0f, 0);
  // -177 is 4 deg past 179, not 356 deg back: 2 deg past the dead zone = 200 px/s, leftward.
  EXPECT_NEAR(s.hold(25, -177.0f, 0).dx, -200, 2);
}

TEST(MouseMapping, AutoRecenterDriftsNeutralTowardAHeldPose) {
  MouseConfig c = linear_config();
  c.auto_recenter_s = 1.0f;
  Script drifting(c);
  Script fixed(linear_config());
  drifting.settle(0, 0);
  fixed.settle(0, 0);
  drifting.hold(125, -12.0f, 0);  // 5 s turned: neutral follows
  fixed.hold(125, -12.0f, 0);
  EXPECT_EQ(drifting.hold(25, -12.0f, 0).dx, 0);
  EXPECT_NEAR(fixed.hold(25, -12.0f, 0).dx, 1000, 2);
}

TEST(MouseMapping, LosingTheFaceFreezesThePointerAndResumesWithoutAJump) {
  Script s(linear_config());
  s.settle(0, 0);
  s.hold(10, -12.0f, 0);  // moving right at 40 px / frame
  MouseEvent e = s.lost();
  EXPECT_EQ(e.frozen, 1);
  EXPECT_EQ(e.dx, 0);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(s.lost().dx, 0);
  MouseEvent back = s.frame(-12.0f, 0);
  EXPECT_EQ(back.frozen, 0);
  EXPECT_LE(back.dx, 40);
}

TEST(MouseMapping, LowConfidenceFreezesThePointer) {
  Script s(linear_config());
  s.settle(0, 0);
  TrackState weak = face_state(5000000, -12.0f, 0);
  weak.confidence = 0.3f;  // below the default 0.5
  MouseEvent e = s.push(weak);
  EXPECT_EQ(e.frozen, 1);
  EXPECT_EQ(e.dx, 0);
}

TEST(MouseMapping, ATrackedStateWithoutAPoseFreezesThePointer) {
  Script s(linear_config());
  s.settle(0, 0);
  TrackState landmarks_only = face_state(9000000, -12.0f, 0);
  std::memset(landmarks_only.quaternion, 0, sizeof(landmarks_only.quaternion));
  MouseEvent e = s.push(landmarks_only);
  EXPECT_EQ(e.frozen, 1);
  EXPECT_EQ(e.dx, 0);
}

TEST(MouseMapping, SmoothingAddsAtMostOneFrameOfLag) {
  for (float smoothing : {0.0f, 0.5f, 1.0f}) {
    MouseConfig c = linear_config();
    c.smoothing = smoothing;
    Script s(c);
    s.settle(0, 0);
    // Step to full speed (40 px / frame); lag = motion missing / motion per frame.
    int moved = s.hold(50, -12.0f, 0).dx;
    double lag_frames = (50 * 40.0 - moved) / 40.0;
    EXPECT_LE(lag_frames, 1.0 + 1.0 / 40) << "smoothing " << smoothing;
    if (smoothing == 0.0f) {
      EXPECT_LE(lag_frames, 1.0 / 40);
    }
    if (smoothing == 1.0f) {
      EXPECT_GT(lag_frames, 0.5) << "smoothing must smooth";
    }
  }
}

TEST(MouseMapping, AbsoluteModeMapsTheSpanToTheScreen) {
  MouseConfig c = default_mouse_config();
  c.mode = MouseMode::kAbsolute;
  c.smoothing = 0.0f;
  Script s(c);  // 1920x1080, 30 x 20 degrees
  MouseEvent centre = s.settle(3.0f, -2.0f);
  EXPECT_EQ(centre.x, 960);
  EXPECT_EQ(centre.y, 540);
  MouseEvent e = s.frame(3.0f - 7.5f, -2.0f - 5.0f);  // a quarter span right and down
  EXPECT_EQ(e.x, 960 + 480);
  EXPECT_EQ(e.y, 540 + 270);
  EXPECT_EQ(e.dx, 480);
  MouseEvent edge = s.frame(-60.0f, 40.0f);  // far off: clamped to the screen
  EXPECT_EQ(edge.x, 1919);
  EXPECT_EQ(edge.y, 0);
  s.mouse().recenter();
  MouseEvent re = s.settle(-60.0f, 40.0f);
  EXPECT_EQ(re.x, 960);
  EXPECT_EQ(re.y, 540);
}

TEST(MouseMapping, NonFiniteStateIsRefusedWithoutChangingAnything) {
  Script s(linear_config());
  s.settle(0, 0);
  TrackState bad = face_state(9000000, NAN, 0);
  try {
    s.push(bad);
    FAIL() << "a NaN yaw was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), ft::Status::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("rotation_deg[0]"), std::string::npos);
  }
  EXPECT_EQ(s.frame(0, 0).dx, 0);
}

}  // namespace
}  // namespace ft::test

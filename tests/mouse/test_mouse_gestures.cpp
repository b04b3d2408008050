// Click gestures on scripted states: long blink vs normal blink, winks, mouth,
// hysteresis, pause, drag, dwell, and nothing without a face.
#include <gtest/gtest.h>

#include "mouse_script.h"

namespace ft::test {
namespace {

using AU = std::vector<std::pair<int, float>>;
const AU kOpen = {};
const AU kBothClosed = {{kAuEyesClosed, 0.9f}};
const AU kLeftClosed = {{kAuLeftEyeClosed, 0.9f}};
const AU kRightClosed = {{kAuRightEyeClosed, 0.9f}};
const AU kMouthOpen = {{kAuJawDrop, 0.8f}};

// Opens the eyes for a while, closes them for `ms`, opens them again.
MouseEvent close_for(Script& s, int ms, const AU& closed) {
  s.hold(5, 0, 0, kOpen);
  MouseEvent during = s.hold(frames_for_ms(ms), 0, 0, closed);
  MouseEvent after = s.hold(5, 0, 0, kOpen);
  during.clicks |= after.clicks;
  if (during.gesture == MouseAction::kNone) during.gesture = after.gesture;
  return during;
}

TEST(MouseGestures, ANormalBlinkOf150msDoesNotClick) {
  Script s(default_mouse_config());
  MouseEvent e = close_for(s, 150, kBothClosed);
  EXPECT_EQ(e.clicks, 0u);
  EXPECT_EQ(e.gesture, MouseAction::kNone);
}

TEST(MouseGestures, ALongBlinkOf800msClicksOnce) {
  Script s(default_mouse_config());
  MouseEvent e = close_for(s, 800, kBothClosed);
  EXPECT_EQ(e.clicks, static_cast<uint32_t>(kMouseButtonLeft));
  EXPECT_EQ(s.count_gestures(MouseAction::kLeftClick), 1);
}

TEST(MouseGestures, PerEyeClosuresTogetherAreABlinkNotAWink) {
  Script s(default_mouse_config());
  AU both = {{kAuLeftEyeClosed, 0.9f}, {kAuRightEyeClosed, 0.9f}};
  close_for(s, 800, both);
  EXPECT_EQ(s.count_gestures(MouseAction::kLeftClick), 1);   // the long blink
  EXPECT_EQ(s.count_gestures(MouseAction::kRightClick), 0);  // no wink right
}

TEST(MouseGestures, BothEyesAndPerEyeUnitsCountOnceNotSummed) {
  Script s(default_mouse_config());
  // Two units that move together at 0.35 each: 0.7 summed, but no eye is closed.
  s.hold(frames_for_ms(800), 0, 0, {{kAuEyesClosed, 0.35f}, {kAuLeftEyeClosed, 0.35f}});
  s.hold(5, 0, 0);
  EXPECT_EQ(s.count_gestures(MouseAction::kLeftClick), 0);
}

TEST(MouseGestures, WinksClickTheirMappedButtons) {
  Script s(default_mouse_config());
  EXPECT_EQ(close_for(s, 400, kLeftClosed).clicks, static_cast<uint32_t>(kMouseButtonLeft));
  EXPECT_EQ(close_for(s, 400, kRightClosed).clicks, static_cast<uint32_t>(kMouseButtonRight));
  EXPECT_EQ(close_for(s, 150, kRightClosed).clicks, 0u);  // too short to be deliberate
}

TEST(MouseGestures, AWinkMappedToDoubleClickClicksLeftTwice) {
  MouseConfig c = default_mouse_config();
  c.wink_right_action = MouseAction::kDoubleClick;
  Script s(c);
  MouseEvent e = close_for(s, 400, kRightClosed);
  EXPECT_EQ(e.gesture, MouseAction::kDoubleClick);
  EXPECT_EQ(e.clicks, static_cast<uint32_t>(kMouseButtonLeft));
}

TEST(MouseGestures, HysteresisKeepsAFlickeringClosureOneClosure) {
  Script s(default_mouse_config());
  // Hovers between the on (0.6) and off (0.45) thresholds: still closed.
  for (int i = 0; i < 30; ++i) s.frame(0, 0, {{kAuEyesClosed, i % 2 ? 0.77f : 0.50f}});
  EXPECT_EQ(s.count_gestures(MouseAction::kLeftClick), 1);
}

TEST(MouseGestures, ClosuresThatReopenEveryFrameNeverClick) {
  Script s(default_mouse_config());
  for (int i = 0; i < 40; ++i) s.frame(0, 0, {{kAuEyesClosed, i % 2 ? 0.9f : 0.2f}});
  EXPECT_EQ(s.count_gestures(MouseAction::kLeftClick), 0);
}

TEST(MouseGestures, TalkingDoesNotTriggerTheMouthGesture) {
  Script s(default_mouse_config());
  // Syllables: the jaw opens for 120 ms, closes for 80 ms, for 4 s.
  for (int i = 0; i < 100; ++i) s.frame(0, 0, {{kAuJawDrop, (i % 5) < 3 ? 0.7f : 0.1f}});
  // Partial openings below the on-threshold, held long.
  s.hold(50, 0, 0, {{kAuJawDrop, 0.45f}});
  EXPECT_EQ(s.count_gestures(MouseAction::kPauseToggle), 0);
}

TEST(MouseGestures, MouthOpenTogglesPauseWhichHoldsThePointerAndBlocksClicks) {
  Script s(default_mouse_config());
  s.settle(0, 0);
  MouseEvent open = s.hold(frames_for_ms(500), -5.0f, 0, kMouthOpen);  // aiming slowly
  EXPECT_EQ(open.paused, 1);
  EXPECT_EQ(open.dx, 0);  // held while the mouth gesture was in progress
  MouseEvent paused = s.hold(25, -10.0f, 0);
  EXPECT_EQ(paused.dx, 0);
  EXPECT_EQ(paused.paused, 1);
  EXPECT_EQ(close_for(s, 800, kBothClosed).clicks, 0u);  // no clicks while paused
  s.hold(frames_for_ms(500), 0, 0, kMouthOpen);
  s.hold(5, 0, 0);
  MouseEvent resumed = s.hold(25, -10.0f, 0);
  EXPECT_EQ(resumed.paused, 0);
  EXPECT_GT(resumed.dx, 0);
}

TEST(MouseGestures, ThePointerHoldsStillWhileAnEyeIsClosed) {
  Script s(default_mouse_config());
  s.settle(0, 0);
  EXPECT_EQ(s.hold(10, -5.0f, 0, kLeftClosed).dx, 0);
  EXPECT_GT(s.hold(10, -5.0f, 0, kOpen).dx, 0);
}

TEST(MouseGestures, AClosureUnitOnAnOpenLidDoesNotClickNorHoldThePointer) {
  // The 3D fit can read an open eye as closed (closure and upper-lid raiser
  // raised together): the fitted lid opening stays at its open value, and
  // that vetoes the latch.
  Script s(default_mouse_config());
  s.set_eyelids(7.0f, 7.0f);
  s.settle(0, 0);
  s.hold(5, 0, 0, kOpen);
  MouseEvent e = s.hold(frames_for_ms(1500), 0, 0, kRightClosed);
  s.hold(5, 0, 0, kOpen);
  EXPECT_EQ(s.count_gestures(MouseAction::kRightClick), 0);
  EXPECT_EQ(e.clicks, 0u);
  s.set_eyelids(7.0f, 6.5f);  // 0.93 of the open opening: still open
  s.hold(frames_for_ms(1500), 0, 0, kBothClosed);
  EXPECT_EQ(s.count_gestures(MouseAction::kLeftClick), 0);
  // The pointer is not held still by a closure the lids deny.
  s.set_eyelids(7.0f, 7.0f);
  MouseEvent moving = s.hold(10, 20, 0, kRightClosed);
  EXPECT_NE(moving.dx, 0);
}

TEST(MouseGestures, AClosureTheLidsConfirmStillClicks) {
  Script s(default_mouse_config());
  s.set_eyelids(7.0f, 7.0f);
  s.settle(0, 0);
  s.hold(10, 0, 0, kOpen);  // the open-eye opening: 7 mm
  s.set_eyelids(7.0f, 2.0f);  // the right lid down to 0.29 of it
  MouseEvent e = s.hold(frames_for_ms(400), 0, 0, kRightClosed);
  s.set_eyelids(7.0f, 7.0f);
  s.hold(5, 0, 0, kOpen);
  EXPECT_EQ(e.clicks, static_cast<uint32_t>(kMouseButtonRight));
  s.set_eyelids(2.5f, 2.0f);  // both
  s.hold(frames_for_ms(800), 0, 0, kBothClosed);
  EXPECT_EQ(s.count_gestures(MouseAction::kLeftClick), 1);
}

TEST(MouseGestures, NoOpenEyeSeenYetMeansNoEyeClick) {
  // A tracker that starts on closed-looking eyes has no open-eye opening to
  // compare with: no eye gesture until the eyes have been seen open.
  Script s(default_mouse_config());
  s.set_eyelids(2.0f, 2.0f);
  s.hold(frames_for_ms(800), 0, 0, kBothClosed);
  EXPECT_EQ(s.count_gestures(MouseAction::kLeftClick), 0);
}

TEST(MouseGestures, GesturesDoNotCountWhileTheHeadSteersThePointerFast) {
  Script s(default_mouse_config());
  s.settle(0, 0);
  // Turned far (full speed): an 800 ms closure is cross-talk or a blink on the way, not a click.
  MouseEvent fast = s.hold(frames_for_ms(800), -20.0f, 0, kBothClosed);
  EXPECT_EQ(fast.clicks, 0u);
  EXPECT_GT(fast.dx, 0) << "nor does it stall the pointer";
  s.hold(10, 0, 0);
  EXPECT_EQ(close_for(s, 800, kBothClosed).clicks, static_cast<uint32_t>(kMouseButtonLeft));  // at rest it does
}

TEST(MouseGestures, DragToggleHoldsTheLeftButtonUntilRepeated) {
  MouseConfig c = default_mouse_config();
  c.long_blink_action = MouseAction::kDragToggle;
  Script s(c);
  MouseEvent start = close_for(s, 800, kBothClosed);
  EXPECT_EQ(start.buttons, static_cast<uint32_t>(kMouseButtonLeft));
  EXPECT_EQ(start.clicks, 0u);
  EXPECT_EQ(s.hold(10, -10.0f, 0).buttons, static_cast<uint32_t>(kMouseButtonLeft));
  EXPECT_EQ(close_for(s, 800, kBothClosed).buttons, 0u);
}

TEST(MouseGestures, NothingFiresWithoutAFaceAndTimersRestartAfterALoss) {
  Script s(default_mouse_config());
  s.hold(frames_for_ms(450), 0, 0, kBothClosed);
  s.lost();
  s.hold(frames_for_ms(450), 0, 0, kBothClosed);  // 450 + 450 ms, but split by the loss
  s.hold(5, 0, 0);
  EXPECT_EQ(s.count_gestures(MouseAction::kLeftClick), 0);
}

MouseConfig dwell_config() {
  MouseConfig c = default_mouse_config();
  c.dwell_action = MouseAction::kLeftClick;
  c.dwell_ms = 1000;
  c.smoothing = 0.0f;
  return c;
}

TEST(MouseGestures, DwellClicksOnceAfterThePointerRests) {
  Script s(dwell_config());
  s.settle(0, 0);
  EXPECT_EQ(s.hold(25, 0, 0).clicks, 0u) << "resting where it started is not a chosen spot";
  s.hold(10, -10.0f, 0);                   // move somewhere
  MouseEvent short_rest = s.hold(20, 0, 0);  // 800 ms still
  EXPECT_EQ(short_rest.clicks, 0u);
  MouseEvent long_rest = s.hold(10, 0, 0);  // past 1000 ms
  EXPECT_EQ(long_rest.clicks, static_cast<uint32_t>(kMouseButtonLeft));
  s.hold(100, 0, 0);                            // resting on: no repeat
  EXPECT_EQ(s.count_gestures(MouseAction::kLeftClick), 1);
}

TEST(MouseGestures, DwellNeedsAFace) {
  Script s(dwell_config());
  s.settle(0, 0);
  s.hold(10, -10.0f, 0);
  s.hold(15, 0, 0);                      // 600 ms still
  for (int i = 0; i < 50; ++i) s.lost();  // the face goes away: no click
  EXPECT_EQ(s.count_gestures(MouseAction::kLeftClick), 0);
  s.hold(15, 0, 0);  // back, but the timer started over: 600 ms again
  EXPECT_EQ(s.count_gestures(MouseAction::kLeftClick), 0);
  s.hold(15, 0, 0);
  EXPECT_EQ(s.count_gestures(MouseAction::kLeftClick), 1);
}

TEST(MouseGestures, RecenterGestureTakesTheCurrentPose) {
  MouseConfig c = default_mouse_config();
  c.mouth_open_action = MouseAction::kRecenter;
  Script s(c);
  s.settle(0, 0);
  s.hold(frames_for_ms(500), -5.0f, 0, kMouthOpen);
  s.hold(10, -5.0f, 0);  // the new neutral is averaged
  EXPECT_EQ(s.hold(25, -5.0f, 0).dx, 0);
}

}  // namespace
}  // namespace ft::test

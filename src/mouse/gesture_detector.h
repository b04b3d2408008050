// ft::GestureDetector - deliberate face gestures from animation units.
//
// Represents: the click gestures of a head mouse, each firing at most once per
// occurrence:
//  - long blink: both eyes closed for long_blink_ms;
//  - wink left / right: that eye closed and the other open for wink_ms;
//  - mouth open: jaw drop held for mouth_open_ms;
//  - dwell: the pointer within dwell_radius_px for dwell_ms (armed again only
//    after it leaves that radius, so a resting pointer clicks once, not forever).
// An eye's closure is its own (kAuLeftEyeClosed / kAuRightEyeClosed), or kAuEyesClosed
// when the state carries no per-eye closure at all (a state from elsewhere
// with only the both-eyes unit; never the two summed or maxed, which would
// read half of a wink into the open eye: eye_closure()), read
// through a hysteresis latch (on at eye_closed_on, off at eye_closed_off) and
// confirmed by the eye's fitted lid opening (class Eye below); the jaw through
// a latch with mouth_open_on / mouth_open_off. Short blinks (about 100-250 ms)
// and speech (brief, partial jaw openings) stay below the durations or the
// on-threshold. After an eye gesture fires, the eyes must both open
// again before the next one can start (a long blink that ends with one eye
// lingering is not also a wink).
// Requires: a checked config; dt_s >= 0.
// Promises: nothing fires while no face is usable; every timer restarts then.
// Thread safety: none; the head mouse serialises calls.
#pragma once

#include "kernel/animation_units.h"
#include "mouse/mouse_config.h"

namespace ft {

enum class Gesture { None, LongBlink, WinkLeft, WinkRight, MouthOpen, Dwell };

const char* gesture_name(Gesture g);

// The closure the gestures read for the eye whose AU index is `own`.
float eye_closure(const float* au, int own);

// A two-threshold switch: on at >= on, off at <= off.
class Hysteresis {
 public:
  Hysteresis(float on, float off) : on_(on), off_(off) {}
  bool update(float value);
  bool active() const { return active_; }
  void reset() { active_ = false; }

 private:
  float on_, off_;
  bool active_ = false;
};

// One eye: the latch on its closure (1 = shut, measured on the frame's lid
// landmarks against the user's neutral), confirmed by its lid opening
// (TrackState.eyelid_mm) against its own open-eye opening, averaged over the
// frames its latch reads open (time constant kOpenAverageS). The tracker's
// opening is the same measurement in mm, so the confirmation matters for
// states from elsewhere (a replayed CSV, another tracker's closure). On the
// synthetic "lids" scenario shut eyes read about 1 and half-lowered lids about
// 0.55, below the default on-threshold 0.6 (docs/mouse.md, bench/eyes/eye_closure.py).
// An eye counts as closed only while its latch is on and its opening is at most
// kClosedOpeningFraction of the open one. A state without an opening (<= 0 mm,
// e.g. a replayed CSV without those columns) leaves the latch alone in charge.
class Eye {
 public:
  static constexpr double kOpenAverageS = 2.0;
  static constexpr double kClosedOpeningFraction = 0.5;
  Eye(float closed_on, float closed_off) : latch_(closed_on, closed_off) {}
  // closure: the eye's closure; mm: its fitted lid opening (<= 0: none).
  void update(float closure, float mm, double dt_s);
  // The latch is on and the lid agrees; never before an open eye was seen,
  // unless the state carries no opening at all.
  bool closed() const;
  void reset();

 private:
  Hysteresis latch_;
  double open_mm_ = 0.0;  // 0: none seen yet
  float mm_ = 0.0f;       // this state's opening
};

struct GestureInput {
  const float* au = nullptr;  // kAuCount animation units of the state
  const float* eyelid_mm = nullptr;  // the state's eyelid_mm[2] (subject's left, right); may be null
  double dt_s = 0;
  bool usable = false;        // face tracked with enough confidence
};

class GestureDetector {
 public:
  explicit GestureDetector(const MouseConfig& config);
  // Eyes and mouth; call once per state, before the pointer moves.
  Gesture update_face(const GestureInput& in);
  // Dwell, from the pointer position after this state's motion.
  Gesture update_dwell(int x, int y, double dt_s, bool enabled);
  // True while an eye or the mouth is closed/open: the pointer is held still
  // so a click lands where the user aimed.
  bool gesture_in_progress() const;
  // After any click the dwell must be re-armed by moving away.
  void disarm_dwell() { dwell_armed_ = false; }

 private:
  Gesture update_eyes(double dt_s);
  Gesture update_mouth(double dt_s);
  void reset();

  MouseConfig config_;
  Eye left_eye_, right_eye_;
  Hysteresis mouth_;
  Gesture eye_pose_ = Gesture::None;  // what the eyes are doing now
  double eye_elapsed_s_ = 0;
  bool eye_spent_ = false;
  double mouth_elapsed_s_ = 0;
  bool mouth_spent_ = false;
  bool mouth_timing_ = false;
  int dwell_x_ = 0, dwell_y_ = 0;
  double dwell_elapsed_s_ = 0;
  bool dwell_armed_ = false;
  bool dwell_anchored_ = false;
};

}  // namespace ft

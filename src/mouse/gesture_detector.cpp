#include "mouse/gesture_detector.h"

#include <algorithm>
#include <cmath>

namespace ft {

const char* gesture_name(Gesture g) {
  switch (g) {
    case Gesture::LongBlink: return "long_blink";
    case Gesture::WinkLeft: return "wink_left";
    case Gesture::WinkRight: return "wink_right";
    case Gesture::MouthOpen: return "mouth_open";
    case Gesture::Dwell: return "dwell";
    case Gesture::None: break;
  }
  return "none";
}

void Eye::update(float closure, float mm, double dt_s) {
  latch_.update(closure);
  mm_ = mm;
  if (mm <= 0.0f || latch_.active()) return;  // no measure, or an eye that may be closing
  if (open_mm_ <= 0.0) {
    open_mm_ = mm;
    return;
  }
  const double k = std::min(1.0, dt_s / kOpenAverageS);
  open_mm_ += k * (static_cast<double>(mm) - open_mm_);
}

bool Eye::closed() const {
  if (!latch_.active()) return false;
  if (mm_ <= 0.0f) return true;  // no opening in this state: the latch decides alone
  return open_mm_ > 0.0 && static_cast<double>(mm_) <= kClosedOpeningFraction * open_mm_;
}

void Eye::reset() {
  latch_.reset();
  open_mm_ = 0.0;
  mm_ = 0.0f;
}

float eye_closure(const float* au, int own) {
  // The two eyes' mean would carry half of a wink's closure into the open eye
  // (a wink read as a blink): the eyes' own closures decide whenever the state
  // has any.
  const bool per_eye = au[kAuLeftEyeClosed] != 0.0f || au[kAuRightEyeClosed] != 0.0f;
  return per_eye ? au[own] : au[kAuEyesClosed];
}

bool Hysteresis::update(float value) {
  if (!active_ && value >= on_) active_ = true;
  else if (active_ && value <= off_) active_ = false;
  return active_;
}

GestureDetector::GestureDetector(const MouseConfig& config)
    : config_(config),
      left_eye_(config.eye_closed_on, config.eye_closed_off),
      right_eye_(config.eye_closed_on, config.eye_closed_off),
      mouth_(config.mouth_open_on, config.mouth_open_off) {}

void GestureDetector::reset() {
  left_eye_.reset();
  right_eye_.reset();
  mouth_.reset();
  eye_pose_ = Gesture::None;
  eye_elapsed_s_ = mouth_elapsed_s_ = dwell_elapsed_s_ = 0;
  eye_spent_ = mouth_spent_ = mouth_timing_ = false;
}

bool GestureDetector::gesture_in_progress() const {
  return left_eye_.closed() || right_eye_.closed() || mouth_.active();
}

Gesture GestureDetector::update_face(const GestureInput& in) {
  if (!in.usable) {
    reset();
    return Gesture::None;
  }
  const float left_mm = in.eyelid_mm != nullptr ? in.eyelid_mm[0] : 0.0f;
  const float right_mm = in.eyelid_mm != nullptr ? in.eyelid_mm[1] : 0.0f;
  left_eye_.update(eye_closure(in.au, kAuLeftEyeClosed), left_mm, in.dt_s);
  right_eye_.update(eye_closure(in.au, kAuRightEyeClosed), right_mm, in.dt_s);
  mouth_.update(in.au[kAuJawDrop]);
  Gesture eyes = update_eyes(in.dt_s);
  Gesture jaw = update_mouth(in.dt_s);
  return eyes != Gesture::None ? eyes : jaw;
}

Gesture GestureDetector::update_eyes(double dt_s) {
  bool left = left_eye_.closed(), right = right_eye_.closed();
  Gesture pose = left && right ? Gesture::LongBlink
                 : left        ? Gesture::WinkLeft
                 : right       ? Gesture::WinkRight
                               : Gesture::None;
  if (pose == Gesture::None) {
    eye_pose_ = Gesture::None;
    eye_spent_ = false;
    eye_elapsed_s_ = 0;
    return Gesture::None;
  }
  if (pose != eye_pose_) {  // a new pose starts its own timer at this frame
    eye_pose_ = pose;
    eye_elapsed_s_ = 0;
    return Gesture::None;
  }
  eye_elapsed_s_ += dt_s;
  if (eye_spent_) return Gesture::None;
  int needed_ms = pose == Gesture::LongBlink ? config_.long_blink_ms : config_.wink_ms;
  if (eye_elapsed_s_ * 1000.0 < needed_ms) return Gesture::None;
  eye_spent_ = true;
  return pose;
}

Gesture GestureDetector::update_mouth(double dt_s) {
  if (!mouth_.active()) {
    mouth_timing_ = mouth_spent_ = false;
    mouth_elapsed_s_ = 0;
    return Gesture::None;
  }
  if (!mouth_timing_) {  // the timer starts at the first open frame
    mouth_timing_ = true;
    return Gesture::None;
  }
  mouth_elapsed_s_ += dt_s;
  if (mouth_spent_ || mouth_elapsed_s_ * 1000.0 < config_.mouth_open_ms) return Gesture::None;
  mouth_spent_ = true;
  return Gesture::MouthOpen;
}

Gesture GestureDetector::update_dwell(int x, int y, double dt_s, bool enabled) {
  if (config_.dwell_action == MouseAction::kNone) return Gesture::None;
  if (!enabled) {
    dwell_elapsed_s_ = 0;
    return Gesture::None;
  }
  if (!dwell_anchored_) {  // where the pointer starts is not a chosen spot: not armed
    dwell_anchored_ = true;
    dwell_x_ = x;
    dwell_y_ = y;
    return Gesture::None;
  }
  double moved = std::hypot(x - dwell_x_, y - dwell_y_);
  if (moved > config_.dwell_radius_px) {  // left the spot: a new one, armed
    dwell_x_ = x;
    dwell_y_ = y;
    dwell_elapsed_s_ = 0;
    dwell_armed_ = true;
    return Gesture::None;
  }
  if (!dwell_armed_) return Gesture::None;
  dwell_elapsed_s_ += dt_s;
  if (dwell_elapsed_s_ * 1000.0 < config_.dwell_ms) return Gesture::None;
  dwell_armed_ = false;
  return Gesture::Dwell;
}

}  // namespace ft

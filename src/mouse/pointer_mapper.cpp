#include "mouse/pointer_mapper.h"

#include <algorithm>
#include <cmath>

namespace ft {

namespace {
// A neutral pose is the mean over this long: one frame's noise (or a filter
// still settling) does not become a permanent offset.
constexpr double kNeutralWindowS = 0.3;

// Angles are compared on the circle: a pose near +-180 deg must not jump by 360.
double wrap_deg(double a) { return std::remainder(a, 360.0); }
}  // namespace

PointerMapper::PointerMapper(const MouseConfig& config) : config_(config) {
  x_ = config_.screen_width / 2;
  y_ = config_.screen_height / 2;
  fx_ = x_;
  fy_ = y_;
}

double PointerMapper::gain(double offset_deg) const {
  double past = (std::fabs(offset_deg) - config_.dead_zone_deg) / config_.range_deg;
  if (past <= 0.0) return 0.0;
  double speed = config_.max_speed_px_s * std::pow(std::min(past, 1.0), config_.exponent);
  return offset_deg < 0 ? -speed : speed;
}

bool PointerMapper::collect_neutral(const PointerInput& in) {
  if (!collecting_) {
    collecting_ = true;
    first_yaw_ = in.yaw_deg;
    first_pitch_ = in.pitch_deg;
    sum_yaw_ = sum_pitch_ = collected_s_ = 0;
    samples_ = 0;
  } else {
    collected_s_ += in.dt_s;
  }
  sum_yaw_ += wrap_deg(in.yaw_deg - first_yaw_);
  sum_pitch_ += wrap_deg(in.pitch_deg - first_pitch_);
  ++samples_;
  if (collected_s_ + 1e-9 < kNeutralWindowS) return true;
  neutral_yaw_ = first_yaw_ + sum_yaw_ / samples_;
  neutral_pitch_ = first_pitch_ + sum_pitch_ / samples_;
  recenter_pending_ = collecting_ = false;
  vx_ = vy_ = carry_x_ = carry_y_ = 0;
  if (config_.mode == MouseMode::kAbsolute) {
    fx_ = config_.screen_width / 2;
    fy_ = config_.screen_height / 2;
  }
  return false;
}

double PointerMapper::commanded_speed(double yaw_deg, double pitch_deg) const {
  if (config_.mode != MouseMode::kRelative || recenter_pending_) return 0.0;
  return std::hypot(gain(wrap_deg(yaw_deg - neutral_yaw_)), gain(wrap_deg(pitch_deg - neutral_pitch_)));
}

void PointerMapper::drift_neutral(const PointerInput& in) {
  if (config_.auto_recenter_s <= 0.0f) return;
  double k = 1.0 - std::exp(-in.dt_s / config_.auto_recenter_s);
  neutral_yaw_ += wrap_deg(in.yaw_deg - neutral_yaw_) * k;
  neutral_pitch_ += wrap_deg(in.pitch_deg - neutral_pitch_) * k;
}

PointerMotion PointerMapper::update(const PointerInput& in) {
  if (!in.usable) {
    vx_ = vy_ = carry_x_ = carry_y_ = 0;  // resume from rest, never with a stale velocity
    collecting_ = false;                   // a neutral is averaged over unbroken tracking
    return move_by(0, 0);
  }
  if (recenter_pending_ && collect_neutral(in)) return move_by(0, 0);
  drift_neutral(in);
  // Rotations to the subject's left (yaw > 0) and up (pitch > 0) move the
  // pointer left and up: screen x grows rightward, y downward.
  double off_yaw = -wrap_deg(in.yaw_deg - neutral_yaw_);
  double off_pitch = -wrap_deg(in.pitch_deg - neutral_pitch_);
  if (in.hold) {
    vx_ = vy_ = 0;
    if (config_.mode == MouseMode::kAbsolute) {
      fx_ = x_;
      fy_ = y_;
    }
    return move_by(0, 0);
  }
  return config_.mode == MouseMode::kAbsolute ? move_absolute(off_yaw, off_pitch)
                                           : move_relative(off_yaw, off_pitch, in.dt_s);
}

PointerMotion PointerMapper::move_relative(double off_yaw, double off_pitch, double dt_s) {
  double c = smoothing_coefficient();
  vx_ = c * vx_ + (1.0 - c) * gain(off_yaw);
  vy_ = c * vy_ + (1.0 - c) * gain(off_pitch);
  double mx = vx_ * dt_s + carry_x_, my = vy_ * dt_s + carry_y_;
  double ix = std::trunc(mx), iy = std::trunc(my);
  carry_x_ = mx - ix;
  carry_y_ = my - iy;
  return move_by(static_cast<int>(ix), static_cast<int>(iy));
}

PointerMotion PointerMapper::move_absolute(double off_yaw, double off_pitch) {
  double w = config_.screen_width, h = config_.screen_height;
  double tx = std::clamp(w / 2 + off_yaw / config_.absolute_span_deg[0] * w, 0.0, w - 1);
  double ty = std::clamp(h / 2 + off_pitch / config_.absolute_span_deg[1] * h, 0.0, h - 1);
  double c = smoothing_coefficient();
  fx_ = c * fx_ + (1.0 - c) * tx;
  fy_ = c * fy_ + (1.0 - c) * ty;
  return move_by(static_cast<int>(std::lround(fx_)) - x_, static_cast<int>(std::lround(fy_)) - y_);
}

PointerMotion PointerMapper::move_by(int dx, int dy) {
  x_ = std::clamp(x_ + dx, 0, config_.screen_width - 1);
  y_ = std::clamp(y_ + dy, 0, config_.screen_height - 1);
  return {dx, dy, x_, y_};
}

}  // namespace ft

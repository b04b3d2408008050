// ft::PointerMapper - head rotation -> pointer motion.
//
// Represents: the pointer of a head mouse. Relative mode: the rotation away
// from a neutral pose sets the pointer velocity per axis through a gain curve
//   speed = max_speed * clamp((|angle| - dead_zone) / range, 0, 1)^exponent
// Absolute mode: the rotation away from neutral maps linearly to a screen
// position (absolute_span_deg covers the whole screen), centre = neutral.
// Turning to one's own left or looking up moves the pointer left or up.
// The neutral is the mean pose over the first 0.3 s of unbroken tracking, or
// over the 0.3 s after recenter() (the pointer holds still meanwhile); with auto_recenter_s > 0 it drifts slowly toward the
// current pose (users slide in their chairs). Smoothing is one pole on the
// velocity (relative) or position (absolute) with coefficient smoothing / 2,
// so its mean lag is at most one frame. Sub-pixel motion is carried over so
// slow speeds still move the pointer.
// Requires: a checked config; dt_s >= 0.
// Promises: no motion while the pose is unusable (lost / low confidence) or
// held (paused, gesture in progress), and no jump when motion resumes.
// Thread safety: none; the head mouse serialises calls.
#pragma once

#include "mouse/mouse_config.h"

namespace ft {

struct PointerInput {
  double yaw_deg = 0, pitch_deg = 0;
  double dt_s = 0;
  bool usable = false;  // a face is tracked with enough confidence
  bool hold = false;    // keep the pointer where it is (pose still followed for neutral)
};

struct PointerMotion {
  int dx = 0, dy = 0;
  int x = 0, y = 0;
};

class PointerMapper {
 public:
  explicit PointerMapper(const MouseConfig& config);
  PointerMotion update(const PointerInput& in);
  void recenter() { recenter_pending_ = true; }
  // Relative mode: how fast the pose asks the pointer to move, px/s (0 before
  // a neutral is known, and always 0 in absolute mode).
  double commanded_speed(double yaw_deg, double pitch_deg) const;
  int x() const { return x_; }
  int y() const { return y_; }

 private:
  double gain(double offset_deg) const;
  // Averages the pose into a new neutral; true while still collecting.
  bool collect_neutral(const PointerInput& in);
  void drift_neutral(const PointerInput& in);
  PointerMotion move_relative(double off_yaw, double off_pitch, double dt_s);
  PointerMotion move_absolute(double off_yaw, double off_pitch);
  PointerMotion move_by(int dx, int dy);
  double smoothing_coefficient() const { return 0.5 * config_.smoothing; }

  MouseConfig config_;
  bool recenter_pending_ = true;
  double neutral_yaw_ = 0, neutral_pitch_ = 0;
  bool collecting_ = false;
  double first_yaw_ = 0, first_pitch_ = 0, sum_yaw_ = 0, sum_pitch_ = 0, collected_s_ = 0;
  int samples_ = 0;
  double vx_ = 0, vy_ = 0;            // smoothed velocity, px/s (relative)
  double carry_x_ = 0, carry_y_ = 0;  // sub-pixel motion not yet sent
  double fx_ = 0, fy_ = 0;            // smoothed position (absolute)
  int x_ = 0, y_ = 0;                 // pointer position, pixels
};

}  // namespace ft

#include "mouse/head_mouse.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "mouse/mouse_config.h"

namespace ft {

namespace {

// A longer gap between states (a stall, a replay that jumps) counts as this
// much, so neither the pointer nor a gesture timer leaps.
constexpr double kMaxStepSeconds = 0.25;

// Face gestures count only while the pose commands less than this share of
// max_speed_px_s (relative mode).
constexpr double kSteeringFraction = 0.25;

// A tracked state without a measured pose (landmarks only, no 3D stage) has an
// all-zero quaternion: it cannot steer the pointer.
bool has_pose(const TrackState& s) {
  const float* q = s.quaternion;
  return q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] > 0.5f;
}

bool usable_state(const TrackState& s, float min_confidence) {
  return s.tracking == Tracking::kTracking && s.confidence >= min_confidence && has_pose(s);
}

void check_state(const TrackState& s) {
  if (s.tracking != Tracking::kTracking) return;  // nothing of it is read
  if (!std::isfinite(s.confidence)) throw Error(Status::kInvalidArgument, "state.confidence is not finite");
  for (int i = 0; i < 2; ++i)
    if (!std::isfinite(s.rotation_deg[i]))
      throw Error(Status::kInvalidArgument, format("state.rotation_deg[%d] is not finite", i));
  for (int i = 0; i < kAuCount; ++i)
    if (!std::isfinite(s.au[i])) throw Error(Status::kInvalidArgument, format("state.au[%d] is not finite", i));
}

}  // namespace

HeadMouse::HeadMouse(const MouseConfig& config, std::unique_ptr<MouseSink> sink)
    : config_(config), sink_(std::move(sink)), pointer_(config), gestures_(config) {
  config_.hid_path = nullptr;  // used only to open the sink; the caller's string is not kept
}

std::unique_ptr<HeadMouse> HeadMouse::open(const MouseConfig& config) {
  check_mouse_config(config);
  return std::make_unique<HeadMouse>(config, open_mouse_sink(config));
}

double HeadMouse::step_seconds(int64_t timestamp_us) {
  double dt = 0.0;
  if (has_timestamp_ && timestamp_us > last_timestamp_us_)
    dt = std::min(static_cast<double>(timestamp_us - last_timestamp_us_) * 1e-6, kMaxStepSeconds);
  has_timestamp_ = true;
  last_timestamp_us_ = timestamp_us;
  return dt;
}

MouseAction HeadMouse::action_for(Gesture g) const {
  switch (g) {
    case Gesture::LongBlink: return config_.long_blink_action;
    case Gesture::WinkLeft: return config_.wink_left_action;
    case Gesture::WinkRight: return config_.wink_right_action;
    case Gesture::MouthOpen: return config_.mouth_open_action;
    case Gesture::Dwell: return config_.dwell_action;
    case Gesture::None: break;
  }
  return MouseAction::kNone;
}

void HeadMouse::apply(MouseAction action, Outcome& out) {
  bool allowed_while_paused = action == MouseAction::kPauseToggle || action == MouseAction::kRecenter;
  if (action == MouseAction::kNone || (paused_ && !allowed_while_paused)) return;
  out.action = action;
  PointerFrame& f = out.frame;
  switch (action) {
    case MouseAction::kLeftClick:
      if (held_ & kMouseButtonLeft) {
        held_ &= ~static_cast<uint32_t>(kMouseButtonLeft);  // a click during a drag drops it
      } else {
        f.click_buttons = kMouseButtonLeft;
        f.click_count = 1;
      }
      break;
    case MouseAction::kRightClick:
      f.click_buttons = kMouseButtonRight;
      f.click_count = 1;
      break;
    case MouseAction::kDoubleClick:
      held_ &= ~static_cast<uint32_t>(kMouseButtonLeft);
      f.click_buttons = kMouseButtonLeft;
      f.click_count = 2;
      break;
    case MouseAction::kDragToggle:
      held_ ^= kMouseButtonLeft;
      break;
    case MouseAction::kPauseToggle:
      paused_ = !paused_;
      break;
    case MouseAction::kRecenter:
      pointer_.recenter();
      break;
    default:
      break;
  }
  f.held_after = held_;
  gestures_.disarm_dwell();
}

MouseEvent HeadMouse::to_event(const Outcome& out, bool frozen) const {
  MouseEvent e;
  e.dx = out.frame.dx;
  e.dy = out.frame.dy;
  e.x = out.frame.x;
  e.y = out.frame.y;
  e.buttons = out.frame.held_after;
  e.clicks = out.frame.click_buttons;
  e.frozen = frozen;
  e.paused = paused_;
  e.gesture = out.action;
  return e;
}

MouseEvent HeadMouse::update(const TrackState& state) {
  check_state(state);
  MouseEvent event;
  EventCallback callback;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    double dt = step_seconds(state.timestamp_us);
    bool usable = usable_state(state, config_.min_confidence);
    // While the head steers the pointer fast, the face is not clicking: the
    // user aims first. This also keeps a fit's pose/expression cross-talk at
    // large rotations from clicking or stalling the pointer.
    bool steering = pointer_.commanded_speed(state.rotation_deg[0], state.rotation_deg[1]) >
                    kSteeringFraction * config_.max_speed_px_s;
    Gesture face = gestures_.update_face({state.au, state.eyelid_mm, dt, usable && !steering});
    PointerInput in;
    in.yaw_deg = state.rotation_deg[0];
    in.pitch_deg = state.rotation_deg[1];
    in.dt_s = dt;
    in.usable = usable;
    in.hold = paused_ || gestures_.gesture_in_progress();
    PointerMotion m = pointer_.update(in);
    bool dwell_enabled = usable && !paused_ && !gestures_.gesture_in_progress();
    Gesture dwell = gestures_.update_dwell(m.x, m.y, dt, dwell_enabled);

    Outcome out;
    out.frame.dx = m.dx;
    out.frame.dy = m.dy;
    out.frame.x = m.x;
    out.frame.y = m.y;
    out.frame.held_before = out.frame.held_after = held_;
    apply(action_for(face != Gesture::None ? face : dwell), out);
    event = to_event(out, !usable);
    callback = callback_;
    if (sink_) sink_->emit(out.frame);
  }
  if (callback) callback(event);
  return event;
}

void HeadMouse::recenter() {
  std::lock_guard<std::mutex> lock(mutex_);
  pointer_.recenter();
}

void HeadMouse::set_callback(EventCallback callback) {
  std::lock_guard<std::mutex> lock(mutex_);
  callback_ = std::move(callback);
}

void HeadMouse::release_buttons() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (held_ == 0) return;
  PointerFrame f;
  f.x = pointer_.x();
  f.y = pointer_.y();
  f.held_before = held_;
  held_ = 0;
  if (sink_) sink_->emit(f);
}

}  // namespace ft

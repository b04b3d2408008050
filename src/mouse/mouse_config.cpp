#include "mouse/mouse_config.h"

#include <cmath>

#include "common/error.h"
#include "image/frame.h"

namespace ft {

MouseConfig default_mouse_config() { return MouseConfig{}; }

const char* mouse_action_name(MouseAction action) {
  switch (action) {
    case MouseAction::kNone: return "none";
    case MouseAction::kLeftClick: return "left";
    case MouseAction::kRightClick: return "right";
    case MouseAction::kDoubleClick: return "double";
    case MouseAction::kDragToggle: return "drag";
    case MouseAction::kPauseToggle: return "pause";
    case MouseAction::kRecenter: return "recenter";
    default: return nullptr;
  }
}

namespace {

void require_range(double v, double lo, double hi, const char* field) {
  if (!std::isfinite(v) || v < lo || v > hi)
    throw Error(Status::kInvalidArgument,
                format("mouse config.%s = %g: must be a finite value in %g..%g", field, v, lo, hi));
}

void require_int_range(long v, long lo, long hi, const char* field) {
  if (v < lo || v > hi)
    throw Error(Status::kInvalidArgument, format("mouse config.%s = %ld: must be in %ld..%ld", field, v, lo, hi));
}

void require_action(MouseAction action, const char* field) {
  if (mouse_action_name(action) == nullptr)
    throw Error(Status::kInvalidArgument,
                format("mouse config.%s = %d is not an ft_mouse_action", field, static_cast<int>(action)));
}

void require_hysteresis(float on, float off, const char* on_field, const char* off_field) {
  require_range(on, 0.05, 2.0, on_field);
  require_range(off, 0.0, 2.0, off_field);
  if (off >= on)
    throw Error(Status::kInvalidArgument,
                format("mouse config.%s = %g must be below %s = %g (hysteresis)", off_field, off, on_field, on));
}

}  // namespace

void check_mouse_config(const MouseConfig& c) {
  if (c.sink != MouseSinkKind::kPoll && c.sink != MouseSinkKind::kUinput && c.sink != MouseSinkKind::kHid)
    throw Error(Status::kInvalidArgument,
                format("mouse config.sink = %d is not an ft_mouse_sink", static_cast<int>(c.sink)));
  if (c.mode != MouseMode::kRelative && c.mode != MouseMode::kAbsolute)
    throw Error(Status::kInvalidArgument,
                format("mouse config.mode = %d is not an ft_mouse_mode", static_cast<int>(c.mode)));
  bool hid_path = c.hid_path != nullptr && c.hid_path[0] != '\0';
  if (c.sink == MouseSinkKind::kHid && !hid_path && (c.hid_vendor_id == 0 || c.hid_product_id == 0))
    throw Error(Status::kInvalidArgument,
                "mouse config: the HID sink needs hid_path, or both hid_vendor_id and hid_product_id");
  require_int_range(c.screen_width, 1, kMaxDimension, "screen_width");
  require_int_range(c.screen_height, 1, kMaxDimension, "screen_height");
  require_range(c.dead_zone_deg, 0.0, 45.0, "dead_zone_deg");
  require_range(c.range_deg, 0.5, 90.0, "range_deg");
  require_range(c.exponent, 0.1, 5.0, "exponent");
  require_range(c.max_speed_px_s, 1.0, 100000.0, "max_speed_px_s");
  require_range(c.absolute_span_deg[0], 1.0, 180.0, "absolute_span_deg[0]");
  require_range(c.absolute_span_deg[1], 1.0, 180.0, "absolute_span_deg[1]");
  require_range(c.smoothing, 0.0, 1.0, "smoothing");
  require_range(c.auto_recenter_s, 0.0, 3600.0, "auto_recenter_s");
  require_range(c.min_confidence, 0.0, 1.0, "min_confidence");
  require_int_range(c.dwell_ms, 100, 60000, "dwell_ms");
  require_range(c.dwell_radius_px, 0.0, 1000.0, "dwell_radius_px");
  require_int_range(c.long_blink_ms, 50, 60000, "long_blink_ms");
  require_int_range(c.wink_ms, 50, 60000, "wink_ms");
  require_int_range(c.mouth_open_ms, 50, 60000, "mouth_open_ms");
  require_action(c.dwell_action, "dwell_action");
  require_action(c.long_blink_action, "long_blink_action");
  require_action(c.wink_left_action, "wink_left_action");
  require_action(c.wink_right_action, "wink_right_action");
  require_action(c.mouth_open_action, "mouth_open_action");
  require_hysteresis(c.eye_closed_on, c.eye_closed_off, "eye_closed_on", "eye_closed_off");
  require_hysteresis(c.mouth_open_on, c.mouth_open_off, "mouth_open_on", "mouth_open_off");
}

}  // namespace ft

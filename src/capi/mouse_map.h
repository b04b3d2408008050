// The C ABI's ft_mouse_config and ft_mouse_event as the head mouse's
// MouseConfig and MouseEvent.
//
// Represents: the one place the public mouse structs meet the core's. The
// sink, mode and action enums and the button bits have the values of their
// public counterparts, checked here at compile time, so they map by a cast
// (an unknown value reaches check_mouse_config unchanged); the fields are
// copied one by one, and each struct's size is checked against the last field
// mapped, so a field appended to a public struct stops the build until it is
// mapped here.
// Promises: public_mouse_config(default_mouse_config()) is what
// ft_mouse_config_init writes.
// Thread safety: pure functions.
#pragma once

#include <cstddef>

#include "capi/field_map.h"
#include "facetrack.h"
#include "mouse/mouse_config.h"

namespace ft {

#define FT_MOUSE_SAME(value, code) static_assert(static_cast<int32_t>(value) == (code), #code)
FT_MOUSE_SAME(MouseSinkKind::kPoll, FT_MOUSE_SINK_POLL);
FT_MOUSE_SAME(MouseSinkKind::kUinput, FT_MOUSE_SINK_UINPUT);
FT_MOUSE_SAME(MouseSinkKind::kHid, FT_MOUSE_SINK_HID);
FT_MOUSE_SAME(MouseMode::kRelative, FT_MOUSE_RELATIVE);
FT_MOUSE_SAME(MouseMode::kAbsolute, FT_MOUSE_ABSOLUTE);
FT_MOUSE_SAME(MouseAction::kNone, FT_ACTION_NONE);
FT_MOUSE_SAME(MouseAction::kLeftClick, FT_ACTION_LEFT_CLICK);
FT_MOUSE_SAME(MouseAction::kRightClick, FT_ACTION_RIGHT_CLICK);
FT_MOUSE_SAME(MouseAction::kDoubleClick, FT_ACTION_DOUBLE_CLICK);
FT_MOUSE_SAME(MouseAction::kDragToggle, FT_ACTION_DRAG_TOGGLE);
FT_MOUSE_SAME(MouseAction::kPauseToggle, FT_ACTION_PAUSE_TOGGLE);
FT_MOUSE_SAME(MouseAction::kRecenter, FT_ACTION_RECENTER);
FT_MOUSE_SAME(kMouseButtonLeft, FT_MOUSE_BUTTON_LEFT);
FT_MOUSE_SAME(kMouseButtonRight, FT_MOUSE_BUTTON_RIGHT);
FT_MOUSE_SAME(kMouseButtonMiddle, FT_MOUSE_BUTTON_MIDDLE);
#undef FT_MOUSE_SAME
static_assert(kEyeClosedAt == FT_EYE_CLOSED_AT, "FT_EYE_CLOSED_AT");
static_assert(field_map::ends_at<ft_mouse_config>(offsetof(ft_mouse_config, mouth_open_off), sizeof(float)),
              "ft_mouse_config gained a field: map it in CopyMouseConfigFields");
static_assert(field_map::ends_at<ft_mouse_event>(offsetof(ft_mouse_event, gesture), sizeof(int32_t)),
              "ft_mouse_event gained a field: map it in public_mouse_event");

inline MouseAction core_mouse_action(int32_t action) { return static_cast<MouseAction>(action); }

// Every field after struct_size, in either direction.
struct CopyMouseConfigFields {
  template <typename From, typename To>
  void operator()(const From& from, To& to) const {
    using field_map::assign;
    using field_map::copy_array;
    assign(from.sink, to.sink);
    assign(from.mode, to.mode);
    to.hid_path = from.hid_path;
    to.hid_vendor_id = from.hid_vendor_id;
    to.hid_product_id = from.hid_product_id;
    to.screen_width = from.screen_width;
    to.screen_height = from.screen_height;
    to.dead_zone_deg = from.dead_zone_deg;
    to.range_deg = from.range_deg;
    to.exponent = from.exponent;
    to.max_speed_px_s = from.max_speed_px_s;
    copy_array(from.absolute_span_deg, to.absolute_span_deg);
    to.smoothing = from.smoothing;
    to.auto_recenter_s = from.auto_recenter_s;
    to.min_confidence = from.min_confidence;
    to.dwell_ms = from.dwell_ms;
    to.dwell_radius_px = from.dwell_radius_px;
    assign(from.dwell_action, to.dwell_action);
    to.long_blink_ms = from.long_blink_ms;
    assign(from.long_blink_action, to.long_blink_action);
    to.wink_ms = from.wink_ms;
    assign(from.wink_left_action, to.wink_left_action);
    assign(from.wink_right_action, to.wink_right_action);
    to.mouth_open_ms = from.mouth_open_ms;
    assign(from.mouth_open_action, to.mouth_open_action);
    to.eye_closed_on = from.eye_closed_on;
    to.eye_closed_off = from.eye_closed_off;
    to.mouth_open_on = from.mouth_open_on;
    to.mouth_open_off = from.mouth_open_off;
  }
};

inline MouseConfig core_mouse_config(const ft_mouse_config& c) {
  return field_map::to_core<MouseConfig>(c, CopyMouseConfigFields{});
}
inline ft_mouse_config public_mouse_config(const MouseConfig& c) {
  return field_map::to_public<ft_mouse_config>(c, CopyMouseConfigFields{});
}

inline ft_mouse_event public_mouse_event(const MouseEvent& e) {
  ft_mouse_event out = field_map::blank_public<ft_mouse_event>();
  out.dx = e.dx;
  out.dy = e.dy;
  out.x = e.x;
  out.y = e.y;
  out.buttons = e.buttons;
  out.clicks = e.clicks;
  field_map::assign(e.frozen, out.frozen);
  field_map::assign(e.paused, out.paused);
  field_map::assign(e.gesture, out.gesture);
  return out;
}

}  // namespace ft

// The head mouse's settings and output, independent of the C ABI's
// ft_mouse_config and ft_mouse_event, with their defaults and checks.
//
// MouseConfig represents: how one HeadMouse maps pose to pointer motion and
// face gestures to actions, and where its output goes. Its defaults are the
// public ones: default_mouse_config() (a default MouseConfig) is what
// ft_mouse_config_init() writes (src/capi/mouse_map.h maps the fields both ways
// and checks that none is left out). check_mouse_config() refuses, with
// Status::kInvalidArgument and a message naming the field, every value the head
// mouse could not use (non-finite, out of range, unknown enum, off-threshold
// above on-threshold, ...).
// MouseEvent represents: one update's output.
// The enums and button bits have the values of the public ones (checked in
// src/capi/mouse_map.h), so a caller's unknown value reaches the checks as it was.
// Thread safety: value types and pure functions.
#pragma once

#include <cstdint>

namespace ft {

enum class MouseSinkKind : int32_t {
  kPoll = 0,    // no OS output: events are read from update() / the callback
  kUinput = 1,  // Linux /dev/uinput virtual pointer
  kHid = 2,     // boot-protocol mouse reports written to a HID device
};

enum class MouseMode : int32_t {
  kRelative = 0,  // rotation away from neutral sets pointer speed
  kAbsolute = 1,  // rotation maps to a screen position
};

enum class MouseAction : int32_t {
  kNone = 0,
  kLeftClick = 1,
  kRightClick = 2,
  kDoubleClick = 3,
  kDragToggle = 4,   // press left, hold until the gesture repeats
  kPauseToggle = 5,  // stop / resume pointer motion, tracking continues
  kRecenter = 6,
};

// Button bits of MouseEvent::buttons / clicks and of PointerFrame.
constexpr uint32_t kMouseButtonLeft = 1;
constexpr uint32_t kMouseButtonRight = 2;
constexpr uint32_t kMouseButtonMiddle = 4;

// The closure at or above which an eye counts as closed: the default eye_closed_on.
constexpr float kEyeClosedAt = 0.6f;

struct MouseConfig {
  MouseSinkKind sink = MouseSinkKind::kPoll;
  MouseMode mode = MouseMode::kRelative;
  const char* hid_path = nullptr;  // HID sink: device by path, or by vendor/product id when null
  uint16_t hid_vendor_id = 0, hid_product_id = 0;
  int32_t screen_width = 1920, screen_height = 1080;
  // Relative mode: speed = max_speed * clamp((|angle| - dead_zone) / range, 0, 1)^exponent
  float dead_zone_deg = 2.0f;
  float range_deg = 15.0f;
  float exponent = 1.5f;
  float max_speed_px_s = 1200.0f;
  float absolute_span_deg[2] = {30.0f, 20.0f};  // absolute mode: angles mapped to the screen
  float smoothing = 0.5f;
  float auto_recenter_s = 0.0f;  // 0 = off
  float min_confidence = 0.5f;
  int32_t dwell_ms = 1000;
  float dwell_radius_px = 15.0f;
  MouseAction dwell_action = MouseAction::kNone;
  int32_t long_blink_ms = 700;
  MouseAction long_blink_action = MouseAction::kLeftClick;
  int32_t wink_ms = 250;
  MouseAction wink_left_action = MouseAction::kLeftClick;
  MouseAction wink_right_action = MouseAction::kRightClick;
  int32_t mouth_open_ms = 400;
  MouseAction mouth_open_action = MouseAction::kPauseToggle;
  float eye_closed_on = kEyeClosedAt, eye_closed_off = 0.45f;
  float mouth_open_on = 0.5f, mouth_open_off = 0.3f;
};

struct MouseEvent {
  int32_t dx = 0, dy = 0;  // relative motion this update, pixels
  int32_t x = 0, y = 0;    // pointer position
  uint32_t buttons = 0;    // kMouseButton* held down after this update
  uint32_t clicks = 0;     // kMouseButton* clicked in this update
  bool frozen = false;     // tracking lost or confidence low: no motion
  bool paused = false;     // the pause gesture holds the pointer
  MouseAction gesture = MouseAction::kNone;  // fired in this update
};

MouseConfig default_mouse_config();
void check_mouse_config(const MouseConfig& config);
// "none", "left", ...; null for a value that is no MouseAction.
const char* mouse_action_name(MouseAction action);

}  // namespace ft

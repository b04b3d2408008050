// ft::PointerFrame / ft::PointerStep - what one mouse update asks an output to do.
//
// Represents: the device-independent result of one update (motion, clicks,
// buttons held before and after) and its expansion into an ordered list of
// pointer states, each of which a sink sends as one report (HID) or one
// SYN_REPORT-terminated batch (uinput). Motion goes first, with the buttons held
// before the update, so a click lands where the pointer arrives; clicks are a
// press and a release each; a drag press/release comes last.
// Thread safety: plain values and pure functions.
#pragma once

#include <cstdint>
#include <vector>

namespace ft {

struct PointerFrame {
  int dx = 0, dy = 0;            // relative motion, pixels
  int x = 0, y = 0;              // absolute position after the motion, pixels
  uint32_t held_before = 0;      // kMouseButton* held when the update began
  uint32_t held_after = 0;       // ... and when it ended (drag toggles change it)
  uint32_t click_buttons = 0;    // buttons clicked in this update
  int click_count = 0;           // 1 = click, 2 = double click
};

struct PointerStep {
  int dx = 0, dy = 0;
  int x = 0, y = 0;
  uint32_t buttons = 0;
};

std::vector<PointerStep> expand_steps(const PointerFrame& frame);

}  // namespace ft

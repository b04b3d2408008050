// Boot-protocol mouse reports (USB HID 1.11, appendix B.2) for the HID sink.
//
// Represents: the 3-byte report a HID bridge receives for each pointer step:
//   byte 0: buttons, bit 0 left, bit 1 right, bit 2 middle, bits 3-7 zero
//   byte 1: X motion, int8 two's complement, -127..127, + = right
//   byte 2: Y motion, int8 two's complement, -127..127, + = down
// A motion larger than 127 on an axis is split over several reports carrying
// the same buttons, at most kMaxReportsPerStep of them; what is left beyond
// that is dropped (clamped), so one wild frame cannot flood the bridge.
// Thread safety: pure functions.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "mouse/pointer_frame.h"

namespace ft {

using BootReport = std::array<uint8_t, 3>;

constexpr int kBootMotionLimit = 127;
constexpr int kMaxReportsPerStep = 16;

BootReport boot_report(uint32_t buttons, int dx, int dy);
std::vector<BootReport> boot_reports(const std::vector<PointerStep>& steps);

}  // namespace ft

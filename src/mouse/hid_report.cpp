#include "mouse/hid_report.h"

#include <algorithm>
#include <cstdlib>

#include "mouse/mouse_config.h"

namespace ft {

namespace {

uint8_t motion_byte(int v) {
  int clamped = std::clamp(v, -kBootMotionLimit, kBootMotionLimit);
  return static_cast<uint8_t>(static_cast<int8_t>(clamped));
}

int reports_needed(int dx, int dy) {
  int larger = std::max(std::abs(dx), std::abs(dy));
  int n = (larger + kBootMotionLimit - 1) / kBootMotionLimit;
  return std::clamp(n, 1, kMaxReportsPerStep);
}

// The part of the remaining motion one report carries.
int chunk(int remaining) { return std::clamp(remaining, -kBootMotionLimit, kBootMotionLimit); }

}  // namespace

BootReport boot_report(uint32_t buttons, int dx, int dy) {
  const uint32_t known = kMouseButtonLeft | kMouseButtonRight | kMouseButtonMiddle;
  return {static_cast<uint8_t>(buttons & known), motion_byte(dx), motion_byte(dy)};
}

std::vector<BootReport> boot_reports(const std::vector<PointerStep>& steps) {
  std::vector<BootReport> reports;
  for (const PointerStep& s : steps) {
    int rx = s.dx, ry = s.dy;
    int n = reports_needed(rx, ry);
    for (int i = 0; i < n; ++i) {
      int cx = chunk(rx), cy = chunk(ry);
      reports.push_back(boot_report(s.buttons, cx, cy));
      rx -= cx;
      ry -= cy;
    }
  }
  return reports;
}

}  // namespace ft

// ft::HidSink - boot-protocol mouse reports written to a HID device (hidapi).
//
// Represents: one opened HID device, typically a USB bridge (a microcontroller
// that is a HID host-side gadget) that replays the reports as a mouse on
// another machine. Chosen by device path (/dev/hidrawN) or by vendor:product id.
// Each report is written as 4 bytes: report id 0, then the 3 boot bytes of
// hid_report.h.
// Requires: the device present and readable/writable by this user (hidraw
// nodes are root-only unless a udev rule says otherwise; see docs/mouse.md).
// Promises: see MouseSink.
// Thread safety: one thread at a time; hidapi's global init runs once.
#pragma once

#include <cstdint>
#include <string>

#include "mouse/mouse_sink.h"

struct hid_device_;

namespace ft {

class HidSink : public MouseSink {
 public:
  // path non-empty: open by path; else by vendor_id:product_id.
  HidSink(const std::string& path, uint16_t vendor_id, uint16_t product_id);
  ~HidSink() override;
  HidSink(const HidSink&) = delete;
  HidSink& operator=(const HidSink&) = delete;
  void emit(const PointerFrame& frame) override;

 private:
  void open_by_path(const std::string& path);
  void open_by_id(uint16_t vendor_id, uint16_t product_id);

  hid_device_* device_ = nullptr;
  std::string name_;   // for messages: the path or "VID:PID"
  uint32_t held_ = 0;  // buttons reported down, released on close
};

}  // namespace ft

// ft::MouseSink - where the pointer motion and clicks of a head mouse go.
//
// Represents: one opened output device (Linux uinput virtual pointer, or a HID
// device receiving boot-protocol reports). The poll/callback output needs no
// sink: open_mouse_sink() returns nullptr for MouseSinkKind::kPoll.
// Requires: a config already checked by check_mouse_config().
// Promises: opening fails with ft::Error whose status is Status::kNotFound,
// Status::kPermission or Status::kDevice and whose message says what is missing (the
// kernel module, the access right, the device) and how to fix it; emit() throws
// ft::Error(Status::kDeviceGone or Status::kDevice) when the device stops accepting
// output. The destructor releases every button it pressed and closes the device.
// Thread safety: one thread at a time (the head mouse serialises its calls).
#pragma once

#include <memory>

#include "mouse/mouse_config.h"
#include "mouse/pointer_frame.h"

namespace ft {

class MouseSink {
 public:
  virtual ~MouseSink() = default;
  virtual void emit(const PointerFrame& frame) = 0;

 protected:
  // For destructors: lets go of the buttons still down; a device that is
  // already gone has nothing left to release, so failures are swallowed.
  void release_buttons_quietly(uint32_t held) noexcept {
    if (held == 0) return;
    PointerFrame release;
    release.held_before = held;
    try {
      emit(release);
    } catch (...) {
    }
  }
};

std::unique_ptr<MouseSink> open_mouse_sink(const MouseConfig& config);

}  // namespace ft

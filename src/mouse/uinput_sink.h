// ft::UinputSink - a Linux uinput virtual pointer that moves the real OS cursor.
//
// Represents: one virtual input device created through /dev/uinput: relative
// (REL_X/REL_Y, like a mouse) or absolute (ABS_X/ABS_Y over the screen size,
// like a tablet), with left, right and middle buttons.
// Requires: the uinput kernel module loaded and write access to the device node
// (see docs/mouse.md); the path is a parameter only so tests can point it at
// nodes that are missing or are not uinput.
// Promises: see MouseSink. uinput_events() is the exact event sequence emit()
// writes, exposed for tests.
// Thread safety: one thread at a time.
#pragma once

#include <linux/input.h>

#include <string>
#include <vector>

#include "common/error.h"
#include "mouse/mouse_sink.h"

namespace ft {

std::vector<input_event> uinput_events(const std::vector<PointerStep>& steps, MouseMode mode);

// The ft::Error a failed open(2) of the uinput node turns into.
Error uinput_open_error(int err, const std::string& path);

class UinputSink : public MouseSink {
 public:
  UinputSink(const std::string& path, MouseMode mode, int screen_width, int screen_height);
  // Adopts a descriptor that is already a created device (tests: a pipe, to
  // read back what is written). Closed by the destructor.
  UinputSink(int fd, MouseMode mode) : path_("fd " + std::to_string(fd)), mode_(mode), fd_(fd) {}
  ~UinputSink() override;
  UinputSink(const UinputSink&) = delete;
  UinputSink& operator=(const UinputSink&) = delete;
  void emit(const PointerFrame& frame) override;

 private:
  void configure(int screen_width, int screen_height);
  void write_events(const std::vector<input_event>& events);

  std::string path_;
  MouseMode mode_;
  int fd_ = -1;
  uint32_t held_ = 0;  // buttons this device reported down, released on close
};

}  // namespace ft

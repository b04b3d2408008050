#include "mouse/uinput_sink.h"

#include <fcntl.h>
#include <linux/uinput.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace ft {

namespace {

constexpr const char* kFixUinputModule =
    "load the uinput kernel module (modprobe uinput; make it permanent with a line 'uinput' in "
    "/etc/modules-load.d/uinput.conf)";
constexpr const char* kFixUinputAccess =
    "allow this user to write it: a udev rule KERNEL==\"uinput\", GROUP=\"input\", MODE=\"0660\" "
    "and membership of group input (see docs/mouse.md)";

struct ButtonCode {
  uint32_t bit;
  uint16_t code;
};
constexpr ButtonCode kButtons[] = {{kMouseButtonLeft, BTN_LEFT},
                                   {kMouseButtonRight, BTN_RIGHT},
                                   {kMouseButtonMiddle, BTN_MIDDLE}};

input_event make_event(uint16_t type, uint16_t code, int value) {
  input_event e;
  std::memset(&e, 0, sizeof(e));
  e.type = type;
  e.code = code;
  e.value = value;
  return e;
}

void append_buttons(std::vector<input_event>& out, uint32_t before, uint32_t after) {
  for (const ButtonCode& b : kButtons)
    if ((before & b.bit) != (after & b.bit)) out.push_back(make_event(EV_KEY, b.code, (after & b.bit) ? 1 : 0));
}

void append_motion(std::vector<input_event>& out, const PointerStep& s, MouseMode mode, bool first) {
  if (mode == MouseMode::kAbsolute) {
    // Each update states the position in its first batch (the kernel drops
    // repeated values), so the device never drifts from where we think it is.
    if (first || s.dx != 0) out.push_back(make_event(EV_ABS, ABS_X, s.x));
    if (first || s.dy != 0) out.push_back(make_event(EV_ABS, ABS_Y, s.y));
    return;
  }
  if (s.dx != 0) out.push_back(make_event(EV_REL, REL_X, s.dx));
  if (s.dy != 0) out.push_back(make_event(EV_REL, REL_Y, s.dy));
}

}  // namespace

std::vector<input_event> uinput_events(const std::vector<PointerStep>& steps, MouseMode mode) {
  std::vector<input_event> out;
  uint32_t held = steps.empty() ? 0 : steps.front().buttons;
  for (size_t i = 0; i < steps.size(); ++i) {
    size_t before = out.size();
    append_motion(out, steps[i], mode, i == 0);
    append_buttons(out, held, steps[i].buttons);
    held = steps[i].buttons;
    if (out.size() != before) out.push_back(make_event(EV_SYN, SYN_REPORT, 0));
  }
  return out;
}

Error uinput_open_error(int err, const std::string& path) {
  const char* why = std::strerror(err);
  if (err == ENOENT || err == ENODEV || err == ENXIO)
    return Error(Status::kNotFound,
                 format("uinput sink: %s does not exist (%s): %s", path.c_str(), why, kFixUinputModule));
  if (err == EACCES || err == EPERM || err == EROFS)
    return Error(Status::kPermission,
                 format("uinput sink: no write access to %s (%s): %s", path.c_str(), why, kFixUinputAccess));
  if (err == EBUSY) return Error(Status::kBusy, format("uinput sink: %s is busy (%s)", path.c_str(), why));
  return Error(Status::kDevice, format("uinput sink: cannot open %s (%s)", path.c_str(), why));
}

UinputSink::UinputSink(const std::string& path, MouseMode mode, int screen_width, int screen_height)
    : path_(path), mode_(mode) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw uinput_open_error(errno, path);
  try {
    configure(screen_width, screen_height);
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

void UinputSink::configure(int screen_width, int screen_height) {
  auto control = [&](unsigned long request, auto arg, const char* what) {
    if (::ioctl(fd_, request, arg) < 0)
      throw Error(Status::kDevice, format("uinput sink: %s is not a usable uinput device (%s failed: %s)",
                                        path_.c_str(), what, std::strerror(errno)));
  };
  control(UI_SET_EVBIT, EV_KEY, "UI_SET_EVBIT EV_KEY");
  for (const ButtonCode& b : kButtons) control(UI_SET_KEYBIT, b.code, "UI_SET_KEYBIT");
  if (mode_ == MouseMode::kAbsolute) {
    control(UI_SET_EVBIT, EV_ABS, "UI_SET_EVBIT EV_ABS");
    const int extent[2] = {screen_width, screen_height};
    for (int axis = ABS_X; axis <= ABS_Y; ++axis) {
      control(UI_SET_ABSBIT, axis, "UI_SET_ABSBIT");
      uinput_abs_setup abs;
      std::memset(&abs, 0, sizeof(abs));
      abs.code = static_cast<uint16_t>(axis);
      abs.absinfo.minimum = 0;
      abs.absinfo.maximum = extent[axis - ABS_X] - 1;
      control(UI_ABS_SETUP, &abs, "UI_ABS_SETUP");
    }
  } else {
    control(UI_SET_EVBIT, EV_REL, "UI_SET_EVBIT EV_REL");
    control(UI_SET_RELBIT, REL_X, "UI_SET_RELBIT REL_X");
    control(UI_SET_RELBIT, REL_Y, "UI_SET_RELBIT REL_Y");
  }
  uinput_setup setup;
  std::memset(&setup, 0, sizeof(setup));
  setup.id.bustype = BUS_VIRTUAL;
  setup.id.vendor = 0x1d6b;  // Linux Foundation, as other virtual devices use
  setup.id.product = 0x0f7a;
  setup.id.version = 1;
  std::snprintf(setup.name, sizeof(setup.name), "facetrack head mouse");
  control(UI_DEV_SETUP, &setup, "UI_DEV_SETUP");
  control(UI_DEV_CREATE, 0, "UI_DEV_CREATE");
}

UinputSink::~UinputSink() {
  release_buttons_quietly(held_);  // destroying the device would release them too, less promptly
  ::ioctl(fd_, UI_DEV_DESTROY);
  ::close(fd_);
}

void UinputSink::emit(const PointerFrame& frame) {
  write_events(uinput_events(expand_steps(frame), mode_));
  held_ = frame.held_after;
}

void UinputSink::write_events(const std::vector<input_event>& events) {
  if (events.empty()) return;
  size_t bytes = events.size() * sizeof(input_event);
  ssize_t n = ::write(fd_, events.data(), bytes);
  if (n == static_cast<ssize_t>(bytes)) return;
  int err = errno;
  if (n >= 0) throw Error(Status::kDevice, format("uinput sink: short write to %s", path_.c_str()));
  Status status = (err == ENODEV || err == EIO) ? Status::kDeviceGone : Status::kDevice;
  throw Error(status, format("uinput sink: writing to %s failed: %s", path_.c_str(), std::strerror(err)));
}

}  // namespace ft

#include "mouse/hid_sink.h"

#include <hidapi/hidapi.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <cwchar>
#include <mutex>

#include "common/error.h"
#include "mouse/hid_report.h"

namespace ft {

namespace {

constexpr const char* kFixHidAccess =
    "give this user access with a udev rule, e.g. SUBSYSTEM==\"hidraw\", ATTRS{idVendor}==\"VVVV\", "
    "ATTRS{idProduct}==\"PPPP\", MODE=\"0660\", GROUP=\"plugdev\" (see docs/mouse.md)";

// hidapi reports errors as wide strings; its messages are ASCII in practice.
std::string hidapi_message(hid_device* device) {
  const wchar_t* w = hid_error(device);
  if (w == nullptr) return "no detail from hidapi";
  std::string out;
  for (; *w != L'\0'; ++w) out.push_back((*w >= 0x20 && *w < 0x7f) ? static_cast<char>(*w) : '?');
  return out;
}

void init_hidapi_once() {
  static std::once_flag once;
  static int result = 0;
  std::call_once(once, [] { result = hid_init(); });
  if (result != 0) throw Error(Status::kDevice, "HID sink: hidapi failed to initialise: " + hidapi_message(nullptr));
}

void require_access(const std::string& path, const std::string& what) {
  if (::access(path.c_str(), F_OK) != 0)
    throw Error(Status::kNotFound, format("HID sink: %s: device node %s does not exist (%s); plug the "
                                         "bridge in, or list the hidraw nodes with ls /dev/hidraw*",
                                         what.c_str(), path.c_str(), std::strerror(errno)));
  if (::access(path.c_str(), R_OK | W_OK) != 0)
    throw Error(Status::kPermission, format("HID sink: %s: no read/write access to %s (%s): %s", what.c_str(),
                                          path.c_str(), std::strerror(errno), kFixHidAccess));
}

// hidapi 0.13 crashes when hid_open_path() is given a node that is not
// hidraw, so the node's kernel subsystem is checked first.
void require_hidraw_node(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0 || !S_ISCHR(st.st_mode))
    throw Error(Status::kDevice, format("HID sink: %s is not a HID device (not a character device node)", path.c_str()));
  std::string link = format("/sys/dev/char/%u:%u/subsystem", major(st.st_rdev), minor(st.st_rdev));
  char target[512];
  ssize_t n = ::readlink(link.c_str(), target, sizeof(target) - 1);
  std::string subsystem = n > 0 ? std::string(target, static_cast<size_t>(n)) : std::string("unknown");
  subsystem = subsystem.substr(subsystem.find_last_of('/') + 1);
  if (subsystem != "hidraw")
    throw Error(Status::kDevice, format("HID sink: %s is not a HID device (its kernel subsystem is %s, not hidraw)",
                                      path.c_str(), subsystem.c_str()));
}

size_t count_hid_devices() {
  size_t n = 0;
  hid_device_info* all = hid_enumerate(0, 0);
  for (hid_device_info* d = all; d != nullptr; d = d->next) ++n;
  hid_free_enumeration(all);
  return n;
}

}  // namespace

HidSink::HidSink(const std::string& path, uint16_t vendor_id, uint16_t product_id) {
  init_hidapi_once();
  if (!path.empty())
    open_by_path(path);
  else
    open_by_id(vendor_id, product_id);
}

void HidSink::open_by_path(const std::string& path) {
  name_ = path;
  require_access(path, path);
  require_hidraw_node(path);
  device_ = hid_open_path(path.c_str());
  if (device_ == nullptr)
    throw Error(Status::kDevice, format("HID sink: hidapi cannot open %s (%s)", path.c_str(),
                                      hidapi_message(nullptr).c_str()));
}

void HidSink::open_by_id(uint16_t vendor_id, uint16_t product_id) {
  name_ = format("%04x:%04x", vendor_id, product_id);
  hid_device_info* found = hid_enumerate(vendor_id, product_id);
  if (found == nullptr)
    throw Error(Status::kNotFound,
                format("HID sink: no HID device with id %s is connected (hidapi sees %zu HID devices in "
                       "all); plug the bridge in and check its id with lsusb",
                       name_.c_str(), count_hid_devices()));
  std::string path = found->path != nullptr ? found->path : "";
  hid_free_enumeration(found);
  require_access(path, name_);
  device_ = hid_open_path(path.c_str());
  if (device_ == nullptr)
    throw Error(Status::kDevice, format("HID sink: device %s at %s could not be opened (%s)", name_.c_str(),
                                      path.c_str(), hidapi_message(nullptr).c_str()));
}

HidSink::~HidSink() {
  release_buttons_quietly(held_);
  hid_close(device_);
}

void HidSink::emit(const PointerFrame& frame) {
  for (const BootReport& r : boot_reports(expand_steps(frame))) {
    bool idle = r[0] == held_ && r[1] == 0 && r[2] == 0;
    if (idle) continue;  // nothing changed: a bridge needs no report
    const unsigned char packet[4] = {0x00, r[0], r[1], r[2]};
    if (hid_write(device_, packet, sizeof(packet)) < 0)
      throw Error(Status::kDeviceGone, format("HID sink: %s stopped accepting reports (unplugged?): %s",
                                             name_.c_str(), hidapi_message(device_).c_str()));
    held_ = r[0];
  }
}

}  // namespace ft

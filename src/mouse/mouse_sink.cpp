#include "mouse/mouse_sink.h"

#include "common/error.h"
#include "mouse/hid_sink.h"
#include "mouse/uinput_sink.h"

namespace ft {

std::unique_ptr<MouseSink> open_mouse_sink(const MouseConfig& config) {
  switch (config.sink) {
    case MouseSinkKind::kPoll:
      return nullptr;
    case MouseSinkKind::kUinput:
      return std::make_unique<UinputSink>("/dev/uinput", config.mode, config.screen_width, config.screen_height);
    case MouseSinkKind::kHid:
      return std::make_unique<HidSink>(config.hid_path != nullptr ? config.hid_path : "", config.hid_vendor_id,
                                       config.hid_product_id);
    default:
      throw Error(Status::kInvalidArgument,
                  format("mouse config.sink = %d is not an ft_mouse_sink", static_cast<int>(config.sink)));
  }
}

}  // namespace ft

#include "mouse/mouse_sink.h"

#include "common/error.h"
#include "mouse/hid_sink.h"
#include "mouse/uinput_sink.h"

namespace ft {

std::unique_ptr<MouseSink> open_mouse_sink(const ft_mouse_config& config) {
  switch (config.sink) {
    case FT_MOUSE_SINK_POLL:
      return nullptr;
    case FT_MOUSE_SINK_UINPUT:
      return std::make_unique<UinputSink>("/dev/uinput", config.mode, config.screen_width, config.screen_height);
    case FT_MOUSE_SINK_HID:
      return std::make_unique<HidSink>(config.hid_path != nullptr ? config.hid_path : "", config.hid_vendor_id,
                                       config.hid_product_id);
    default:
      throw Error(Status::kInvalidArgument, format("mouse config.sink = %d is not an ft_mouse_sink", config.sink));
  }
}

}  // namespace ft

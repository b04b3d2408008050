// libFuzzer target: random ft_frame headers (sizes, strides, formats,
// struct_size, timestamps) over a buffer sized from the fuzz input, pushed
// through the public C API. Any crash, sanitizer report or non-status exit is a bug.
#include <cstdint>
#include <cstring>
#include <vector>

#include "facetrack.h"
#include "capi/frame_map.h"
#include "image/gray_image.h"

namespace {

ft_tracker* shared_tracker() {
  static ft_tracker* t = [] {
    ft_tracker* created = nullptr;
    ft_create(nullptr, &created);
    return created;
  }();
  return t;
}

template <typename T>
T take(const uint8_t*& data, size_t& size) {
  T v{};
  size_t n = size < sizeof(T) ? size : sizeof(T);
  std::memcpy(&v, data, n);
  data += n;
  size -= n;
  return v;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  ft_tracker* t = shared_tracker();
  if (t == nullptr) return 0;
  ft_frame f;
  ft_frame_init(&f);
  // Small dimensions most of the time so the fuzzer explores many frames per second.
  f.width = static_cast<int32_t>(take<int16_t>(data, size));
  f.height = static_cast<int32_t>(take<int16_t>(data, size));
  f.stride = static_cast<int32_t>(take<int16_t>(data, size));
  f.format = static_cast<int32_t>(take<int8_t>(data, size));
  f.timestamp_us = take<int64_t>(data, size);
  uint8_t flags = take<uint8_t>(data, size);
  if (flags & 1) f.struct_size = take<uint8_t>(data, size);
  // The contract: data holds the frame's documented byte size. Build exactly
  // that buffer from the remaining input bytes whenever it is affordable; else
  // pass NULL, which the library must refuse before reading anything.
  std::vector<uint8_t> pixels;
  f.data = nullptr;
  if (f.width > 0 && f.height > 0 && f.stride > 0 && !(flags & 2)) {
    size_t need = ft::frame_byte_size(ft::core_frame(f));
    if (need <= (size_t{64} << 20)) {
      pixels.resize(need);
      for (size_t i = 0; i < need; ++i) pixels[i] = size ? data[i % size] : static_cast<uint8_t>(i);
      f.data = pixels.data();
    }
  }
  ft_status s = ft_push_frame(t, &f);
  if (s != FT_OK && ft_last_error()[0] == '\0') __builtin_trap();  // every failure has a message
  ft_state st;
  st.struct_size = sizeof(st);
  if (ft_get_state(t, &st) != FT_OK) __builtin_trap();
  return 0;
}

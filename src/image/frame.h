// ft::Frame - one borrowed image as the image stage takes it, independent of
// the C ABI's ft_frame.
//
// Represents: pixels the caller (or the capture thread) owns, described by size,
// row stride, pixel format and capture time. PixelFormat's values are those of
// the public ft_pixel_format, checked at compile time in src/capi/frame_map.h,
// so a format the caller gave passes through unchanged, unknown ones included
// (validate_frame() refuses those).
// Requires: data valid for every plane while the frame is used; the layout
// (stride, planes) is the one the C ABI documents for ft_frame.
// Promises: nothing by itself; a plain description, checked by validate_frame().
// Thread safety: a value type (the pixels it points to are the owner's).
#pragma once

#include <cstdint>

namespace ft {

enum class PixelFormat : int32_t {
  kGray8 = 0,   // 1 byte per pixel
  kRgb24 = 1,   // R, G, B
  kBgr24 = 2,   // B, G, R
  kRgba32 = 3,  // R, G, B, A
  kBgra32 = 4,  // B, G, R, A
  kYuyv = 5,    // packed 4:2:2, Y0 U Y1 V; even width
  kNv12 = 6,    // Y plane, then interleaved UV at half size; even width and height
  kI420 = 7,    // Y plane, then U, then V at half size; even width and height
};

// Largest accepted width or height, in pixels.
constexpr int32_t kMaxDimension = 16384;

struct Frame {
  const void* data = nullptr;
  int32_t width = 0, height = 0, stride = 0;  // stride: bytes per row of the first plane
  PixelFormat format = PixelFormat::kGray8;
  int64_t timestamp_us = 0;  // capture time; 0 = use the arrival time
};

}  // namespace ft

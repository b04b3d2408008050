// The C ABI's ft_frame and ft_pixel_format as the image stage's ft::Frame and
// ft::PixelFormat.
//
// Represents: the one place a public frame meets the core's. Each PixelFormat
// has the numeric value of the public constant of the same meaning, checked here
// at compile time, so the format maps by a cast and an unknown value reaches
// validate_frame() unchanged (its message names the caller's number).
// Requires: a frame whose struct_size was checked (require_struct_size).
// Thread safety: pure functions.
#pragma once

#include "facetrack.h"
#include "image/frame.h"

namespace ft {

#define FT_PIXEL_SAME(kind, code) static_assert(static_cast<int32_t>(PixelFormat::kind) == (code), #code)
FT_PIXEL_SAME(kGray8, FT_PIXEL_GRAY8);
FT_PIXEL_SAME(kRgb24, FT_PIXEL_RGB24);
FT_PIXEL_SAME(kBgr24, FT_PIXEL_BGR24);
FT_PIXEL_SAME(kRgba32, FT_PIXEL_RGBA32);
FT_PIXEL_SAME(kBgra32, FT_PIXEL_BGRA32);
FT_PIXEL_SAME(kYuyv, FT_PIXEL_YUYV);
FT_PIXEL_SAME(kNv12, FT_PIXEL_NV12);
FT_PIXEL_SAME(kI420, FT_PIXEL_I420);
#undef FT_PIXEL_SAME
static_assert(kMaxDimension == FT_MAX_DIMENSION, "FT_MAX_DIMENSION");

// ft_frame's fields after struct_size, mapped one by one below: a field
// appended to ft_frame changes its size and stops this until it is mapped.
static_assert(sizeof(ft_frame) == 40, "ft_frame gained a field: map it in core_frame/public_frame");

inline PixelFormat core_pixel_format(int32_t format) { return static_cast<PixelFormat>(format); }
inline int32_t public_pixel_format(PixelFormat format) { return static_cast<int32_t>(format); }

namespace frame_map_detail {
inline PixelFormat mapped_format(int32_t format) { return core_pixel_format(format); }
inline int32_t mapped_format(PixelFormat format) { return public_pixel_format(format); }

// The fields both structs share, in either direction (struct_size aside).
template <typename From, typename To>
void copy_frame_fields(const From& from, To& to) {
  to.data = from.data;
  to.width = from.width;
  to.height = from.height;
  to.stride = from.stride;
  to.format = mapped_format(from.format);
  to.timestamp_us = from.timestamp_us;
}
}  // namespace frame_map_detail

inline Frame core_frame(const ft_frame& f) {
  Frame frame;
  frame_map_detail::copy_frame_fields(f, frame);
  return frame;
}

inline ft_frame public_frame(const Frame& frame) {
  ft_frame f;
  ft_frame_init(&f);
  frame_map_detail::copy_frame_fields(frame, f);
  return f;
}

}  // namespace ft

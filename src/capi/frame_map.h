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

#include <cstddef>

#include "capi/field_map.h"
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

// The last field mapped below: a field appended to ft_frame stops the build
// here until it is mapped.
static_assert(field_map::ends_at<ft_frame>(offsetof(ft_frame, timestamp_us), sizeof(int64_t)),
              "ft_frame gained a field: map it in CopyFrameFields");

inline PixelFormat core_pixel_format(int32_t format) { return static_cast<PixelFormat>(format); }
inline int32_t public_pixel_format(PixelFormat format) { return static_cast<int32_t>(format); }

// Every field after struct_size, in either direction.
struct CopyFrameFields {
  template <typename From, typename To>
  void operator()(const From& from, To& to) const {
    to.data = from.data;
    to.width = from.width;
    to.height = from.height;
    to.stride = from.stride;
    field_map::assign(from.format, to.format);
    to.timestamp_us = from.timestamp_us;
  }
};

inline Frame core_frame(const ft_frame& f) { return field_map::to_core<Frame>(f, CopyFrameFields{}); }
inline ft_frame public_frame(const Frame& frame) { return field_map::to_public<ft_frame>(frame, CopyFrameFields{}); }

}  // namespace ft

// Decoding of the raw buffers a webcam delivers (YUYV 4:2:2 and MJPEG) into a
// CapturedFrame the tracker accepts.
//
// Represents: the only place camera bytes become pixels, kept apart from the
// V4L2 calls so it is unit-tested on recorded buffers.
// Requires: `data` valid for `bytes` bytes during the call (it is a driver
// buffer that is re-queued right after).
// Promises: on success `out` owns a copy (or a decode) of the image and its view
// is set; on a short or corrupt buffer it returns false and leaves `out`'s view
// unchanged, so the caller can skip the frame instead of tracking garbage.
// Thread safety: pure functions.
#pragma once

#include <cstddef>
#include <cstdint>

#include "capture/frame_source.h"

namespace ft {

// What the consumer wants: gray is enough for the tracker; color is for overlays.
enum class DecodeTarget { kTrackerNative, kColor };

// YUYV: kTrackerNative keeps the packed YUYV bytes (the tracker reads luma from
// them), kColor converts to BGR24.
bool decode_yuyv(const uint8_t* data, size_t bytes, int width, int height, int bytes_per_line,
                 DecodeTarget target, int64_t timestamp_us, CapturedFrame& out);

// MJPEG through OpenCV's JPEG decoder: kTrackerNative decodes luma only (GRAY8,
// cheaper), kColor decodes BGR24. Fails if the size differs from the negotiated one.
bool decode_mjpeg(const uint8_t* data, size_t bytes, int width, int height, DecodeTarget target,
                  int64_t timestamp_us, CapturedFrame& out);

}  // namespace ft

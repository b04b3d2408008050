// The C ABI's ft_camera_config and ft_camera_format as the capture stage's
// V4l2Options and ft::CameraFormat.
//
// Represents: the one place a public camera config meets the core's. Each
// CameraFormat has the value of the public constant of the same meaning,
// checked here at compile time, so formats map by a cast; the config's fields
// are copied one by one (reconnect_interval_ms and timeout_ms go to the
// pipeline's CameraTiming in capi_camera.cpp).
// Requires: a config checked by check_camera_config (src/capi/capi_camera.cpp).
// Thread safety: pure functions.
#pragma once

#include <cstddef>

#include "capi/field_map.h"
#include "capture/camera_mode.h"
#include "capture/v4l2_camera.h"
#include "facetrack.h"

namespace ft {

static_assert(static_cast<int32_t>(CameraFormat::kAny) == FT_CAMERA_FORMAT_ANY, "FT_CAMERA_FORMAT_ANY");
static_assert(static_cast<int32_t>(CameraFormat::kYuyv) == FT_CAMERA_FORMAT_YUYV, "FT_CAMERA_FORMAT_YUYV");
static_assert(static_cast<int32_t>(CameraFormat::kMjpeg) == FT_CAMERA_FORMAT_MJPEG, "FT_CAMERA_FORMAT_MJPEG");
static_assert(field_map::ends_at<ft_camera_config>(offsetof(ft_camera_config, timeout_ms), sizeof(int32_t)),
              "ft_camera_config gained a field: map it in core_camera_options or the camera timing");

inline CameraFormat core_camera_format(int32_t format) { return static_cast<CameraFormat>(format); }
inline int32_t public_camera_format(CameraFormat format) { return static_cast<int32_t>(format); }

inline V4l2Options core_camera_options(const ft_camera_config& c) {
  V4l2Options o;
  o.path = camera_path(c.device, c.index);
  o.request.width = c.width;
  o.request.height = c.height;
  o.request.fps = static_cast<float>(c.fps);
  o.request.format = core_camera_format(c.format);
  o.exposure = c.exposure;
  o.gain = c.gain;
  o.auto_exposure = c.auto_exposure;
  return o;
}

}  // namespace ft

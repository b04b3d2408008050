// Capture-mode negotiation: which of the modes a camera offers is nearest to
// what the caller asked for, and what an open() errno means to a user.
//
// Represents: the pure decisions of the V4L2 code, kept out of the ioctl calls
// so they are unit-tested without a camera.
// Requires: nothing. Promises: choose_mode() always returns one of `offered`
// (throws Status::kUnsupported when none has an acceptable format).
// Thread safety: pure functions.
#pragma once

#include <string>
#include <vector>

#include "common/status.h"
#include "capture/frame_source.h"

namespace ft {

// The stream formats the capture stage decodes. Values equal to the public
// ft_camera_format (checked in src/capi/camera_map.h).
enum class CameraFormat : int32_t {
  kAny = 0,    // prefer YUYV at the requested size, else MJPEG
  kYuyv = 1,
  kMjpeg = 2,
};

// What the caller asked for: the nearest offered mode is used.
struct ModeRequest {
  int width = 640, height = 480;
  float fps = 30.0f;
  CameraFormat format = CameraFormat::kAny;
};

// Nearest supported mode: the size closest in area and aspect ratio first, then
// the frame rate (falling short of the request costs more than exceeding it).
// CameraFormat::kAny prefers YUYV (no decode cost) when it reaches the
// requested size and frame rate, and takes MJPEG otherwise.
CameraMode choose_mode(const std::vector<CameraMode>& offered, const ModeRequest& request);

// The CameraFormat of a V4L2 fourcc (kAny for the ones not decoded here).
CameraFormat camera_format_of(uint32_t fourcc);

// Status for an errno from opening or configuring a device, and a message that
// says what to do about it.
Status status_for_errno(int err);
std::string describe_device_errno(int err, const std::string& path, const char* action);

}  // namespace ft

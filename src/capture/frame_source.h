// ft::FrameSource - where live frames come from: a V4L2 camera, or a scripted
// fake that behaves like one in tests.
//
// Represents: a device that delivers one image at a time with its capture time.
// Requires: open() before grab(); grab() and open()/close() from one thread
// (the capture thread) only.
// Promises: grab() returns the newest frame the device has (older queued frames
// are skipped and counted in CapturedFrame::skipped), stamped on the steady
// clock that ft::Tracker uses for latency. Faults are thrown as ft::Error with
// Status::kTimeout (no frame in time: the device may still recover),
// Status::kDeviceGone (unplugged: close() and open() again later), or
// Status::kNotFound / Status::kPermission / Status::kBusy / Status::kDevice from open().
// Thread safety: one thread at a time; mode() and name() may be read by others
// only while the capture thread is not reopening the device.
#pragma once

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "image/frame.h"

namespace ft {

// One captured image. storage owns the bytes frame.data points to, so a
// CapturedFrame can be swapped between threads without copying pixels.
// A view of an 8-bit image (gray, BGR or YUYV, any row step) as a Frame;
// the image must outlive the frame's use.
Frame frame_view(const cv::Mat& image, PixelFormat pixel_format, int64_t timestamp_us);

struct CapturedFrame {
  cv::Mat storage;
  Frame frame{};          // the view handed to ft::Tracker; timestamp_us on the steady clock
  uint64_t sequence = 0;  // the device's frame counter
  uint32_t skipped = 0;   // stale frames the source discarded to return this one

  // Points frame at storage, which holds a GRAY8 (CV_8UC1), BGR24 (CV_8UC3) or
  // YUYV (CV_8UC2) image.
  void set_view(PixelFormat pixel_format, int64_t timestamp_us);
};

// The negotiated (or requested) capture mode.
struct CameraMode {
  uint32_t fourcc = 0;  // V4L2 pixel format (V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_MJPEG, ...)
  int width = 0, height = 0;
  float fps = 0.0f;
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual void open() = 0;   // (re)opens the device and starts streaming
  virtual void close() = 0;  // stops streaming and releases the device; safe to call twice
  // Waits up to timeout_ms for the next frame and fills `out` (reusing its storage).
  virtual void grab(CapturedFrame& out, int timeout_ms) = 0;
  virtual CameraMode mode() const = 0;
  virtual std::string name() const = 0;  // driver's card name, for the camera info
};

// "YUYV", "MJPG", ... for messages and reports.
std::string fourcc_name(uint32_t fourcc);

}  // namespace ft

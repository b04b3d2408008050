// ft::cli::FrameInput - the frames a CLI command reads: a webcam (/dev/videoN
// or a bare index) or a video file / image sequence through OpenCV.
//
// Represents: one input stream for `facetrack track`, `facetrack mouse`, ...
// Requires: a source string; cameras need V4L2, files a decodable format
// (anything OpenCV's VideoCapture opens; printf patterns such as img_%04d.png
// read image sequences).
// Promises: next() yields BGR frames in order with a capture time on the
// steady clock (the tracker's latency clock) and the position in the stream.
// The frame's timestamp is the capture time for a camera, and the position in
// the stream for a file (at 30 fps if the file gives no rate): a file is
// filtered at its own frame times, not at the speed it decodes, and every run
// on it gives the same states;
// open() throws ft::Error (Status::kNotFound, Status::kIo, a camera status) with a
// message naming the source. A camera unplugged mid-stream is re-opened every
// second (one stderr line when lost, one when back) and next() then goes on with
// the same index and clock; a signal handler running meanwhile (Ctrl-C) makes
// next() return false. Camera timeouts still throw.
// Thread safety: one thread.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "capi/frame_map.h"
#include "capture/frame_source.h"
#include "facetrack.h"

namespace ft::cli {

// A view of an 8-bit image (an FT_PIXEL_* format) for ft_push_frame
// (ft::frame_view of capture/frame_source.h as the public struct); the image
// must outlive the push.
inline ft_frame frame_view(const cv::Mat& image, int32_t pixel_format, int64_t timestamp_us) {
  return ft::public_frame(ft::frame_view(image, ft::core_pixel_format(pixel_format), timestamp_us));
}

struct InputFrame {
  cv::Mat bgr;              // the image, 8-bit BGR
  ft_frame frame{};         // a view of bgr for ft_push_frame (timestamp: see above)
  int64_t capture_us = 0;   // steady clock at capture (camera: driver timestamp)
  double media_time_s = 0;  // position in the stream (files without a rate: at 30 fps)
  uint64_t index = 0;       // 0-based
  // Camera: the first frame from a device re-opened after an unplug. The face
  // the tracker holds belongs to the old stream: reset it, as the library's
  // camera pipeline does.
  bool after_outage = false;
};

struct InputOptions {
  int width = 640, height = 480;  // camera mode request
  int fps = 30;
  int32_t format = FT_CAMERA_FORMAT_ANY;
  int timeout_ms = 2000;
};

class FrameInput {
 public:
  virtual ~FrameInput() = default;
  // Cameras: "/dev/videoN" or "N". Everything else is a file or pattern.
  static std::unique_ptr<FrameInput> open(const std::string& source, const InputOptions& options = {});
  static bool is_camera_source(const std::string& source);

  virtual bool next(InputFrame& out) = 0;  // false at the end of a file
  virtual double fps() const = 0;          // nominal rate (0 when unknown)
  virtual cv::Size size() const = 0;
  virtual int64_t frame_count() const = 0; // -1 for cameras and unknown lengths
  virtual std::string description() const = 0;  // one line for the progress output
  virtual std::vector<std::string> notes() const { return {}; }
};

}  // namespace ft::cli

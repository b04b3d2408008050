// ft::V4l2Camera - a webcam through Video4Linux2 (libv4l2).
//
// Represents: one capture device, opened by path (/dev/video0) or index.
// open() negotiates the mode nearest the request (YUYV or MJPEG), sets the
// frame rate and the exposure/gain controls the driver offers, maps 2 buffers
// (mmap streaming) and starts the stream. grab() returns the newest frame,
// stamped with the driver's buffer timestamp on the steady clock.
// Requires: a Linux V4L2 device node.
// Promises: faults come out as ft::Error with the statuses documented in
// frame_source.h and a message that names the device and what to do; close()
// and the destructor release every fd and mapping, also after a failed open().
// Thread safety: as FrameSource (one capture thread).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "capture/camera_mode.h"
#include "capture/decode.h"
#include "capture/frame_source.h"

struct v4l2_buffer;  // <linux/videodev2.h>, kept out of this header

namespace ft {

struct V4l2Options {
  std::string path;             // device node
  ModeRequest request;
  int exposure = -1;            // driver units; -1 = leave as is
  int gain = -1;                // -1 = leave as is
  int auto_exposure = -1;       // -1 = leave as is, 0 = manual, 1 = auto
  DecodeTarget target = DecodeTarget::kTrackerNative;
};

// /dev/video<index> when device is NULL or empty.
std::string camera_path(const char* device, int index);

class V4l2Camera : public FrameSource {
 public:
  explicit V4l2Camera(V4l2Options options);
  ~V4l2Camera() override;
  V4l2Camera(const V4l2Camera&) = delete;
  V4l2Camera& operator=(const V4l2Camera&) = delete;

  void open() override;
  void close() override;
  void grab(CapturedFrame& out, int timeout_ms) override;
  CameraMode mode() const override { return mode_; }
  std::string name() const override { return card_; }

  // Every mode the device offered at the last open(), and what happened to the
  // requested controls ("gain: not offered by the driver", ...).
  const std::vector<CameraMode>& offered_modes() const { return offered_; }
  const std::vector<std::string>& notes() const { return notes_; }

 private:
  struct Buffer {
    void* start = nullptr;
    size_t length = 0;
  };
  void open_device();
  void query_capabilities();
  std::vector<CameraMode> enumerate_modes();
  void apply_mode(const CameraMode& wanted);
  void apply_controls();
  void set_control(unsigned id, int value, const char* label);
  void start_streaming();
  bool dequeue_newest(::v4l2_buffer& newest, uint32_t& skipped);
  bool decode(const ::v4l2_buffer& buf, CapturedFrame& out);
  [[noreturn]] void fail(const char* action, int err);

  V4l2Options options_;
  int fd_ = -1;
  bool wrapped_ = false;  // fd_ is registered with libv4l2 (v4l2_close), else plain close
  std::vector<Buffer> buffers_;
  bool streaming_ = false;
  CameraMode mode_;
  int bytes_per_line_ = 0;
  std::string card_;
  std::vector<CameraMode> offered_;
  std::vector<std::string> notes_;
};

}  // namespace ft

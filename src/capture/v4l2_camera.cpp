#include "capture/v4l2_camera.h"

#include <fcntl.h>
#include <libv4l2.h>
#include <linux/videodev2.h>
#include <sys/mman.h>
#include <sys/ioctl.h>
#include <sys/select.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

#include "common/clock.h"
#include "common/error.h"

namespace ft {

namespace {

int xioctl(int fd, unsigned long request, void* arg) {
  int r;
  do {
    r = v4l2_ioctl(fd, request, arg);
  } while (r == -1 && errno == EINTR);
  return r;
}

// The driver stamps buffers on CLOCK_MONOTONIC (the steady clock) when it says
// so; other clocks cannot be compared with the tracker's, so the dequeue time
// stands in for them.
int64_t capture_time_us(const v4l2_buffer& buf) {
  int64_t now = steady_clock_us();
  if ((buf.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) != V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC) return now;
  int64_t stamp = static_cast<int64_t>(buf.timestamp.tv_sec) * 1000000 + buf.timestamp.tv_usec;
  const int64_t plausible_us = 10 * 1000000;
  return (stamp > now || now - stamp > plausible_us) ? now : stamp;
}

// Sizes to try inside a stepwise/continuous range: the request snapped to the
// step, and the range's ends.
std::vector<std::pair<int, int>> sizes_in_range(const v4l2_frmsize_stepwise& s, const ModeRequest& r) {
  auto snap = [](int v, unsigned lo, unsigned hi, unsigned step) {
    unsigned u = static_cast<unsigned>(std::max(v, 1));
    u = std::clamp(u, lo, hi);
    if (step > 1) u = lo + (u - lo) / step * step;
    return static_cast<int>(u);
  };
  return {{snap(r.width, s.min_width, s.max_width, s.step_width),
           snap(r.height, s.min_height, s.max_height, s.step_height)},
          {static_cast<int>(s.min_width), static_cast<int>(s.min_height)},
          {static_cast<int>(s.max_width), static_cast<int>(s.max_height)}};
}

float fps_of(const v4l2_fract& interval) {
  return interval.numerator == 0 ? 0.0f
                                 : static_cast<float>(interval.denominator) / static_cast<float>(interval.numerator);
}

}  // namespace

std::string camera_path(const char* device, int index) {
  if (device != nullptr && device[0] != '\0') return device;
  return format("/dev/video%d", index);
}

V4l2Camera::V4l2Camera(V4l2Options options) : options_(std::move(options)) {}

V4l2Camera::~V4l2Camera() { close(); }

void V4l2Camera::fail(const char* action, int err) {
  throw Error(status_for_errno(err), describe_device_errno(err, options_.path, action));
}

void V4l2Camera::open() {
  close();
  notes_.clear();
  try {
    open_device();
    query_capabilities();
    offered_ = enumerate_modes();
    apply_mode(choose_mode(offered_, options_.request));
    apply_controls();
    start_streaming();
  } catch (...) {
    close();  // no fd or mapping outlives a failed open
    throw;
  }
}

void V4l2Camera::open_device() {
  // Plain open first: errors then come from the kernel alone, and libv4l2 only
  // wraps a descriptor already known to be a capture device (query_capabilities).
  fd_ = ::open(options_.path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd_ >= 0) return;
  int err = errno;
  // At open time "no such device" means the node exists without a camera behind it.
  if (err == ENODEV) err = ENXIO;
  fail("opening", err);
}

void V4l2Camera::query_capabilities() {
  v4l2_capability cap{};
  int r;
  do {
    r = ::ioctl(fd_, VIDIOC_QUERYCAP, &cap);
  } while (r == -1 && errno == EINTR);
  if (r == -1) {
    int err = errno;
    if (err == ENOTTY || err == EINVAL)
      throw Error(Status::kDevice, format("%s is not a V4L2 device", options_.path.c_str()));
    fail("querying", err);
  }
  uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
  if (!(caps & V4L2_CAP_VIDEO_CAPTURE))
    throw Error(Status::kUnsupported,
                format("%s is not a video capture node (webcams often expose a metadata node too: try the "
                       "next /dev/video number)",
                       options_.path.c_str()));
  if (!(caps & V4L2_CAP_STREAMING))
    throw Error(Status::kUnsupported, format("%s does not support streaming I/O", options_.path.c_str()));
  // From here on every call goes through libv4l2 (driver quirks, emulated controls).
  int wrapped = v4l2_fd_open(fd_, 0);
  if (wrapped == -1) fail("initialising libv4l2 on", errno);
  fd_ = wrapped;
  wrapped_ = true;
  card_.assign(reinterpret_cast<const char*>(cap.card), strnlen(reinterpret_cast<const char*>(cap.card), sizeof(cap.card)));
}

std::vector<CameraMode> V4l2Camera::enumerate_modes() {
  std::vector<CameraMode> modes;
  v4l2_fmtdesc desc{};
  desc.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  for (desc.index = 0; xioctl(fd_, VIDIOC_ENUM_FMT, &desc) == 0; ++desc.index) {
    // libv4l2 adds converted formats; negotiate the camera's own ones only.
    if (desc.flags & V4L2_FMT_FLAG_EMULATED) continue;
    if (camera_format_of(desc.pixelformat) == CameraFormat::kAny) continue;
    std::vector<std::pair<int, int>> sizes;
    v4l2_frmsizeenum fs{};
    fs.pixel_format = desc.pixelformat;
    for (fs.index = 0; xioctl(fd_, VIDIOC_ENUM_FRAMESIZES, &fs) == 0; ++fs.index) {
      if (fs.type == V4L2_FRMSIZE_TYPE_DISCRETE) {
        sizes.emplace_back(static_cast<int>(fs.discrete.width), static_cast<int>(fs.discrete.height));
      } else {
        sizes = sizes_in_range(fs.stepwise, options_.request);
        break;
      }
    }
    for (const auto& [w, h] : sizes) {
      v4l2_frmivalenum fi{};
      fi.pixel_format = desc.pixelformat;
      fi.width = static_cast<uint32_t>(w);
      fi.height = static_cast<uint32_t>(h);
      bool any = false;
      for (fi.index = 0; xioctl(fd_, VIDIOC_ENUM_FRAMEINTERVALS, &fi) == 0; ++fi.index) {
        any = true;
        if (fi.type == V4L2_FRMIVAL_TYPE_DISCRETE) {
          modes.push_back({desc.pixelformat, w, h, fps_of(fi.discrete)});
        } else {
          float lo = fps_of(fi.stepwise.max), hi = fps_of(fi.stepwise.min);
          modes.push_back({desc.pixelformat, w, h, std::clamp(options_.request.fps, lo, hi)});
          modes.push_back({desc.pixelformat, w, h, hi});
          break;
        }
      }
      if (!any) modes.push_back({desc.pixelformat, w, h, 0.0f});  // driver does not list rates
    }
  }
  if (modes.empty())
    throw Error(Status::kUnsupported,
                format("%s offers neither YUYV nor MJPEG capture; facetrack needs one of them",
                       options_.path.c_str()));
  return modes;
}

void V4l2Camera::apply_mode(const CameraMode& wanted) {
  v4l2_format fmt{};
  fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  fmt.fmt.pix.width = static_cast<uint32_t>(wanted.width);
  fmt.fmt.pix.height = static_cast<uint32_t>(wanted.height);
  fmt.fmt.pix.pixelformat = wanted.fourcc;
  fmt.fmt.pix.field = V4L2_FIELD_ANY;
  if (xioctl(fd_, VIDIOC_S_FMT, &fmt) == -1) fail("setting the capture format of", errno);
  mode_.fourcc = fmt.fmt.pix.pixelformat;
  mode_.width = static_cast<int>(fmt.fmt.pix.width);
  mode_.height = static_cast<int>(fmt.fmt.pix.height);
  if (camera_format_of(mode_.fourcc) == CameraFormat::kAny)
    throw Error(Status::kUnsupported, format("%s switched to format %s instead of %s", options_.path.c_str(),
                                           fourcc_name(mode_.fourcc).c_str(), fourcc_name(wanted.fourcc).c_str()));
  bytes_per_line_ = static_cast<int>(fmt.fmt.pix.bytesperline);
  if (mode_.fourcc == V4L2_PIX_FMT_YUYV && bytes_per_line_ < 2 * mode_.width) bytes_per_line_ = 2 * mode_.width;

  mode_.fps = wanted.fps;
  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(fd_, VIDIOC_G_PARM, &parm) == 0 && (parm.parm.capture.capability & V4L2_CAP_TIMEPERFRAME) &&
      wanted.fps > 0.0f) {
    parm.parm.capture.timeperframe.numerator = 1000;
    parm.parm.capture.timeperframe.denominator = static_cast<uint32_t>(std::lround(wanted.fps * 1000.0f));
    if (xioctl(fd_, VIDIOC_S_PARM, &parm) == 0) mode_.fps = fps_of(parm.parm.capture.timeperframe);
    else notes_.push_back(format("frame rate %.1f could not be set (%s)", wanted.fps, std::strerror(errno)));
  }
}

void V4l2Camera::set_control(unsigned id, int value, const char* label) {
  v4l2_queryctrl q{};
  q.id = id;
  if (xioctl(fd_, VIDIOC_QUERYCTRL, &q) == -1 || (q.flags & V4L2_CTRL_FLAG_DISABLED)) {
    notes_.push_back(format("%s: not offered by the driver", label));
    return;
  }
  v4l2_control c{};
  c.id = id;
  c.value = std::clamp(value, q.minimum, q.maximum);
  if (c.value != value) notes_.push_back(format("%s: %d clamped to %d (range %d..%d)", label, value, c.value,
                                                q.minimum, q.maximum));
  if (xioctl(fd_, VIDIOC_S_CTRL, &c) == -1)
    notes_.push_back(format("%s: setting %d failed (%s)", label, c.value, std::strerror(errno)));
}

void V4l2Camera::apply_controls() {
  // Absolute exposure only takes effect in manual mode, so a requested exposure
  // switches auto exposure off unless the caller said otherwise.
  int auto_exposure = options_.auto_exposure;
  if (auto_exposure < 0 && options_.exposure >= 0) auto_exposure = 0;
  if (auto_exposure == 0) set_control(V4L2_CID_EXPOSURE_AUTO, V4L2_EXPOSURE_MANUAL, "auto exposure off");
  if (auto_exposure == 1) set_control(V4L2_CID_EXPOSURE_AUTO, V4L2_EXPOSURE_APERTURE_PRIORITY, "auto exposure on");
  if (options_.exposure >= 0) set_control(V4L2_CID_EXPOSURE_ABSOLUTE, options_.exposure, "exposure");
  if (options_.gain >= 0) set_control(V4L2_CID_GAIN, options_.gain, "gain");
}

void V4l2Camera::start_streaming() {
  // Two buffers: one being filled while the other is read. More would only
  // queue stale frames and add latency.
  v4l2_requestbuffers req{};
  req.count = 2;
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd_, VIDIOC_REQBUFS, &req) == -1) fail("requesting capture buffers from", errno);
  if (req.count < 1) throw Error(Status::kDevice, format("%s granted no capture buffers", options_.path.c_str()));
  for (uint32_t i = 0; i < req.count; ++i) {
    v4l2_buffer buf{};
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    buf.index = i;
    if (xioctl(fd_, VIDIOC_QUERYBUF, &buf) == -1) fail("querying a capture buffer of", errno);
    void* start = v4l2_mmap(nullptr, buf.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, buf.m.offset);
    if (start == MAP_FAILED) fail("mapping a capture buffer of", errno);
    buffers_.push_back({start, buf.length});
    if (xioctl(fd_, VIDIOC_QBUF, &buf) == -1) fail("queueing a capture buffer of", errno);
  }
  v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(fd_, VIDIOC_STREAMON, &type) == -1) fail("starting the stream of", errno);
  streaming_ = true;
}

void V4l2Camera::close() {
  if (fd_ < 0) return;
  // Errors are ignored here: after an unplug every call fails and all that
  // matters is that the mappings and the fd are released.
  if (streaming_) {
    v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    xioctl(fd_, VIDIOC_STREAMOFF, &type);
    streaming_ = false;
  }
  for (auto& b : buffers_) v4l2_munmap(b.start, b.length);
  buffers_.clear();
  if (wrapped_) v4l2_close(fd_);
  else ::close(fd_);
  wrapped_ = false;
  fd_ = -1;
}

bool V4l2Camera::dequeue_newest(v4l2_buffer& newest, uint32_t& skipped) {
  bool have = false;
  for (;;) {
    v4l2_buffer buf{};
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    if (xioctl(fd_, VIDIOC_DQBUF, &buf) == -1) {
      int err = errno;
      if (err == EAGAIN) return have;
      if (err == EIO) {  // a transient driver error: this frame is lost, the stream goes on
        ++skipped;
        return have;
      }
      if (have) xioctl(fd_, VIDIOC_QBUF, &newest);
      fail("reading a frame from", err);
    }
    if (have) {  // an older frame: give it back to the driver, the newest wins
      xioctl(fd_, VIDIOC_QBUF, &newest);
      ++skipped;
    }
    newest = buf;
    have = true;
  }
}

bool V4l2Camera::decode(const v4l2_buffer& buf, CapturedFrame& out) {
  if (buf.flags & V4L2_BUF_FLAG_ERROR || buf.index >= buffers_.size()) return false;
  const auto* data = static_cast<const uint8_t*>(buffers_[buf.index].start);
  size_t used = std::min<size_t>(buf.bytesused, buffers_[buf.index].length);
  int64_t stamp = capture_time_us(buf);
  if (camera_format_of(mode_.fourcc) == CameraFormat::kMjpeg)
    return decode_mjpeg(data, used, mode_.width, mode_.height, options_.target, stamp, out);
  return decode_yuyv(data, used, mode_.width, mode_.height, bytes_per_line_, options_.target, stamp, out);
}

void V4l2Camera::grab(CapturedFrame& out, int timeout_ms) {
  if (fd_ < 0) throw Error(Status::kWrongState, format("%s is not open", options_.path.c_str()));
  auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  uint32_t skipped = 0;
  for (;;) {
    auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    fd_set fds;
    FD_ZERO(&fds);
    FD_SET(fd_, &fds);
    timeval tv{static_cast<time_t>(left.count() / 1000000), static_cast<suseconds_t>(left.count() % 1000000)};
    int r = select(fd_ + 1, &fds, nullptr, nullptr, &tv);
    if (r == -1) {
      if (errno == EINTR) continue;
      fail("waiting for a frame from", errno);
    }
    if (r == 0) break;
    v4l2_buffer buf{};
    if (!dequeue_newest(buf, skipped)) continue;
    bool ok = decode(buf, out);
    if (xioctl(fd_, VIDIOC_QBUF, &buf) == -1) fail("re-queueing a buffer of", errno);
    if (!ok) {  // short or corrupt frame: wait for the next one
      ++skipped;
      continue;
    }
    out.sequence = buf.sequence;
    out.skipped = skipped;
    return;
  }
  throw Error(Status::kTimeout, format("no frame from %s within %d ms (lens covered, too dark for the exposure, or "
                                     "a USB bandwidth problem: try a smaller mode or MJPEG)",
                                     options_.path.c_str(), timeout_ms));
}

}  // namespace ft

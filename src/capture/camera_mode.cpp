#include "capture/camera_mode.h"

#include <linux/videodev2.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>

#include "common/error.h"

namespace ft {

namespace {

bool format_accepted(uint32_t fourcc, CameraFormat wanted) {
  CameraFormat f = camera_format_of(fourcc);
  return f != CameraFormat::kAny && (wanted == CameraFormat::kAny || wanted == f);
}

double size_cost(const CameraMode& m, const ModeRequest& r) {
  double area = static_cast<double>(m.width) * m.height;
  double wanted_area = static_cast<double>(r.width) * r.height;
  double aspect = static_cast<double>(m.width) / m.height;
  double wanted_aspect = static_cast<double>(r.width) / r.height;
  return std::fabs(std::log(area / wanted_area)) + std::fabs(std::log(aspect / wanted_aspect));
}

// A tracker suffers more from too few frames than from too many.
double fps_cost(const CameraMode& m, const ModeRequest& r) {
  if (m.fps <= 0.0f || r.fps <= 0.0f) return 0.0;
  double ratio = static_cast<double>(m.fps) / r.fps;
  return ratio < 1.0 ? 2.0 * std::log(1.0 / ratio) : 0.25 * std::log(ratio);
}

double cost(const CameraMode& m, const ModeRequest& r) {
  // Size dominates: a 10% size error outweighs any frame-rate difference within 2x.
  double c = 10.0 * size_cost(m, r) + fps_cost(m, r);
  // The small MJPEG penalty makes YUYV win ties (no JPEG decode per frame).
  if (camera_format_of(m.fourcc) == CameraFormat::kMjpeg && r.format == CameraFormat::kAny) c += 1e-3;
  return c;
}

}  // namespace

CameraMode choose_mode(const std::vector<CameraMode>& offered, const ModeRequest& request) {
  const CameraMode* best = nullptr;
  double best_cost = std::numeric_limits<double>::infinity();
  for (const auto& m : offered) {
    if (!format_accepted(m.fourcc, request.format) || m.width <= 0 || m.height <= 0) continue;
    double c = cost(m, request);
    if (c < best_cost) {
      best_cost = c;
      best = &m;
    }
  }
  if (best == nullptr) {
    std::string seen;
    for (const auto& m : offered)
      if (seen.find(fourcc_name(m.fourcc)) == std::string::npos) seen += " " + fourcc_name(m.fourcc);
    const char* wanted = request.format == CameraFormat::kYuyv    ? "YUYV"
                         : request.format == CameraFormat::kMjpeg ? "MJPEG"
                                                                    : "YUYV or MJPEG";
    throw Error(Status::kUnsupported, format("the camera offers no %s mode (it offers:%s)", wanted,
                                           seen.empty() ? " nothing" : seen.c_str()));
  }
  return *best;
}

CameraFormat camera_format_of(uint32_t fourcc) {
  if (fourcc == V4L2_PIX_FMT_YUYV) return CameraFormat::kYuyv;
  // Some cameras call their motion-JPEG stream "JPEG"; the bytes are the same.
  if (fourcc == V4L2_PIX_FMT_MJPEG || fourcc == V4L2_PIX_FMT_JPEG) return CameraFormat::kMjpeg;
  return CameraFormat::kAny;
}

Status status_for_errno(int err) {
  switch (err) {
    case ENOENT:
    case ENXIO: return Status::kNotFound;
    case EACCES:
    case EPERM: return Status::kPermission;
    case EBUSY: return Status::kBusy;
    case ENODEV: return Status::kDeviceGone;
    case ETIMEDOUT: return Status::kTimeout;
    default: return Status::kDevice;
  }
}

std::string describe_device_errno(int err, const std::string& path, const char* action) {
  const char* hint = "";
  switch (status_for_errno(err)) {
    case Status::kNotFound: hint = ": no such camera (is it plugged in? `ls /dev/video*` lists cameras)"; break;
    case Status::kPermission:
      hint = ": permission denied (add the user to the 'video' group: sudo usermod -aG video $USER, "
             "then log in again)";
      break;
    case Status::kBusy: hint = ": the camera is in use by another program"; break;
    case Status::kDeviceGone: hint = ": the camera was unplugged"; break;
    default: break;
  }
  return format("%s %s failed (%s)%s", action, path.c_str(), std::strerror(err), hint);
}

}  // namespace ft

// Exported camera functions: config checks, then the V4L2 camera and the
// tracker's capture + processing threads (ft::CameraPipeline), all inside the
// exception firewall.
#include "capi/capi_camera.h"

#include <algorithm>
#include <cstring>

#include "capi/camera_map.h"
#include "capi/firewall.h"
#include "capi/handle.h"
#include "capi/state_map.h"
#include "capi/status_map.h"
#include "capi/struct_size.h"
#include "capture/v4l2_camera.h"
#include "common/error.h"

using ft::Error;
using ft::format;
using ft::guarded;
using ft::require_handle;

namespace {

void check_range(int32_t value, int32_t lo, int32_t hi, const char* name, const char* meaning = "") {
  if (value < lo || value > hi)
    throw Error(ft::Status::kInvalidArgument,
                format("camera_config.%s = %d: must be in %d..%d%s", name, value, lo, hi, meaning));
}

void check_camera_config(const ft_camera_config& c) {
  if (c.device == nullptr) check_range(c.index, 0, 4095, "index");
  check_range(c.width, 16, FT_MAX_DIMENSION, "width");
  check_range(c.height, 16, FT_MAX_DIMENSION, "height");
  check_range(c.fps, 1, 1000, "fps");
  check_range(c.format, FT_CAMERA_FORMAT_ANY, FT_CAMERA_FORMAT_MJPEG, "format", " (an ft_camera_format)");
  check_range(c.exposure, -1, 1 << 30, "exposure", " (-1 = leave as is)");
  check_range(c.gain, -1, 1 << 30, "gain", " (-1 = leave as is)");
  check_range(c.auto_exposure, -1, 1, "auto_exposure", " (-1 = leave, 0 = manual, 1 = auto)");
  check_range(c.reconnect_interval_ms, 10, 600000, "reconnect_interval_ms");
  check_range(c.timeout_ms, 10, 600000, "timeout_ms");
}

void copy_text(const std::string& text, char* out, size_t size) {
  size_t n = std::min(text.size(), size - 1);
  std::memcpy(out, text.data(), n);
  out[n] = '\0';
}

ft_camera_info info_from(const ft::CameraReport& r) {
  ft_camera_info info;
  std::memset(&info, 0, sizeof(info));
  info.struct_size = sizeof(info);
  info.width = r.mode.width;
  info.height = r.mode.height;
  info.fps = r.mode.fps;
  info.format = ft::public_camera_format(ft::camera_format_of(r.mode.fourcc));
  info.status = ft::public_camera_status(r.status);
  copy_text(r.card, info.card, sizeof(info.card));
  info.frames_captured = r.frames_captured;
  info.reconnects = r.reconnects;
  info.last_fault = ft::public_status(r.last_fault);
  copy_text(r.fault_message, info.fault_message, sizeof(info.fault_message));
  return info;
}

}  // namespace

namespace ft {

void start_camera(ft_tracker& tracker, std::unique_ptr<FrameSource> source, CameraTiming timing) {
  if (tracker.camera) throw Error(ft::Status::kWrongState, "a camera is already open on this tracker");
  // An ASYNC frame still in flight must finish before the camera thread takes over.
  if (tracker.async) tracker.async->wait_idle();
  auto pipeline = std::make_unique<CameraPipeline>(*tracker.impl, std::move(source), timing);
  std::lock_guard<std::mutex> lock(tracker.camera_mutex);
  tracker.camera = std::move(pipeline);
}

}  // namespace ft

extern "C" {

FT_API void ft_camera_config_init(ft_camera_config* config) {
  if (config == nullptr) return;
  std::memset(config, 0, sizeof(*config));
  config->struct_size = sizeof(ft_camera_config);
  config->device = nullptr;
  config->index = 0;
  config->width = 640;
  config->height = 480;
  config->fps = 30;
  config->format = FT_CAMERA_FORMAT_ANY;
  config->exposure = -1;
  config->gain = -1;
  config->auto_exposure = -1;
  config->reconnect_interval_ms = 1000;
  config->timeout_ms = 2000;
}

FT_API ft_status ft_camera_open(ft_tracker* tracker, const ft_camera_config* config) {
  std::string* err = tracker ? &tracker->last_error : nullptr;
  return guarded(err, [&] {
    require_handle(tracker);
    ft_camera_config full;
    ft_camera_config_init(&full);
    if (config != nullptr) {
      ft::require_struct_size(config, "ft_camera_config");
      ft::read_struct_prefix(*config, full);
    }
    check_camera_config(full);
    if (tracker->camera) throw Error(ft::Status::kWrongState, "ft_camera_open: a camera is already open on this tracker");
    auto camera = std::make_unique<ft::V4l2Camera>(ft::core_camera_options(full));
    camera->open();  // open errors (missing, permission, busy) reach the caller here
    ft::start_camera(*tracker, std::move(camera), {full.reconnect_interval_ms, full.timeout_ms});
  });
}

FT_API ft_status ft_camera_close(ft_tracker* tracker) {
  std::string* err = tracker ? &tracker->last_error : nullptr;
  return guarded(err, [&] {
    require_handle(tracker);
    std::unique_ptr<ft::CameraPipeline> closing;
    {
      // Under the lock: a misplaced call from the state callback may run while
      // the owner thread is still storing the pipeline it just started.
      std::lock_guard<std::mutex> lock(tracker->camera_mutex);
      if (!tracker->camera) throw Error(ft::Status::kWrongState, "ft_camera_close: no camera is open on this tracker");
      if (tracker->camera->worker().on_worker_thread())
        throw Error(ft::Status::kWrongState, "ft_camera_close: called from the state callback (the camera's own thread)");
      closing = std::move(tracker->camera);
    }
    closing.reset();  // joins the threads outside the lock
  });
}

FT_API ft_status ft_camera_get_info(ft_tracker* tracker, ft_camera_info* info) {
  // Any thread: the handle's error text belongs to its owner thread, so failures
  // here are reported through ft_last_error only.
  return guarded(nullptr, [&] {
    require_handle(tracker);
    ft::require_struct_size(info, "ft_camera_info", offsetof(ft_camera_info, frames_captured));
    ft::CameraReport report;
    {
      std::lock_guard<std::mutex> lock(tracker->camera_mutex);
      if (!tracker->camera) throw Error(ft::Status::kWrongState, "ft_camera_get_info: no camera is open on this tracker");
      report = tracker->camera->report();
    }
    ft::write_struct_prefix(info_from(report), *info);
  });
}

}  // extern "C"

// Exported tracker functions: argument checks, then the C++ Tracker, all inside
// the exception firewall. Every check names the argument it refuses.
#include <cmath>
#include <cstddef>
#include <cstring>
#include <new>

#include "capi/firewall.h"
#include "capi/frame_map.h"
#include "capi/handle.h"
#include "capi/state_map.h"
#include "capi/struct_size.h"
#include "capi/tracker_map.h"
#include "common/error.h"

namespace ft {
const char* thread_last_error();
}

using ft::Error;
using ft::format;
using ft::guarded;
using ft::require_handle;

namespace {

void check_config(const ft_config& c) {
  auto positive_or_zero = [](float v, const char* name) {
    if (!std::isfinite(v) || v < 0.0f)
      throw Error(ft::Status::kInvalidArgument, format("config.%s = %g: must be a finite value >= 0", name, v));
  };
  positive_or_zero(c.focal_length_px, "focal_length_px");
  positive_or_zero(c.principal_x, "principal_x");
  positive_or_zero(c.principal_y, "principal_y");
  if (!std::isfinite(c.interpupillary_mm) || c.interpupillary_mm < 30.0f || c.interpupillary_mm > 100.0f)
    throw Error(ft::Status::kInvalidArgument,
                format("config.interpupillary_mm = %g: expected an adult or child IPD in 30..100 mm",
                       c.interpupillary_mm));
  if (c.motion_model != FT_MOTION_ZERO_ORDER && c.motion_model != FT_MOTION_CONSTANT_VELOCITY)
    throw Error(ft::Status::kInvalidArgument, format("config.motion_model = %d is not an ft_motion_model",
                                                c.motion_model));
  if (!std::isfinite(c.fading_alpha) || c.fading_alpha < 1.0f || c.fading_alpha > 2.0f)
    throw Error(ft::Status::kInvalidArgument,
                format("config.fading_alpha = %g: must be in 1..2 (1 = no fading)", c.fading_alpha));
  if (c.registration_frames < 1 || c.registration_frames > 100000)
    throw Error(ft::Status::kInvalidArgument,
                format("config.registration_frames = %d: must be in 1..100000", c.registration_frames));
  if (!std::isfinite(c.min_confidence) || c.min_confidence < 0.0f || c.min_confidence > 1.0f)
    throw Error(ft::Status::kInvalidArgument,
                format("config.min_confidence = %g: must be in 0..1", c.min_confidence));
  if (c.min_face_px < 16 || c.min_face_px > FT_MAX_DIMENSION)
    throw Error(ft::Status::kInvalidArgument, format("config.min_face_px = %d: must be in 16..%d",
                                                c.min_face_px, FT_MAX_DIMENSION));
  if (c.threading != FT_THREADING_SYNC && c.threading != FT_THREADING_ASYNC)
    throw Error(ft::Status::kInvalidArgument, format("config.threading = %d is not an ft_threading",
                                                c.threading));
  if (c.landmark_views != 1 && c.landmark_views != 2)
    throw Error(ft::Status::kInvalidArgument,
                format("config.landmark_views = %d: must be 1 (one fit per frame) or 2 (also the mirrored view)",
                       c.landmark_views));
}

}  // namespace

extern "C" {

FT_API void ft_config_init(ft_config* config) {
  if (config == nullptr) return;
  *config = ft::public_config(ft::TrackerConfig{});  // the defaults live with the tracker
}

FT_API void ft_frame_init(ft_frame* frame) {
  if (frame == nullptr) return;
  std::memset(frame, 0, sizeof(*frame));
  frame->struct_size = sizeof(ft_frame);
}

FT_API void ft_landmarks_init(ft_landmarks* landmarks) {
  if (landmarks == nullptr) return;
  std::memset(landmarks, 0, sizeof(*landmarks));
  landmarks->struct_size = sizeof(ft_landmarks);
  landmarks->count = FT_LANDMARK_COUNT;
  for (auto& p : landmarks->points) p[0] = p[1] = NAN;
}

FT_API const char* ft_last_error(void) { return ft::thread_last_error(); }

FT_API const char* ft_tracker_error(const ft_tracker* tracker) {
  if (tracker == nullptr) return "tracker handle is NULL";
  return tracker->last_error.c_str();
}

FT_API ft_status ft_create(const ft_config* config, ft_tracker** out) {
  return guarded(nullptr, [&] {
    if (out == nullptr) throw Error(ft::Status::kNullPointer, "ft_create: out is NULL");
    ft_config full;
    ft_config_init(&full);
    if (config != nullptr) {
      ft::require_struct_size(config, "ft_config");
      ft::read_struct_prefix(*config, full);
    }
    check_config(full);
    auto handle = std::make_unique<ft_tracker>();
    handle->impl = std::make_unique<ft::Tracker>(ft::core_config(full));
    if (full.threading == FT_THREADING_ASYNC) handle->async = std::make_unique<ft::FrameWorker>(*handle->impl);
    *out = handle.release();
  });
}

FT_API void ft_destroy(ft_tracker* tracker) {
  if (tracker == nullptr) return;
  guarded(nullptr, [&] { delete tracker; });
}

FT_API ft_status ft_push_frame(ft_tracker* tracker, const ft_frame* frame) {
  std::string* err = tracker ? &tracker->last_error : nullptr;
  return guarded(err, [&] {
    require_handle(tracker);
    ft::require_struct_size(frame, "ft_frame");
    if (tracker->camera)
      throw Error(ft::Status::kWrongState, "ft_push_frame: a camera is open on this tracker; its thread supplies the "
                                      "frames (ft_camera_close first)");
    const ft::Frame core = ft::core_frame(*frame);
    if (tracker->async) tracker->async->submit_copy(core);
    else tracker->impl->push_frame(core);
  });
}

FT_API ft_status ft_push_landmarks(ft_tracker* tracker, const ft_landmarks* landmarks) {
  std::string* err = tracker ? &tracker->last_error : nullptr;
  return guarded(err, [&] {
    require_handle(tracker);
    ft::require_struct_size(landmarks, "ft_landmarks", ft::kOldestLandmarksSize);
    ft_landmarks full;
    ft_landmarks_init(&full);  // an older caller's layout gets FT_JAW_OUTLINE
    ft::read_struct_prefix(*landmarks, full);
    if (full.count != FT_LANDMARK_COUNT)
      throw Error(ft::Status::kInvalidArgument, format("landmarks.count = %d: must be %d (iBUG 68-point markup)",
                                                  full.count, FT_LANDMARK_COUNT));
    if (full.image_width <= 0 || full.image_height <= 0 || full.image_width > FT_MAX_DIMENSION ||
        full.image_height > FT_MAX_DIMENSION)
      throw Error(ft::Status::kBadDimensions, format("landmarks image size %dx%d: must be in 1..%d",
                                                full.image_width, full.image_height, FT_MAX_DIMENSION));
    if (full.jaw_convention != FT_JAW_OUTLINE && full.jaw_convention != FT_JAW_SURFACE)
      throw Error(ft::Status::kInvalidArgument,
                  format("landmarks.jaw_convention = %d: must be FT_JAW_OUTLINE (0) or FT_JAW_SURFACE (1)",
                         full.jaw_convention));
    if (tracker->camera)
      throw Error(ft::Status::kWrongState, "ft_push_landmarks: a camera is open on this tracker (ft_camera_close first)");
    const ft::PushedLandmarks pushed = ft::core_landmarks(full);
    tracker->exclusive([&](ft::Tracker& t) { t.push_landmarks(pushed); });
  });
}

FT_API ft_status ft_get_state(ft_tracker* tracker, ft_state* state) {
  std::string* err = tracker ? &tracker->last_error : nullptr;
  return guarded(err, [&] {
    require_handle(tracker);
    ft::require_struct_size(state, "ft_state", ft::kOldestStateSize);
    ft::write_struct_prefix(ft::public_state(tracker->impl->state()), *state);
  });
}

FT_API ft_status ft_get_stats(ft_tracker* tracker, ft_stats* stats) {
  std::string* err = tracker ? &tracker->last_error : nullptr;
  return guarded(err, [&] {
    require_handle(tracker);
    ft::require_struct_size(stats, "ft_stats", offsetof(ft_stats, sender_frames_sent));
    ft_stats full = ft::public_stats(tracker->impl->stats());
    std::lock_guard<std::mutex> lock(tracker->senders_mutex);
    if (tracker->senders) {
      ft::SenderTotals t = tracker->senders->totals();
      full.sender_frames_sent = t.frames_sent;
      full.sender_frames_skipped = t.frames_skipped;
      full.sender_frames_replaced = t.frames_replaced;
      full.sender_packets_sent = t.packets_sent;
      full.sender_send_errors = t.send_errors;
      full.sender_bytes_sent = t.bytes_sent;
    }
    ft::write_struct_prefix(full, *stats);
  });
}

FT_API ft_status ft_reset(ft_tracker* tracker) {
  std::string* err = tracker ? &tracker->last_error : nullptr;
  return guarded(err, [&] {
    require_handle(tracker);
    tracker->exclusive([](ft::Tracker& t) { t.reset(); });
  });
}

FT_API ft_status ft_reset_registration(ft_tracker* tracker) {
  std::string* err = tracker ? &tracker->last_error : nullptr;
  return guarded(err, [&] {
    require_handle(tracker);
    tracker->exclusive([](ft::Tracker& t) { t.reset_registration(); });
  });
}

FT_API ft_status ft_set_state_callback(ft_tracker* tracker, ft_state_callback callback, void* user_data) {
  std::string* err = tracker ? &tracker->last_error : nullptr;
  return guarded(err, [&] {
    require_handle(tracker);
    tracker->impl->set_state_callback(ft::field_map::c_callback<ft::TrackState>(callback, user_data, ft::public_state));
  });
}

}  // extern "C"

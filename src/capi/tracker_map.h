// The C ABI's ft_config, ft_stats and ft_landmarks as the tracker's
// TrackerConfig, TrackerStats and PushedLandmarks.
//
// Represents: the one place these public structs meet the core's. ft_threading
// has the values of ft::Threading (and ft_motion_model those of
// ft::MotionModel, src/capi/kernel_map.h), so they map by a cast; fields are
// copied one by one, and each struct's size is checked against its last mapped
// field, so a field appended to a public struct stops the build until it is
// mapped here.
// Requires: a config checked by check_config (src/capi/capi_tracker.cpp);
// landmarks whose count is FT_LANDMARK_COUNT.
// Promises: public_config(TrackerConfig{}) is what ft_config_init writes.
// Thread safety: pure functions.
#pragma once

#include <cstddef>
#include <cstring>

#include "capi/field_map.h"
#include "capi/kernel_map.h"
#include "facetrack.h"
#include "tracker/tracker_config.h"

namespace ft {

static_assert(static_cast<int32_t>(Threading::kSync) == FT_THREADING_SYNC, "FT_THREADING_SYNC");
static_assert(static_cast<int32_t>(Threading::kAsync) == FT_THREADING_ASYNC, "FT_THREADING_ASYNC");

static_assert(field_map::ends_at<ft_config>(offsetof(ft_config, landmark_views), sizeof(int32_t)),
              "ft_config gained a field: map it in CopyConfigFields");
static_assert(field_map::ends_at<ft_stats>(offsetof(ft_stats, sender_bytes_sent), sizeof(uint64_t)),
              "ft_stats gained a field: map it in public_stats (or fill it in ft_get_stats)");
static_assert(field_map::ends_at<ft_landmarks>(offsetof(ft_landmarks, jaw_convention), sizeof(int32_t)),
              "ft_landmarks gained a field: map it in core_landmarks");
// ft_landmarks as laid out before jaw_convention (up to timestamp_us): the
// oldest layout ft_push_landmarks accepts.
constexpr size_t kOldestLandmarksSize = offsetof(ft_landmarks, timestamp_us) + sizeof(int64_t);

// Every field after struct_size, in either direction.
struct CopyConfigFields {
  template <typename From, typename To>
  void operator()(const From& from, To& to) const {
    using field_map::assign;
    to.landmark_model_path = from.landmark_model_path;
    to.face_model_path = from.face_model_path;
    to.detector_path = from.detector_path;
    to.focal_length_px = from.focal_length_px;
    to.principal_x = from.principal_x;
    to.principal_y = from.principal_y;
    to.interpupillary_mm = from.interpupillary_mm;
    assign(from.motion_model, to.motion_model);
    to.fading_alpha = from.fading_alpha;
    assign(from.robust_landmarks, to.robust_landmarks);
    to.registration_frames = from.registration_frames;
    to.min_confidence = from.min_confidence;
    to.min_face_px = from.min_face_px;
    assign(from.threading, to.threading);
    to.landmark_views = from.landmark_views;
  }
};

inline TrackerConfig core_config(const ft_config& c) {
  return field_map::to_core<TrackerConfig>(c, CopyConfigFields{});
}
inline ft_config public_config(const TrackerConfig& c) {
  return field_map::to_public<ft_config>(c, CopyConfigFields{});
}

// The tracker's counters; the sender_* fields stay zero (ft_get_stats adds them).
inline ft_stats public_stats(const TrackerStats& t) {
  ft_stats s = field_map::blank_public<ft_stats>();
  s.frames_processed = t.frames_processed;
  s.frames_dropped = t.frames_dropped;
  s.detections = t.detections;
  s.convert_ms = t.convert_ms;
  s.detect_ms = t.detect_ms;
  s.landmarks_ms = t.landmarks_ms;
  s.kernel_ms = t.kernel_ms;
  s.total_ms = t.total_ms;
  s.last_latency_us = t.last_latency_us;
  s.mean_latency_us = t.mean_latency_us;
  return s;
}

inline PushedLandmarks core_landmarks(const ft_landmarks& l) {
  static_assert(sizeof(l.points) == sizeof(PushedLandmarks::points), "FT_LANDMARK_COUNT points");
  PushedLandmarks p;
  std::memcpy(p.points, l.points, sizeof(p.points));
  p.image_width = l.image_width;
  p.image_height = l.image_height;
  p.timestamp_us = l.timestamp_us;
  p.jaw = core_jaw_convention(l.jaw_convention);
  return p;
}

}  // namespace ft

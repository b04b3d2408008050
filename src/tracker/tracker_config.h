// The tracker's own settings, counters and pushed-landmark input, independent of
// the C ABI's ft_config, ft_stats and ft_landmarks.
//
// TrackerConfig represents: how one ft::Tracker is built (model files, camera
// intrinsics, filter and landmark-stage settings). The defaults are the public
// ones: ft_config_init() writes these very values (src/capi/tracker_map.h maps
// the fields both ways and checks that none is left out).
// Requires: a config checked by the C ABI layer (its ranges); model paths, when
// not null, valid while the Tracker is constructed.
// TrackerStats represents: per-stage timing and counters of one tracker.
// PushedLandmarks represents: 68 points from another detector (NaN = missing)
// for the image they belong to, already checked by the C ABI layer.
// Thread safety: value types.
#pragma once

#include <cstdint>

#include "face3d/correspondence.h"
#include "kernel/face_kernel.h"

namespace ft {

// Values equal to the public ft_threading (checked in src/capi/tracker_map.h).
enum class Threading : int32_t {
  kSync = 0,   // push_frame processes the frame before it returns
  kAsync = 1,  // a FrameWorker (src/capi creates it) processes it; newest frame wins
};

struct TrackerConfig {
  const char* landmark_model_path = nullptr;  // null = the bundled model
  const char* face_model_path = nullptr;
  const char* detector_path = nullptr;
  float focal_length_px = 0;               // 0 = the image width
  float principal_x = 0, principal_y = 0;  // 0 = the image centre
  float interpupillary_mm = 63.0f;
  MotionModel motion_model = MotionModel::kZeroOrder;
  float fading_alpha = 1.01f;
  bool robust_landmarks = false;
  int32_t registration_frames = 60;
  float min_confidence = 0.5f;
  int32_t min_face_px = 60;
  Threading threading = Threading::kSync;
  int32_t landmark_views = 1;  // 1 = one fit per frame, 2 = also the mirrored view
};

struct TrackerStats {
  uint64_t frames_processed = 0;
  uint64_t frames_dropped = 0;  // replaced by a newer frame before processing
  uint64_t detections = 0;      // detector runs
  double convert_ms = 0, detect_ms = 0, landmarks_ms = 0, kernel_ms = 0;  // last frame, per stage
  double total_ms = 0;          // last frame, whole pipeline
  int64_t last_latency_us = 0;  // capture timestamp to state published, last frame
  double mean_latency_us = 0;   // over all frames
};

struct PushedLandmarks {
  float points[kLandmarkCount][2] = {};  // image pixels, 0-based; NaN = missing
  int32_t image_width = 0, image_height = 0;
  int64_t timestamp_us = 0;  // 0 = arrival time
  JawConvention jaw = JawConvention::kOutline;  // where the source puts the jaw
};

}  // namespace ft

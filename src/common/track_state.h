// ft::TrackState - the tracker's output for one processed frame, independent of
// the C ABI's ft_state.
//
// Represents: what the stages measured on the newest frame: pose, animation
// units (kernel/animation_units.h order), metric measures, the landmarks and
// the eye closure events, with the tracking and camera status. The fields,
// units and conventions are those facetrack's public state documents; the C
// ABI copies them field by field (src/capi/state_map.h, which also checks that
// every array has the public length).
// Promises: a default TrackState is all zero (Tracking::kNone, no camera);
// while tracking != kTracking the pose, AU, measure and landmark fields are
// zero: no stage reports a value it did not measure.
// Thread safety: a value type.
#pragma once

#include <cstdint>

#include "face3d/correspondence.h"
#include "kernel/animation_units.h"

namespace ft {

// Values equal to the public ft_tracking (checked in src/capi/state_map.h).
enum class Tracking : int32_t {
  kNone = 0,       // no face model output (no frame yet, or the stage is absent)
  kSearching = 1,  // looking for a face; pose/AU fields are zero
  kTracking = 2,   // a face is tracked; every field is filled
};

// Values equal to the public ft_camera_status (checked in src/capi/state_map.h).
enum class CameraStatus : int32_t {
  kNone = 0,          // no camera opened: frames are pushed by the caller
  kStreaming = 1,
  kReconnecting = 2,  // the device went away; retrying
};

struct TrackState {
  uint64_t frame_index = 0;  // frames processed so far, 1-based for the first frame
  int64_t timestamp_us = 0;  // the frame's timestamp (arrival time if it had none)
  Tracking tracking = Tracking::kNone;
  float confidence = 0;  // 0..1: does the landmark shape sit on a face
  float rotation_deg[3] = {};  // yaw, pitch, roll
  float quaternion[4] = {};    // w, x, y, z
  float translation_mm[3] = {};
  float rotation_std_deg[3] = {};
  float translation_std_mm[3] = {};
  float au[kAuCount] = {};
  float au_std[kAuCount] = {};
  float eyelid_mm[2] = {};  // subject's left, right
  float mouth_width_mm = 0, mouth_height_mm = 0;
  float landmarks[kLandmarkCount][2] = {};  // image pixels, 0-based, iBUG order
  float face_box[4] = {};                   // x, y, width, height, pixels
  bool shape_registered = false;
  bool detected = false;     // the face detector ran on this frame
  int64_t latency_us = 0;    // capture timestamp (or arrival) to state published
  CameraStatus camera_status = CameraStatus::kNone;
  // Eye closure events per eye (subject's left, right), kept across frames without a face.
  bool eye_closed_now[2] = {};
  uint32_t blink_count[2] = {};
  int64_t last_closure_start_us[2] = {};
  float last_closure_ms[2] = {};
  uint8_t landmark_visible[kLandmarkCount] = {};  // 1 = seen; 0 = hidden or no face
};

}  // namespace ft

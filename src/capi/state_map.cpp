#include "capi/state_map.h"

#include <cstddef>

#include "capi/field_map.h"

namespace ft {

namespace {

static_assert(static_cast<int32_t>(Tracking::kNone) == FT_TRACKING_NONE, "FT_TRACKING_NONE");
static_assert(static_cast<int32_t>(Tracking::kSearching) == FT_TRACKING_SEARCHING, "FT_TRACKING_SEARCHING");
static_assert(static_cast<int32_t>(Tracking::kTracking) == FT_TRACKING_TRACKING, "FT_TRACKING_TRACKING");
static_assert(static_cast<int32_t>(CameraStatus::kNone) == FT_CAMERA_NONE, "FT_CAMERA_NONE");
static_assert(static_cast<int32_t>(CameraStatus::kStreaming) == FT_CAMERA_STREAMING, "FT_CAMERA_STREAMING");
static_assert(static_cast<int32_t>(CameraStatus::kReconnecting) == FT_CAMERA_RECONNECTING, "FT_CAMERA_RECONNECTING");
static_assert(kAuCount == FT_AU_COUNT && kLandmarkCount == FT_LANDMARK_COUNT, "array lengths");

// The last public field mapped below: a field appended after it grows ft_state
// and stops the build here until CopyStateFields maps it.
static_assert(field_map::ends_at<ft_state>(offsetof(ft_state, landmark_visible), sizeof(ft_state::landmark_visible)),
              "ft_state gained a field: map it in CopyStateFields");

using field_map::assign;
using field_map::assign_array;
using field_map::copy_array;

// Every field after struct_size, in either direction.
struct CopyStateFields {
  template <typename From, typename To>
  void operator()(const From& from, To& to) const {
    to.frame_index = from.frame_index;
    to.timestamp_us = from.timestamp_us;
    assign(from.tracking, to.tracking);
    to.confidence = from.confidence;
    copy_array(from.rotation_deg, to.rotation_deg);
    copy_array(from.quaternion, to.quaternion);
    copy_array(from.translation_mm, to.translation_mm);
    copy_array(from.rotation_std_deg, to.rotation_std_deg);
    copy_array(from.translation_std_mm, to.translation_std_mm);
    copy_array(from.au, to.au);
    copy_array(from.au_std, to.au_std);
    copy_array(from.eyelid_mm, to.eyelid_mm);
    to.mouth_width_mm = from.mouth_width_mm;
    to.mouth_height_mm = from.mouth_height_mm;
    copy_array(from.landmarks, to.landmarks);
    copy_array(from.face_box, to.face_box);
    assign(from.shape_registered, to.shape_registered);
    assign(from.detected, to.detected);
    to.latency_us = from.latency_us;
    assign(from.camera_status, to.camera_status);
    assign_array(from.eye_closed_now, to.eye_closed_now);
    copy_array(from.blink_count, to.blink_count);
    copy_array(from.last_closure_start_us, to.last_closure_start_us);
    copy_array(from.last_closure_ms, to.last_closure_ms);
    copy_array(from.landmark_visible, to.landmark_visible);
  }
};

}  // namespace

ft_state public_state(const TrackState& state) { return field_map::to_public<ft_state>(state, CopyStateFields{}); }

TrackState core_state(const ft_state& state) { return field_map::to_core<TrackState>(state, CopyStateFields{}); }

}  // namespace ft

#include "capi/state_map.h"

#include <algorithm>
#include <cstddef>
#include <cstring>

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
// and stops the build here until copy_state_fields maps it.
constexpr size_t kStateEnd = offsetof(ft_state, landmark_visible) + sizeof(ft_state::landmark_visible);
static_assert(sizeof(ft_state) == (kStateEnd + alignof(ft_state) - 1) / alignof(ft_state) * alignof(ft_state),
              "ft_state gained a field: map it in copy_state_fields (src/capi/state_map.cpp)");

// Same-typed arrays of the same length (a length mismatch does not compile).
template <typename T, size_t N>
void copy_array(const T (&from)[N], T (&to)[N]) {
  std::copy(from, from + N, to);
}
template <typename T, size_t N, size_t M>
void copy_array(const T (&from)[N][M], T (&to)[N][M]) {
  for (size_t i = 0; i < N; ++i) copy_array(from[i], to[i]);
}
// 0/1 flags: the public int32_t, the core's bool.
void copy_flags(const int32_t (&from)[2], bool (&to)[2]) {
  for (size_t i = 0; i < 2; ++i) to[i] = from[i] != 0;
}
void copy_flags(const bool (&from)[2], int32_t (&to)[2]) {
  for (size_t i = 0; i < 2; ++i) to[i] = from[i] ? 1 : 0;
}
bool mapped(int32_t flag, bool*) { return flag != 0; }
int32_t mapped(bool flag, int32_t*) { return flag ? 1 : 0; }
Tracking mapped(int32_t t, Tracking*) { return static_cast<Tracking>(t); }
int32_t mapped(Tracking t, int32_t*) { return public_tracking(t); }
CameraStatus mapped(int32_t s, CameraStatus*) { return static_cast<CameraStatus>(s); }
int32_t mapped(CameraStatus s, int32_t*) { return public_camera_status(s); }

template <typename From, typename To>
void assign(const From& from, To& to) {
  to = mapped(from, static_cast<To*>(nullptr));
}

// Every field after struct_size, in either direction.
template <typename From, typename To>
void copy_state_fields(const From& from, To& to) {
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
  copy_flags(from.eye_closed_now, to.eye_closed_now);
  copy_array(from.blink_count, to.blink_count);
  copy_array(from.last_closure_start_us, to.last_closure_start_us);
  copy_array(from.last_closure_ms, to.last_closure_ms);
  copy_array(from.landmark_visible, to.landmark_visible);
}

}  // namespace

ft_state public_state(const TrackState& state) {
  ft_state s;
  std::memset(&s, 0, sizeof(s));  // the padding too: states are compared and copied bytewise
  s.struct_size = sizeof(ft_state);
  copy_state_fields(state, s);
  return s;
}

TrackState core_state(const ft_state& state) {
  TrackState s;
  copy_state_fields(state, s);
  return s;
}

}  // namespace ft

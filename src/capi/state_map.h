// The C ABI's ft_state as the core's ft::TrackState, and back.
//
// Represents: the one place a public state meets the core's. ft_tracking and
// ft_camera_status have the values of ft::Tracking and ft::CameraStatus and
// every array has the public length, checked at compile time in state_map.cpp;
// the fields are copied one by one, so a field appended to ft_state that is
// not mapped there stops the build.
// Requires: nothing; every ft_state value maps (0/1 flags: any nonzero is set).
// Promises: public_state(core_state(s)) == s for a state the library published.
// Thread safety: pure functions.
#pragma once

#include "common/track_state.h"
#include "facetrack.h"

namespace ft {

// The published state with struct_size = sizeof(ft_state).
ft_state public_state(const TrackState& state);

// A caller's state (ft_mouse_update), read as far as the full public layout.
TrackState core_state(const ft_state& state);

inline int32_t public_tracking(Tracking t) { return static_cast<int32_t>(t); }
inline int32_t public_camera_status(CameraStatus s) { return static_cast<int32_t>(s); }

}  // namespace ft

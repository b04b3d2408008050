// Which of the 68 landmarks the head hides from itself when it is turned.
//
// Represents: a table, per landmark, of the |yaw| from which the point is on the
// far side of the head (behind the nose, cheek or brow), in the view with the
// nose to the image's left (the other view uses the mirror partners). The table
// is measured, not chosen: bench/landmarks/visibility_table.py prints it from
// the AFLW2000 dev faces (where each point of the fitted 3D face falls away
// from the hand-annotated one seen in the image). The jaw points on the near
// side stay visible: there the outline is the silhouette, which the 3D kernel
// measures along the jaw line's normal only.
// Requires: a finite shape (the yaw is estimated from it: estimated_yaw_deg).
// Promises: 1 = visible, 0 = hidden; all 1 for a frontal face.
// Thread safety: pure function.
#pragma once

#include <array>
#include <cstdint>

#include "landmarks/shape.h"

namespace ft {

std::array<uint8_t, kShapePoints> visible_landmarks(const Shape& s);

// The same for a given yaw (degrees, > 0 = nose to the image's left).
std::array<uint8_t, kShapePoints> visible_landmarks_at_yaw(float yaw_deg);

}  // namespace ft

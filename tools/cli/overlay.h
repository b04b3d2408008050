// The picture a user looks at first: one video frame with what the tracker
// saw drawn on it.
//
// Represents: drawing only. Landmarks (68 points, contour lines), the projected
// Candide-3 mesh when the caller has it, the head pose as three axes from the
// head origin (X red = subject's left, Y green = up, Z blue = out of the face),
// AU bars with their standard deviation, and a status line (tracking state,
// confidence, latency, per-stage ms).
// Requires: an 8-bit BGR image; the camera intrinsics the tracker used.
// Promises: draws nothing the state did not measure (no pose, mesh or AU bars
// unless tracking == FT_TRACKING_TRACKING).
// Thread safety: pure function on the caller's image.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "facetrack.h"

namespace ft::cli {

struct OverlayMesh {
  std::vector<cv::Point2f> vertices;  // projected Candide-3 vertices, image pixels
  std::vector<cv::Vec3i> triangles;   // vertex indices
};

struct Intrinsics {
  float focal_px, cx, cy;
};

// The intrinsics ft_config implies for an image size (0 = derived defaults).
Intrinsics intrinsics_for(const ft_config& config, cv::Size image);

void draw_overlay(cv::Mat& bgr, const ft_state& state, const ft_stats& stats, const Intrinsics& camera,
                  const OverlayMesh* mesh);

}  // namespace ft::cli

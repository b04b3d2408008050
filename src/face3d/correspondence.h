// The iBUG 300-W 68-point markup <-> Candide-3 vertex correspondence.
//
// Represents: for each of the 68 landmarks (0-based iBUG order), the point of
// the Candide-3 mesh it sits on, as a blend of one or two vertices
// (p = (1 - w) * v[a] + w * v[b]), and whether it is a jaw contour point.
// The table is the one place this knowledge lives (correspondence.cpp).
// Jaw contour (iBUG 0-16): these are silhouette points that slide over the
// cheek as the head turns, so no fixed mesh point is right for them at every
// pose. We keep them as fixed blends along Candide's outline (spaced by arc
// length between vertices 62-61-63-65-10 and their mirror 29-28-30-32-10) and
// the kernel down-weights them (a larger measurement noise, growing with yaw
// on the side that turns away); see docs/kernel.md.
// Thread safety: constant data.
#pragma once

#include <array>

#include "landmarks/shape.h"

namespace ft {

struct LandmarkVertex {
  int a;        // Candide-3 vertex index
  int b;        // second vertex of the blend (== a when the landmark is a vertex)
  double w;     // weight of b
  bool contour; // jaw contour point (iBUG 0-16)
};

constexpr int kLandmarkCount = 68;
// iBUG 68-point regions (0-based): the jaw contour 0-16, its chin 6-10, the brows 17-26.
constexpr int kLastJawPoint = 16, kFirstChinPoint = 6, kLastChinPoint = 10;
constexpr int kFirstBrowPoint = 17, kLastBrowPoint = 26;

const std::array<LandmarkVertex, kLandmarkCount>& ibug68_to_candide3();

// Candide-3 vertices of the two pupils (eyeball vertices, averaged): the
// interpupillary distance that sets the metric scale is measured between them.
const std::array<int, 4>& left_pupil_vertices();   // subject's left (+X)
const std::array<int, 4>& right_pupil_vertices();

constexpr std::array<std::array<int, 2>, 2> lid_pairs(const EyeLandmarks& eye) {
  return {{{{eye.lids[0][0], eye.lids[0][1]}}, {{eye.lids[1][0], eye.lids[1][1]}}}};
}

// iBUG landmark pairs whose distances give the paper's Table 3 measures.
struct MeasureLandmarks {
  // Eyelid opening of each eye: the mean of the two upper/lower lid pairs
  // (the landmark stage's kEyes: 42-47 is the subject's left eye).
  std::array<std::array<int, 2>, 2> left_eye_pairs = lid_pairs(kEyes[1]);
  std::array<std::array<int, 2>, 2> right_eye_pairs = lid_pairs(kEyes[0]);
  std::array<int, 2> mouth_corners{{48, 54}};      // outer corners: mouth width
  std::array<int, 2> inner_lip_middle{{62, 66}};   // inner lip opening: mouth height
};

}  // namespace ft

#include "landmarks/visibility.h"

#include <cmath>

namespace ft {

namespace {

// |yaw| in degrees from which each point is hidden, nose to the image's left;
// 99 = never. bench/landmarks/visibility_table.py printed
// 45, 60, 60, 60, 60, 45, 99, 99, 99, 60, 75 x 7 (points 10-16), 60, 60, 99 ..., 60 (36),
// 75, 75, 99, 99, 75 (41), 99 ...; the near side's jaw (9-16) is kept as the silhouette.
constexpr std::array<float, kShapePoints> kHiddenFrom = [] {
  std::array<float, kShapePoints> t{};
  for (auto& v : t) v = 99.0f;
  t[0] = 45.0f;
  t[1] = t[2] = t[3] = t[4] = 60.0f;
  t[5] = 45.0f;
  t[17] = t[18] = 60.0f;  // the far brow's outer end
  t[36] = 60.0f;          // the far eye's outer corner
  t[37] = t[38] = t[41] = 75.0f;
  return t;
}();

}  // namespace

std::array<uint8_t, kShapePoints> visible_landmarks_at_yaw(float yaw_deg) {
  std::array<uint8_t, kShapePoints> visible{};
  const auto& mirror = mirror_index();
  const float turn = std::fabs(yaw_deg);
  for (int i = 0; i < kShapePoints; ++i) {
    // With the nose to the right, point i is the mirror partner of a point of the table's view.
    const int in_table = yaw_deg >= 0.0f ? i : mirror[static_cast<size_t>(i)];
    visible[static_cast<size_t>(i)] = turn < kHiddenFrom[static_cast<size_t>(in_table)] ? 1 : 0;
  }
  return visible;
}

std::array<uint8_t, kShapePoints> visible_landmarks(const Shape& s) {
  return visible_landmarks_at_yaw(estimated_yaw_deg(s));
}

}  // namespace ft

#include "landmarks/shape.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ft {

float Similarity::scale() const { return std::sqrt(a * a + b * b); }

float Similarity::angle_rad() const { return std::atan2(b, a); }

Similarity Similarity::inverse() const {
  float d = a * a + b * b;
  Similarity inv;
  inv.a = a / d;
  inv.b = -b / d;
  inv.tx = -(inv.a * tx - inv.b * ty);
  inv.ty = -(inv.b * tx + inv.a * ty);
  return inv;
}

Similarity Similarity::then(const Similarity& next) const {
  Similarity c;
  c.a = next.a * a - next.b * b;
  c.b = next.b * a + next.a * b;
  cv::Point2f t = next.apply({tx, ty});
  c.tx = t.x;
  c.ty = t.y;
  return c;
}

Shape transform(const Similarity& t, const Shape& s) {
  Shape out;
  for (int i = 0; i < kShapePoints; ++i) out[i] = t.apply(s[i]);
  return out;
}

Similarity estimate_similarity(const Shape& from, const Shape& to) {
  // Closed form: centre both, then a = sum(x.x' + y.y') / |x|^2, b = sum(x.y' - y.x') / |x|^2.
  // Four partial sums per total: independent chains of additions, not one
  // chain of 68 (this runs several times per stage).
  constexpr int kChains = 4;
  static_assert(kShapePoints % kChains == 0, "the chains split the points evenly");
  double sum_fx[kChains] = {}, sum_fy[kChains] = {}, sum_tx[kChains] = {}, sum_ty[kChains] = {};
  for (int i = 0; i < kShapePoints; i += kChains)
    for (int c = 0; c < kChains; ++c) {
      sum_fx[c] += from[i + c].x;
      sum_fy[c] += from[i + c].y;
      sum_tx[c] += to[i + c].x;
      sum_ty[c] += to[i + c].y;
    }
  auto total = [](const double (&parts)[kChains]) { return (parts[0] + parts[1]) + (parts[2] + parts[3]); };
  const double fx = total(sum_fx) / kShapePoints, fy = total(sum_fy) / kShapePoints;
  const double tx = total(sum_tx) / kShapePoints, ty = total(sum_ty) / kShapePoints;
  double part_a[kChains] = {}, part_b[kChains] = {}, part_norm[kChains] = {};
  for (int i = 0; i < kShapePoints; i += kChains)
    for (int c = 0; c < kChains; ++c) {
      const double x = from[i + c].x - fx, y = from[i + c].y - fy;
      const double u = to[i + c].x - tx, v = to[i + c].y - ty;
      part_a[c] += x * u + y * v;
      part_b[c] += x * v - y * u;
      part_norm[c] += x * x + y * y;
    }
  const double sa = total(part_a), sb = total(part_b), norm = total(part_norm);
  Similarity s;
  if (norm <= 1e-12) {  // degenerate source: pure translation
    s.tx = static_cast<float>(tx - fx);
    s.ty = static_cast<float>(ty - fy);
    return s;
  }
  s.a = static_cast<float>(sa / norm);
  s.b = static_cast<float>(sb / norm);
  s.tx = static_cast<float>(tx - (s.a * fx - s.b * fy));
  s.ty = static_cast<float>(ty - (s.b * fx + s.a * fy));
  return s;
}

const std::array<int, kShapePoints>& mirror_index() {
  static const std::array<int, kShapePoints> map = [] {
    std::array<int, kShapePoints> m{};
    for (int i = 0; i < kShapePoints; ++i) m[i] = i;
    auto pair = [&](int i, int j) {
      m[i] = j;
      m[j] = i;
    };
    for (int i = 0; i < 8; ++i) pair(i, 16 - i);        // jaw
    for (int i = 0; i < 5; ++i) pair(17 + i, 26 - i);   // brows
    pair(31, 35);                                        // nostrils
    pair(32, 34);
    for (int i = 0; i < 4; ++i) pair(36 + i, 45 - i);   // eyes, upper lids and corners
    pair(40, 47);                                        // lower lids
    pair(41, 46);
    for (int i = 0; i < 3; ++i) pair(48 + i, 54 - i);   // outer lips, top
    pair(55, 59);                                        // outer lips, bottom
    pair(56, 58);
    pair(60, 64);                                        // inner lips
    pair(61, 63);
    pair(65, 67);
    return m;
  }();
  return map;
}

Shape mirror_shape(const Shape& s, int image_width) {
  const auto& m = mirror_index();
  Shape out;
  float w1 = static_cast<float>(image_width - 1);
  for (int i = 0; i < kShapePoints; ++i) out[m[i]] = {w1 - s[i].x, s[i].y};
  return out;
}

float inter_ocular(const Shape& s) {
  cv::Point2f d = s[kLeftEyeOuter] - s[kRightEyeOuter];
  return std::sqrt(d.x * d.x + d.y * d.y);
}

float eye_aspect(const Shape& s, const EyeLandmarks& eye) {
  const float width = static_cast<float>(cv::norm(s[eye.corners[0]] - s[eye.corners[1]]));
  if (!(width > 0.0f)) return 0.0f;
  float gap = 0.0f;
  for (const auto& pair : eye.lids) gap += static_cast<float>(cv::norm(s[pair[0]] - s[pair[1]]));
  return 0.5f * gap / width;
}

float nme(const Shape& predicted, const Shape& truth) {
  double sum = 0;
  for (int i = 0; i < kShapePoints; ++i) {
    cv::Point2f d = predicted[i] - truth[i];
    sum += std::sqrt(static_cast<double>(d.x) * d.x + static_cast<double>(d.y) * d.y);
  }
  return static_cast<float>(sum / kShapePoints / std::max(inter_ocular(truth), 1e-6f));
}

cv::Rect2f bounding_box(const Shape& s) {
  float x0 = s[0].x, x1 = s[0].x, y0 = s[0].y, y1 = s[0].y;
  for (const auto& p : s) {
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  return {x0, y0, x1 - x0, y1 - y0};
}

double inner_points_nme(const Shape& fit, const Shape& truth) {
  constexpr int kFirstInnerPoint = 17;  // iBUG: the jaw is 0-16
  const cv::Rect2f b = bounding_box(truth);
  double sum = 0;
  for (int i = kFirstInnerPoint; i < kShapePoints; ++i)
    sum += cv::norm(fit[static_cast<size_t>(i)] - truth[static_cast<size_t>(i)]);
  return sum / (kShapePoints - kFirstInnerPoint) / std::sqrt(static_cast<double>(b.width) * b.height);
}

bool is_finite(const Shape& s) {
  for (const auto& p : s)
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return false;
  return true;
}

Shape generalised_procrustes_mean(const std::vector<Shape>& shapes, float iod) {
  Shape mean = shapes.front();
  for (int iter = 0; iter < 6; ++iter) {
    Eigen::VectorXd acc = Eigen::VectorXd::Zero(2 * kShapePoints);
    for (const Shape& s : shapes) acc += as_vector(transform(estimate_similarity(s, mean), s)).cast<double>();
    acc /= static_cast<double>(shapes.size());
    Shape next;
    as_vector(next) = acc.cast<float>();
    // Normalise: eye line horizontal, inter-ocular distance = iod, centroid at 0.
    cv::Point2f eye = next[kRightEyeOuter] - next[kLeftEyeOuter];
    float angle = std::atan2(eye.y, eye.x);
    float s = iod / inter_ocular(next);
    Similarity upright;
    upright.a = s * std::cos(-angle);
    upright.b = s * std::sin(-angle);
    next = transform(upright, next);
    cv::Point2f c(0, 0);
    for (const auto& p : next) c += p;
    c *= 1.0f / kShapePoints;
    for (auto& p : next) p -= c;
    mean = next;
  }
  return mean;
}

float estimated_yaw_deg(const Shape& s) {
  cv::Point2f u = s[45] - s[36];
  const float n = std::sqrt(u.x * u.x + u.y * u.y);
  u = n > 1e-3f ? u * (1.0f / n) : cv::Point2f(1.0f, 0.0f);
  float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
  for (int i = 0; i <= 16; ++i) {
    const float t = s[i].dot(u);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  if (!(hi - lo > 1e-3f)) return 0.0f;
  return -66.0f * ((s[30].dot(u) - lo) / (hi - lo) - 0.5f);
}

}  // namespace ft

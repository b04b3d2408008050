#include "kernel/eye_closure.h"

#include <algorithm>
#include <cmath>

namespace ft {

namespace {

// iBUG 0-based: corners, then the {upper, lower} lid pairs. Eye 0 is the
// subject's left (42-47, on the image's right), eye 1 the right (36-41).
struct EyePoints {
  int corners[2];
  int lids[2][2];
};
constexpr EyePoints kEyePoints[2] = {{{42, 45}, {{43, 47}, {44, 46}}}, {{36, 39}, {{37, 41}, {38, 40}}}};

bool finite_point(const std::array<float, 2>& p) { return std::isfinite(p[0]) && std::isfinite(p[1]); }

double distance(const std::array<float, 2>& a, const std::array<float, 2>& b) {
  return std::hypot(static_cast<double>(a[0]) - b[0], static_cast<double>(a[1]) - b[1]);
}

}  // namespace

void EyeClosureMeter::reset() {
  for (auto& w : window_) w.clear();
  next_ = {0, 0};
}

double EyeClosureMeter::own_neutral(int eye) const {
  const std::vector<double>& w = window_[static_cast<size_t>(eye)];
  if (w.empty()) return 0.0;
  scratch_.assign(w.begin(), w.end());
  const auto k = static_cast<std::ptrdiff_t>(config_.neutral_quantile * static_cast<double>(scratch_.size() - 1) + 0.5);
  std::nth_element(scratch_.begin(), scratch_.begin() + k, scratch_.end());
  return scratch_[static_cast<size_t>(k)];
}

std::array<EyeReading, 2> EyeClosureMeter::measure(const std::array<std::array<float, 2>, 68>& points,
                                                   const std::array<double, 68>& sigma_px) {
  std::array<EyeReading, 2> out{};
  std::array<double, 2> variance{};
  for (int e = 0; e < 2; ++e) {
    const EyePoints& eye = kEyePoints[e];
    bool complete = finite_point(points[eye.corners[0]]) && finite_point(points[eye.corners[1]]);
    for (const auto& pair : eye.lids) complete = complete && finite_point(points[pair[0]]) && finite_point(points[pair[1]]);
    const double width = complete ? distance(points[eye.corners[0]], points[eye.corners[1]]) : 0.0;
    if (!(width > 1e-6)) continue;
    EyeReading& r = out[static_cast<size_t>(e)];
    r.measured = true;
    // Each lid pair's gap is measured across the eye (along the normal of the
    // corner line, toward the lower lid), signed: a distance would be biased
    // up by the landmark noise on a shut eye, where the two points coincide.
    const auto& c0 = points[eye.corners[0]];
    const auto& c1 = points[eye.corners[1]];
    const double nx = -(static_cast<double>(c1[1]) - c0[1]) / width, ny = (static_cast<double>(c1[0]) - c0[0]) / width;
    double gap = 0, gap_var = 0;
    for (const auto& pair : eye.lids) {
      const auto& upper = points[pair[0]];
      const auto& lower = points[pair[1]];
      gap += 0.5 * ((static_cast<double>(lower[0]) - upper[0]) * nx + (static_cast<double>(lower[1]) - upper[1]) * ny);
      gap_var += 0.25 * (sigma_px[pair[0]] * sigma_px[pair[0]] + sigma_px[pair[1]] * sigma_px[pair[1]]);
    }
    r.ratio = gap / width;
    const double width_var = sigma_px[eye.corners[0]] * sigma_px[eye.corners[0]] +
                             sigma_px[eye.corners[1]] * sigma_px[eye.corners[1]];
    // r = gap / width, first order: var(r) = var(gap) / w^2 + r^2 var(w) / w^2.
    variance[static_cast<size_t>(e)] = (gap_var + r.ratio * r.ratio * width_var) / (width * width);
    std::vector<double>& w = window_[static_cast<size_t>(e)];
    const auto capacity = static_cast<size_t>(std::max(1, config_.neutral_window));
    if (w.size() < capacity) {
      w.push_back(r.ratio);
    } else {
      w[next_[static_cast<size_t>(e)]] = r.ratio;
      next_[static_cast<size_t>(e)] = (next_[static_cast<size_t>(e)] + 1) % capacity;
    }
  }
  const std::array<double, 2> own = {own_neutral(0), own_neutral(1)};
  for (int e = 0; e < 2; ++e) {
    EyeReading& r = out[static_cast<size_t>(e)];
    if (!r.measured) continue;
    r.neutral = std::max({own[static_cast<size_t>(e)], config_.other_eye_floor * own[static_cast<size_t>(1 - e)],
                          config_.min_neutral});
    r.closure = std::clamp(config_.gain * (1.0 - r.ratio / r.neutral), -1.0, 1.0);
    r.closure_std = config_.gain * config_.std_scale * std::sqrt(variance[static_cast<size_t>(e)]) / r.neutral;
  }
  return out;
}

void BlinkEvents::update(const std::array<bool, 2>& closed, int64_t timestamp_us) {
  for (size_t e = 0; e < 2; ++e) {
    EyeEvents& eye = eyes_[e];
    if (closed[e] && !eye.closed_now) eye.last_start_us = timestamp_us;
    // Its length runs to the frame it is seen open again (one closed frame at 30 fps: 33 ms).
    if (closed[e] || eye.closed_now) eye.last_ms = 1e-3 * static_cast<double>(timestamp_us - eye.last_start_us);
    if (!closed[e] && eye.closed_now) ++eye.count;
    eye.closed_now = closed[e];
  }
}

void BlinkEvents::lost() {
  for (EyeEvents& eye : eyes_) eye.closed_now = false;
}

}  // namespace ft

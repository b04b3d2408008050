#include "blendshapes/blendshape_estimator.h"

#include <algorithm>
#include <cmath>

namespace ft {

namespace {

constexpr float kPi = 3.14159265358979f;

float clamp01(float v) { return std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f; }

// Landmarks in the face frame: origin between the outer eye corners (iBUG 36,
// 45), u along the eye line toward the image right (the subject's left), v
// perpendicular to it, down. Units: the inter-ocular distance seen in the
// image. u needs no yaw correction (the eye line shrinks with it); v is
// scaled by cos(yaw) / cos(pitch) so that both axes keep their frontal units.
class FaceFrame {
 public:
  explicit FaceFrame(const TrackState& s) : s_(s) {
    float dx = s.landmarks[45][0] - s.landmarks[36][0], dy = s.landmarks[45][1] - s.landmarks[36][1];
    iod_ = std::max(std::hypot(dx, dy), 1e-3f);
    ex_[0] = dx / iod_;
    ex_[1] = dy / iod_;
    origin_[0] = 0.5f * (s.landmarks[36][0] + s.landmarks[45][0]);
    origin_[1] = 0.5f * (s.landmarks[36][1] + s.landmarks[45][1]);
    float yaw = s.rotation_deg[0] * kPi / 180.0f, pitch = s.rotation_deg[1] * kPi / 180.0f;
    v_scale_ = std::max(std::cos(yaw), 0.5f) / std::max(std::cos(pitch), 0.5f);
  }
  float u(int i) const {
    return ((s_.landmarks[i][0] - origin_[0]) * ex_[0] + (s_.landmarks[i][1] - origin_[1]) * ex_[1]) / iod_;
  }
  float v(int i) const {
    return ((s_.landmarks[i][1] - origin_[1]) * ex_[0] - (s_.landmarks[i][0] - origin_[0]) * ex_[1]) / iod_ *
           v_scale_;
  }
  float mean_v(int first, int last) const {
    float sum = 0;
    for (int i = first; i <= last; ++i) sum += v(i);
    return sum / static_cast<float>(last - first + 1);
  }

 private:
  const TrackState& s_;
  float iod_ = 1, ex_[2] = {1, 0}, origin_[2] = {0, 0}, v_scale_ = 1;
};

// Extents: the change of a measure that reads 1. Landmark measures are in
// inter-ocular units (docs/output.md); animation units are Candide-3
// coefficients, whose full extent is about 1, read as full at 0.6.
constexpr float kAuFull = 0.6f;
constexpr float kJawFull = 0.6f;
constexpr float kWideFull = 0.3f;       // eye net closure below neutral (units of a full closure)
constexpr float kShiftFull = 0.12f;     // chin / mouth sideways
constexpr float kLipGapFull = 0.45f;    // inner lips apart with the mouth wide open
constexpr float kRaiseFull = 0.07f;     // mouth corner up (smile)
constexpr float kDropFull = 0.06f;      // mouth corner down (frown)
constexpr float kCornerOutFull = 0.08f; // mouth corner outward (stretch)
constexpr float kNarrowFull = 0.25f;    // mouth width lost, as a share of the neutral width
constexpr float kRollFull = 0.6f;       // lip red thickness lost, as a share of neutral
constexpr float kLowerDropFull = 0.15f; // lower lip side below its corner
constexpr float kLipLiftFull = 0.05f;   // upper lip side toward the nostril
constexpr float kBrowFull = 0.08f;      // brow up
constexpr float kBrowDownFull = 0.06f;  // brow down
// Mouth corners sit partway down the opening: with the lips apart they drop
// by about this share of the inner lip gap without any frown.
constexpr float kCornerGapShare = 0.3f;
// Floors of the rest spread (a neutral window can be quieter than the
// measure ever is again): about half a pixel at a 100-pixel inter-ocular
// distance for landmark measures, 2 % of a unit's range for units.
constexpr float kLandmarkSpreadFloor = 0.005f;
constexpr float kUnitSpreadFloor = 0.02f;
// A unit's band is at most a quarter of the units' extent: a restless neutral
// window (the user speaking) must not swallow most of a coefficient's range.
constexpr float kUnitBandCap = 0.25f * kAuFull;
// The mouth-opening measures' neutral is this quantile of the neutral frames,
// not their median: a word during the capture only ever opens the mouth.
constexpr float kOpeningNeutralQuantile = 0.1f;
// A frame is at rest (the neutral follows it) when every landmark measure is
// within this many rest bands of its neutral.
constexpr float kAtRestBands = 2.0f;

using M = BlendshapeEstimator;

}  // namespace

BlendshapeEstimator::BlendshapeEstimator(int neutral_frames) : needed_(std::max(neutral_frames, 1)) {}

void BlendshapeEstimator::recapture_neutral() {
  collected_.clear();
  ready_ = false;
}

BlendshapeEstimator::Measures BlendshapeEstimator::measure(const TrackState& s) {
  FaceFrame f(s);
  Measures m{};
  m[kCloseLeft] = s.au[kAuLeftEyeClosed];
  m[kCloseRight] = s.au[kAuRightEyeClosed];
  m[kLidTightener] = s.au[kAuLidTightener];
  m[kJawDrop] = s.au[kAuJawDrop];
  m[kLipPresser] = s.au[kAuLipPresser];
  m[kNoseWrinkler] = s.au[kAuNoseWrinkler];
  // The brow lowerer, outer brow raiser, lip corner depressor and upper lip
  // raiser units are not used: on a still face they wander by a third of
  // their range (bench/output/blendshapes_clips.txt, run 1), and the
  // landmarks see those motions directly.
  // iBUG points: 48/54 mouth corners (subject's right/left), 51/57 outer lip
  // centres, 62/66 inner lip centres, 8 chin, 17-21/22-26 brows (right/left),
  // 36-41/42-47 eyes, 31/35 nostrils, 33 subnasale, 50/52 upper and 58/56
  // lower lip sides. Sideways measures are taken against the subnasale: it is
  // fixed to the skull and lies at about the depth of the lips and chin, so a
  // head turn moves it with them (the eye line, 2-3 cm further back, does not).
  float gap = f.v(66) - f.v(62);
  float centre_u = 0.5f * (f.u(51) + f.u(57));
  m[kChinShift] = f.u(8) - f.u(33);
  m[kMouthShift] = 0.25f * (f.u(48) + f.u(54) + f.u(51) + f.u(57)) - f.u(33);
  m[kLipGap] = gap;
  m[kMouthWidth] = f.u(54) - f.u(48);
  m[kCornerRaiseLeft] = f.v(51) - f.v(54) + kCornerGapShare * gap;
  m[kCornerRaiseRight] = f.v(51) - f.v(48) + kCornerGapShare * gap;
  m[kCornerOutLeft] = f.u(54) - centre_u;
  m[kCornerOutRight] = centre_u - f.u(48);
  m[kUpperLipThickness] = f.v(62) - f.v(51);
  m[kLowerLipThickness] = f.v(57) - f.v(66);
  m[kLowerLipDropLeft] = f.v(56) - f.v(54);
  m[kLowerLipDropRight] = f.v(58) - f.v(48);
  m[kUpperLipLiftLeft] = f.v(52) - f.v(35);
  m[kUpperLipLiftRight] = f.v(50) - f.v(31);
  m[kBrowHeightLeft] = f.mean_v(42, 47) - f.mean_v(22, 26);
  m[kBrowHeightRight] = f.mean_v(36, 41) - f.mean_v(17, 21);
  m[kInnerBrowHeight] = 0.5f * ((f.v(39) - f.v(21)) + (f.v(42) - f.v(22)));
  m[kOuterBrowLeft] = f.v(45) - 0.5f * (f.v(25) + f.v(26));
  m[kOuterBrowRight] = f.v(36) - 0.5f * (f.v(17) + f.v(18));
  for (float& v : m)
    if (!std::isfinite(v)) v = 0.0f;
  return m;
}

BlendshapeEstimator::Measures BlendshapeEstimator::rest_band(const Measures& spread) {
  Measures band{};
  for (int i = 0; i < kMeasureCount; ++i) {
    float floor = i < kFirstLandmarkMeasure ? kUnitSpreadFloor : kLandmarkSpreadFloor;
    band[i] = kRestBandSpreads * std::max(std::isfinite(spread[i]) ? spread[i] : 0.0f, floor);
    if (i < kFirstLandmarkMeasure) band[i] = std::min(band[i], kUnitBandCap);
  }
  return band;
}

BlendshapeValues BlendshapeEstimator::coefficients(const Measures& now, const Measures& neutral,
                                                   const Measures& band) {
  // The change from neutral beyond the rest band (a dead zone of the user's
  // own noise), keeping its sign.
  Measures d{};
  for (int i = 0; i < kMeasureCount; ++i) {
    float change = now[i] - neutral[i];
    d[i] = std::copysign(std::max(std::fabs(change) - band[i], 0.0f), change);
  }
  BlendshapeValues b{};
  // Lids meeting (closure 1) read 1 whatever the neutral and its band.
  auto blink = [&](int close) { return clamp01(d[close] / std::max(1.0f - neutral[close] - band[close], 0.3f)); };
  b[kEyeBlinkLeft] = blink(M::kCloseLeft);
  b[kEyeBlinkRight] = blink(M::kCloseRight);
  b[kEyeWideLeft] = clamp01(-d[M::kCloseLeft] / kWideFull);
  b[kEyeWideRight] = clamp01(-d[M::kCloseRight] / kWideFull);
  b[kEyeSquintLeft] = b[kEyeSquintRight] = clamp01(d[M::kLidTightener] / kAuFull);

  b[kJawOpen] = clamp01(d[M::kJawDrop] / kJawFull);
  b[kJawLeft] = clamp01(d[M::kChinShift] / kShiftFull);
  b[kJawRight] = clamp01(-d[M::kChinShift] / kShiftFull);

  float lips_apart = clamp01(d[M::kLipGap] / kLipGapFull);
  b[kMouthClose] = clamp01(b[kJawOpen] - lips_apart);
  float narrow = clamp01(-d[M::kMouthWidth] / (kNarrowFull * std::max(neutral[M::kMouthWidth], 0.3f)));
  float rounded_open = std::min(1.0f, 3.0f * lips_apart);
  b[kMouthPucker] = clamp01(narrow * (1.0f - rounded_open));
  b[kMouthFunnel] = clamp01(narrow * rounded_open);
  b[kMouthLeft] = clamp01(d[M::kMouthShift] / kShiftFull);
  b[kMouthRight] = clamp01(-d[M::kMouthShift] / kShiftFull);
  b[kMouthSmileLeft] = clamp01(d[M::kCornerRaiseLeft] / kRaiseFull);
  b[kMouthSmileRight] = clamp01(d[M::kCornerRaiseRight] / kRaiseFull);
  b[kMouthFrownLeft] = clamp01(-d[M::kCornerRaiseLeft] / kDropFull);
  b[kMouthFrownRight] = clamp01(-d[M::kCornerRaiseRight] / kDropFull);
  b[kMouthStretchLeft] = clamp01(d[M::kCornerOutLeft] / kCornerOutFull * (1.0f - b[kMouthSmileLeft]));
  b[kMouthStretchRight] = clamp01(d[M::kCornerOutRight] / kCornerOutFull * (1.0f - b[kMouthSmileRight]));
  b[kMouthRollUpper] =
      clamp01(-d[M::kUpperLipThickness] / (kRollFull * std::max(neutral[M::kUpperLipThickness], 0.03f)));
  b[kMouthRollLower] =
      clamp01(-d[M::kLowerLipThickness] / (kRollFull * std::max(neutral[M::kLowerLipThickness], 0.03f)));
  b[kMouthPressLeft] = b[kMouthPressRight] = clamp01(d[M::kLipPresser] / kAuFull);
  b[kMouthLowerDownLeft] = clamp01(d[M::kLowerLipDropLeft] / kLowerDropFull);
  b[kMouthLowerDownRight] = clamp01(d[M::kLowerLipDropRight] / kLowerDropFull);
  b[kMouthUpperUpLeft] = clamp01(-d[M::kUpperLipLiftLeft] / kLipLiftFull);
  b[kMouthUpperUpRight] = clamp01(-d[M::kUpperLipLiftRight] / kLipLiftFull);

  b[kBrowDownLeft] = clamp01(-d[M::kBrowHeightLeft] / kBrowDownFull);
  b[kBrowDownRight] = clamp01(-d[M::kBrowHeightRight] / kBrowDownFull);
  b[kBrowInnerUp] = clamp01(d[M::kInnerBrowHeight] / kBrowFull);
  b[kBrowOuterUpLeft] = clamp01(d[M::kOuterBrowLeft] / kBrowFull);
  b[kBrowOuterUpRight] = clamp01(d[M::kOuterBrowRight] / kBrowFull);

  b[kNoseSneerLeft] = b[kNoseSneerRight] = clamp01(d[M::kNoseWrinkler] / kAuFull);
  for (int i = 0; i < kBlendshapeCount; ++i)
    if (blendshape_unobservable(i)) b[i] = 0.0f;
  return b;
}

void BlendshapeEstimator::capture(const Measures& now) {
  collected_.push_back(now);
  if (static_cast<int>(collected_.size()) < needed_) return;
  // Median per measure (a blink during the capture does not move it; the
  // mouth opening takes a low quantile), and the median absolute deviation
  // about it as the rest spread.
  auto quantile = [](std::vector<float>& v, float q) {
    auto at = v.begin() + static_cast<long>(q * static_cast<float>(v.size() - 1) + 0.5f);
    std::nth_element(v.begin(), at, v.end());
    return *at;
  };
  std::vector<float> column(collected_.size());
  Measures spread{};
  for (int k = 0; k < kMeasureCount; ++k) {
    for (size_t i = 0; i < collected_.size(); ++i) column[i] = collected_[i][k];
    bool opening = k == kJawDrop || k == kLipGap;
    neutral_[k] = quantile(column, opening ? kOpeningNeutralQuantile : 0.5f);
    for (size_t i = 0; i < collected_.size(); ++i) column[i] = std::fabs(collected_[i][k] - neutral_[k]);
    spread[k] = 1.4826f * quantile(column, 0.5f);  // a normal distribution's sigma
  }
  band_ = rest_band(spread);
  collected_.clear();
  ready_ = true;
}

void BlendshapeEstimator::follow(const Measures& now) {
  for (int k = kFirstLandmarkMeasure; k < kMeasureCount; ++k)
    if (std::fabs(now[k] - neutral_[k]) > kAtRestBands * band_[k]) return;
  for (int k = 0; k < kMeasureCount; ++k) neutral_[k] += (now[k] - neutral_[k]) / kNeutralFollowFrames;
}

BlendshapeFrame BlendshapeEstimator::update(const TrackState& s) {
  BlendshapeFrame out;
  out.frame_index = s.frame_index;
  if (s.tracking != Tracking::kTracking) {
    out.neutral_frames = static_cast<int32_t>(ready_ ? needed_ : collected_.size());
    out.neutral_ready = ready_;
    return out;
  }
  Measures now = measure(s);
  // While the kernel still fits the person's shape, part of each expression is
  // taken for shape and the units drift: the neutral waits for the frozen shape.
  if (!ready_ && s.shape_registered)
    capture(now);
  else if (ready_)
    follow(now);
  out.neutral_ready = ready_;
  out.neutral_frames = static_cast<int32_t>(ready_ ? needed_ : collected_.size());
  if (!ready_) return out;
  out.values = coefficients(now, neutral_, band_);
  out.valid = true;
  return out;
}

}  // namespace ft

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
  explicit FaceFrame(const ft_state& s) : s_(s) {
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
  const ft_state& s_;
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

using M = BlendshapeEstimator;

}  // namespace

BlendshapeEstimator::BlendshapeEstimator(int neutral_frames) : needed_(std::max(neutral_frames, 1)) {}

void BlendshapeEstimator::recapture_neutral() {
  collected_.clear();
  ready_ = false;
}

BlendshapeEstimator::Measures BlendshapeEstimator::measure(const ft_state& s) {
  FaceFrame f(s);
  Measures m{};
  m[kCloseLeft] = s.au[FT_AU_LEFT_EYE_CLOSED];
  m[kCloseRight] = s.au[FT_AU_RIGHT_EYE_CLOSED];
  m[kLidTightener] = s.au[FT_AU_LID_TIGHTENER];
  m[kJawDrop] = s.au[FT_AU_JAW_DROP];
  m[kLipPresser] = s.au[FT_AU_LIP_PRESSER];
  m[kCornerDepressor] = s.au[FT_AU_LIP_CORNER_DEPRESSOR];
  m[kUpperLipRaiser] = s.au[FT_AU_UPPER_LIP_RAISER];
  m[kBrowLowerer] = s.au[FT_AU_BROW_LOWERER];
  m[kOuterBrowRaiser] = s.au[FT_AU_OUTER_BROW_RAISER];
  m[kNoseWrinkler] = s.au[FT_AU_NOSE_WRINKLER];
  // iBUG points: 48/54 mouth corners (subject's right/left), 51/57 outer lip
  // centres, 62/66 inner lip centres, 8 chin, 17-21/22-26 brows (right/left),
  // 36-41/42-47 eyes, 31/35 nostrils, 50/52 upper and 58/56 lower lip sides.
  float gap = f.v(66) - f.v(62);
  float centre_u = 0.5f * (f.u(51) + f.u(57));
  m[kChinShift] = f.u(8);
  m[kMouthShift] = 0.25f * (f.u(48) + f.u(54) + f.u(51) + f.u(57));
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

BlendshapeValues BlendshapeEstimator::coefficients(const Measures& now, const Measures& neutral) {
  Measures d{};
  for (int i = 0; i < kMeasureCount; ++i) d[i] = now[i] - neutral[i];
  BlendshapeValues b{};
  auto blink = [&](int close) { return clamp01(d[close] / std::max(1.0f - neutral[close], 0.3f)); };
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
  float depressor = d[M::kCornerDepressor] / kAuFull;
  b[kMouthFrownLeft] = clamp01(std::max(-d[M::kCornerRaiseLeft] / kDropFull, depressor));
  b[kMouthFrownRight] = clamp01(std::max(-d[M::kCornerRaiseRight] / kDropFull, depressor));
  b[kMouthStretchLeft] = clamp01(d[M::kCornerOutLeft] / kCornerOutFull * (1.0f - b[kMouthSmileLeft]));
  b[kMouthStretchRight] = clamp01(d[M::kCornerOutRight] / kCornerOutFull * (1.0f - b[kMouthSmileRight]));
  b[kMouthRollUpper] =
      clamp01(-d[M::kUpperLipThickness] / (kRollFull * std::max(neutral[M::kUpperLipThickness], 0.03f)));
  b[kMouthRollLower] =
      clamp01(-d[M::kLowerLipThickness] / (kRollFull * std::max(neutral[M::kLowerLipThickness], 0.03f)));
  b[kMouthPressLeft] = b[kMouthPressRight] = clamp01(d[M::kLipPresser] / kAuFull);
  b[kMouthLowerDownLeft] = clamp01(d[M::kLowerLipDropLeft] / kLowerDropFull);
  b[kMouthLowerDownRight] = clamp01(d[M::kLowerLipDropRight] / kLowerDropFull);
  float raiser = d[M::kUpperLipRaiser] / kAuFull;
  b[kMouthUpperUpLeft] = clamp01(std::max(-d[M::kUpperLipLiftLeft] / kLipLiftFull, raiser));
  b[kMouthUpperUpRight] = clamp01(std::max(-d[M::kUpperLipLiftRight] / kLipLiftFull, raiser));

  float lowerer = d[M::kBrowLowerer] / kAuFull;
  b[kBrowDownLeft] = clamp01(std::max(-d[M::kBrowHeightLeft] / kBrowDownFull, lowerer));
  b[kBrowDownRight] = clamp01(std::max(-d[M::kBrowHeightRight] / kBrowDownFull, lowerer));
  b[kBrowInnerUp] = clamp01(d[M::kInnerBrowHeight] / kBrowFull);
  float outer_raiser = d[M::kOuterBrowRaiser] / kAuFull;
  b[kBrowOuterUpLeft] = clamp01(std::max(d[M::kOuterBrowLeft] / kBrowFull, outer_raiser));
  b[kBrowOuterUpRight] = clamp01(std::max(d[M::kOuterBrowRight] / kBrowFull, outer_raiser));

  b[kNoseSneerLeft] = b[kNoseSneerRight] = clamp01(d[M::kNoseWrinkler] / kAuFull);
  for (int i = 0; i < kBlendshapeCount; ++i)
    if (blendshape_unobservable(i)) b[i] = 0.0f;
  return b;
}

BlendshapeFrame BlendshapeEstimator::update(const ft_state& s) {
  BlendshapeFrame out;
  out.frame_index = s.frame_index;
  if (s.tracking != FT_TRACKING_TRACKING) {
    out.neutral_frames = static_cast<int32_t>(ready_ ? needed_ : collected_.size());
    out.neutral_ready = ready_;
    return out;
  }
  Measures now = measure(s);
  // While the kernel still fits the person's shape, part of each expression is
  // taken for shape and the units drift: the neutral waits for the frozen shape.
  if (!ready_ && s.shape_registered) {
    collected_.push_back(now);
    if (static_cast<int>(collected_.size()) >= needed_) {
      // Median per measure: a blink or a word during the capture does not move it.
      std::vector<float> column(collected_.size());
      for (int k = 0; k < kMeasureCount; ++k) {
        for (size_t i = 0; i < collected_.size(); ++i) column[i] = collected_[i][k];
        std::nth_element(column.begin(), column.begin() + static_cast<long>(column.size() / 2), column.end());
        neutral_[k] = column[column.size() / 2];
      }
      collected_.clear();
      ready_ = true;
    }
  }
  out.neutral_ready = ready_;
  out.neutral_frames = static_cast<int32_t>(ready_ ? needed_ : collected_.size());
  if (!ready_) return out;
  out.values = coefficients(now, neutral_);
  out.valid = true;
  return out;
}

}  // namespace ft

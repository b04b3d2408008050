// ft::BlendshapeEstimator - the 52 ARKit coefficients from one tracked state.
//
// Represents: one user's face as avatar apps read it. Each frame, raw
// measures are taken from the 68 landmarks in a face frame (origin between the
// outer eye corners, x along the eye line, distances in units of the
// inter-ocular distance, v scaled by cos(yaw) / cos(pitch); sideways measures
// taken against the subnasale, which sits at the lips' depth, so head yaw does
// not move them) and, where the landmarks cannot see the motion (eye closure,
// jaw drop, lid tightener, lip presser, nose wrinkler), from the fitted
// model's animation units. The coefficients are those measures relative to
// the user's neutral face, minus the user's own rest band, each divided by the
// change that means "full extent" and clamped to 0..1 (docs/output.md lists
// the measure and the extent of every coefficient).
// Neutral: the per-measure median (the 10th percentile for the two mouth
// opening measures: a word during the capture only opens the mouth) over the
// first neutral_frames tracked frames once the kernel has registered the
// person's shape (before that the units still drift as shape and expression
// are told apart; the user is asked to rest meanwhile), or over the frames
// after recapture_neutral(). The same frames give each measure's rest spread
// (1.4826 x median absolute deviation, with a floor): a measure counts only
// beyond kRestBandSpreads spreads of its neutral (a unit's band is capped at a
// quarter of its extent). After the capture the neutral keeps following the
// measures slowly (1 / kNeutralFollowFrames per frame) on frames whose
// landmark measures all sit within two bands of neutral, so units that wander
// on a still face are re-centred. The neutral survives tracking losses (same
// person) and is forgotten by reset().
// Requires: states as ft::Tracker publishes them (zeros while not tracking).
// Promises: every value is finite and in 0..1; all zero (valid = false) while
// the face is not tracked or the neutral is still being captured; the
// unobservable coefficients (blendshape_unobservable) are always 0.
// Thread safety: none; the tracker's processing thread drives it.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "blendshapes/blendshape_set.h"
#include "common/track_state.h"

namespace ft {

struct BlendshapeFrame {
  uint64_t frame_index = 0;     // the state's
  BlendshapeValues values{};
  bool valid = false;           // a tracked face with a captured neutral
  int32_t neutral_frames = 0;   // frames in the neutral so far (== needed once captured)
  bool neutral_ready = false;
};

class BlendshapeEstimator {
 public:
  // The raw measures, one per row of the table in docs/output.md.
  enum Measure : int {
    // animation units (the landmarks cannot see these motions)
    kCloseLeft, kCloseRight, kLidTightener, kJawDrop, kLipPresser, kNoseWrinkler,
    // landmarks
    kChinShift, kMouthShift, kLipGap, kMouthWidth, kCornerRaiseLeft, kCornerRaiseRight, kCornerOutLeft,
    kCornerOutRight, kUpperLipThickness, kLowerLipThickness, kLowerLipDropLeft, kLowerLipDropRight,
    kUpperLipLiftLeft, kUpperLipLiftRight, kBrowHeightLeft, kBrowHeightRight, kInnerBrowHeight,
    kOuterBrowLeft, kOuterBrowRight,
    kMeasureCount
  };
  static constexpr int kFirstLandmarkMeasure = kChinShift;
  using Measures = std::array<float, kMeasureCount>;
  // A measure counts only beyond this many rest spreads of its neutral.
  static constexpr float kRestBandSpreads = 3.0f;
  // The neutral's time constant, in frames at rest, once captured.
  static constexpr float kNeutralFollowFrames = 250.0f;

  explicit BlendshapeEstimator(int neutral_frames = 30);

  BlendshapeFrame update(const TrackState& state);
  // The next neutral_frames tracked frames become the new neutral.
  void recapture_neutral();
  // Forgets the neutral (a new person).
  void reset() { recapture_neutral(); }

  // The raw measures of one tracked state (exposed for tests).
  static Measures measure(const TrackState& state);
  // Coefficients from measures, a neutral and the rest band (the half-width of
  // each measure's dead zone around neutral); exposed for tests.
  static BlendshapeValues coefficients(const Measures& now, const Measures& neutral, const Measures& band);
  // The rest band of each measure from its rest spread (floored).
  static Measures rest_band(const Measures& spread);

 private:
  int needed_;
  std::vector<Measures> collected_;
  void capture(const Measures& now);
  void follow(const Measures& now);

  Measures neutral_{};
  Measures band_{};
  bool ready_ = false;
};

}  // namespace ft

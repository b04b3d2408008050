// ft::BlendshapeEstimator - the 52 ARKit coefficients from one tracked state.
//
// Represents: one user's face as avatar apps read it. Each frame, raw
// measures are taken from the fitted model's animation units (pose-free, from
// the 3D fit) and from the 68 landmarks in a face frame (origin between the
// outer eye corners, x along the eye line, distances in units of the
// inter-ocular distance, the horizontal ones divided by cos(yaw)). The
// coefficients are those measures relative to the user's neutral face, each
// divided by the change that means "full extent" and clamped to 0..1
// (docs/output.md lists the measure and the extent of every coefficient).
// Neutral: the per-measure median over the first neutral_frames tracked frames
// once the kernel has registered the person's shape (before that the units
// still drift as shape and expression are told apart; the user is asked to
// rest meanwhile), or over the frames after recapture_neutral(). It survives tracking losses (same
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
#include "facetrack.h"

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
    kCloseLeft, kCloseRight, kLidTightener, kJawDrop, kChinShift, kMouthShift, kLipGap, kMouthWidth,
    kCornerRaiseLeft, kCornerRaiseRight, kCornerOutLeft, kCornerOutRight, kUpperLipThickness,
    kLowerLipThickness, kLipPresser, kCornerDepressor, kLowerLipDropLeft, kLowerLipDropRight,
    kUpperLipLiftLeft, kUpperLipLiftRight, kUpperLipRaiser, kBrowHeightLeft, kBrowHeightRight,
    kInnerBrowHeight, kOuterBrowLeft, kOuterBrowRight, kBrowLowerer, kOuterBrowRaiser, kNoseWrinkler,
    kMeasureCount
  };
  using Measures = std::array<float, kMeasureCount>;

  explicit BlendshapeEstimator(int neutral_frames = 30);

  BlendshapeFrame update(const ft_state& state);
  // The next neutral_frames tracked frames become the new neutral.
  void recapture_neutral();
  // Forgets the neutral (a new person).
  void reset() { recapture_neutral(); }

  // The raw measures of one tracked state (exposed for tests).
  static Measures measure(const ft_state& state);
  // Coefficients from measures and a neutral (exposed for tests).
  static BlendshapeValues coefficients(const Measures& now, const Measures& neutral);

 private:
  int needed_;
  std::vector<Measures> collected_;
  Measures neutral_{};
  bool ready_ = false;
};

}  // namespace ft

// ft::EyeClosureMeter - each eye's closure measured on the frame's own lid
// landmarks, against the user's own open eye; and ft::BlinkEvents, the
// closures as events (closed now, count, start and length of the last one).
//
// Represents: per eye, the lid ratio r = mean lid-pair gap / corner distance
// (the eye aspect ratio; each gap measured across the eye, along the normal of
// the corner line, signed, so noise on a shut eye does not bias it open) of
// this frame's landmarks, and its neutral n, the
// user's open eye: the neutral_quantile of that eye's ratios over the last
// neutral_window tracked frames, at least other_eye_floor of the other eye's
// (so a still face with one eye shut still reads a wink) and at least
// min_neutral (so a face seen only shut does not read open). The closure is
//   c = gain * (1 - r / n),  clamped to [-1, 1]
// (0 = the user's neutral opening, 1 = shut, < 0 wider than neutral). gain is
// the landmark source's: 1 for landmarks whose lids meet on a shut eye
// (annotations, landmarks pushed by the caller); our landmark model's lids stay apart on a
// shut eye (r / n about 1/3), so its frames use a larger one (the tracker
// sets it, bench/eyes/blinks_cv.txt). No
// filtering over frames: the closure follows the lids on the frame they move.
// Its standard deviation propagates the landmarks' noise (sigma per point, in
// pixels) through r. A lowered gaze or a squint narrows the gap by about half;
// a blink by 0.7 or more on our landmarks: the event threshold closed_at sits
// between (chosen on folds of the ZJU clips, bench/eyes/blinks_cv.txt).
// Requires: 68 points in iBUG order (NaN = missing; an eye with a missing
// point is not measured and keeps the caller's value).
// Promises: finite outputs; the neutral never below min_neutral.
// Thread safety: none; the kernel's thread drives it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace ft {

struct EyeClosureConfig {
  int neutral_window = 150;          // tracked frames kept per eye (5 s at 30 fps)
  double neutral_quantile = 0.75;    // of the kept ratios: the open eye (blinks are < 25 % of the frames)
  double other_eye_floor = 0.7;      // an eye's neutral is at least this share of the other eye's
  double min_neutral = 0.16;         // lid ratio: the 5th percentile of the 4024 annotated eyes of the 300-W training faces
  double closed_at = 0.6;            // closure at or above it: the eye is closed (FT_EYE_CLOSED_AT)
  double gain = 1.0;                 // closure per unit of 1 - r / n (the landmark source's, see above)
  // The std propagates each landmark's noise as if independent; a landmark
  // model's lid errors are mostly shared by the lid pair (the eye shifts as a
  // whole) and cancel in the gap: its source scales the std (the tracker sets
  // both from the clips, bench/eyes/blinks_cv.txt).
  double std_scale = 1.0;
};

struct EyeReading {
  bool measured = false;  // false: a lid point was missing, nothing measured
  double ratio = 0;       // this frame's lid ratio r
  double neutral = 0;     // the open-eye ratio n it is measured against
  double closure = 0;     // gain * (1 - r / n), clamped to [-1, 1]
  double closure_std = 0;
};

class EyeClosureMeter {
 public:
  explicit EyeClosureMeter(const EyeClosureConfig& config = {}) : config_(config) {}
  // points: 68 x (x, y) pixels; sigma_px: each landmark's noise (one std, pixels).
  // Index 0 is the subject's left eye (iBUG 42-47), 1 the right (36-41).
  std::array<EyeReading, 2> measure(const std::array<std::array<float, 2>, 68>& points,
                                    const std::array<double, 68>& sigma_px);
  void reset();
  void set_source(double gain, double std_scale) {
    config_.gain = gain;
    config_.std_scale = std_scale;
  }
  const EyeClosureConfig& config() const { return config_; }

 private:
  double own_neutral(int eye) const;

  EyeClosureConfig config_;
  std::array<std::vector<double>, 2> window_;  // ring buffers of ratios
  std::array<std::size_t, 2> next_{{0, 0}};
  mutable std::vector<double> scratch_;
};

// Per eye: a closure is a run of frames with the eye closed (closure >=
// closed_at). Counted when it ends (the eye reads open again); a tracking loss
// ends it uncounted (nobody saw it end). Times are the frames' timestamps.
struct EyeEvents {
  bool closed_now = false;
  uint32_t count = 0;          // closures completed since the start (or reset)
  int64_t last_start_us = 0;   // the current or last closure's first frame; 0 = none yet
  double last_ms = 0;          // its length so far (while closed) or its length
};

class BlinkEvents {
 public:
  // closed[e]: eye e reads closed on this frame (only when measured and tracking).
  void update(const std::array<bool, 2>& closed, int64_t timestamp_us);
  // No face this frame: a closure in progress ends without being counted.
  void lost();
  void reset() { eyes_ = {}; }
  const std::array<EyeEvents, 2>& eyes() const { return eyes_; }

 private:
  std::array<EyeEvents, 2> eyes_{};
};

}  // namespace ft

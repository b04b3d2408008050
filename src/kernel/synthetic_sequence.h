// ft::SyntheticSequence - landmark sequences with known truth, rendered through
// the kernel's own face model, for the kernel's tests and benchmarks.
//
// Represents: a list of frames, each with the true state (pose, shape, AUs)
// and the 68 projected landmarks plus Gaussian pixel noise (a uniform sigma or
// one per landmark). Scenarios:
//   "sweep":  2 s still, then one period each of yaw +-35, pitch +-25, roll +-35
//             degrees (6 s each), with random AU trajectories (blinks, winks,
//             mouth, brows) and a slow translation drift
//   "static": a still head at yaw 10, pitch -5, roll 3 for 10 s, neutral face
//   "step":   still for 4 s, then yaw jumps by +20 degrees and stays 4 s
//   "ramp":   still at yaw -36 for 2 s, then a constant-rate turn at 60 deg/s
//             to +36 (1.2 s), held there to 6 s, neutral face (the lag of a
//             motion model on a steady turn, which a step does not show)
//   "lids":   a still head (yaw 5, pitch -5) for 12 s: both eyes shut 1 s from
//             2 s, the left eye 0.6 s from 4 s, the right 0.6 s from 5.6 s, both
//             lids half lowered (0.55) for 1.3 s from 7.2 s, and from 9.5 s for
//             1.2 s the closure units at 0.9 with the upper lid raiser that keeps
//             the lids open (net closure 0); each with 0.1 s ramps
// The person's shape (14 SUs ~ N(0, 0.3^2), face proportions ~ N(1, 0.03^2)) is
// drawn from the seed. The face is ~200 px wide at 640x480 (focal = width).
// The jaw points come from the model's fixed contour blend, which is kinder
// than real silhouettes: real-face figures come from the 300-W evaluation.
// Thread safety: pure functions of their arguments.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "face3d/face_basis.h"
#include "kernel/face_kernel.h"

namespace ft {

struct SyntheticSpec {
  std::string scenario = "sweep";
  int width = 640, height = 480;
  double fps = 30;
  double noise_px = 1.5;                       // used when noise_per_landmark is empty
  std::vector<double> noise_per_landmark_px;   // 68 sigmas in pixels
  // 68 sigmas in inter-ocular distances (outer eye corners, measured on each
  // frame's true projection), e.g. the landmark model's measured residuals.
  std::vector<double> noise_per_landmark_iod;
  uint32_t seed = 1;
  double interpupillary_mm = 63;
};

struct SyntheticFrame {
  KernelInput input;
  Eigen::Vector3d rotation_deg, translation_mm;
  Eigen::VectorXd shape, animation;  // s (with c_y, c_z appended), a (FaceBasis order)
  std::array<double, kAuCount> au{};  // the truth, indexed by the kAu* constants (kernel/animation_units.h)
};

// Throws ft::Error(Status::kInvalidArgument) for an unknown scenario or bad sizes.
std::vector<SyntheticFrame> make_synthetic_sequence(const FaceBasis& basis, const SyntheticSpec& spec);

}  // namespace ft

// Figures of merit of the kernel on a synthetic sequence (docs/kernel.md):
// pose MAE per axis, AU MAE, static jitter, step delay, convergence.
// Represents: one run of a FaceKernel over a SyntheticSequence.
// Thread safety: pure functions.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "kernel/face_kernel.h"
#include "kernel/synthetic_sequence.h"

namespace ft {

struct KernelRun {
  std::vector<KernelResult> results;  // one per frame
  int lost_frames = 0;
  int registered_at_frame = 0;  // FaceKernel::registered_at_frame() after the run
};

KernelRun run_kernel(FaceKernel& kernel, const std::vector<SyntheticFrame>& frames);

struct KernelFigures {
  Eigen::Vector3d pose_mae_deg = Eigen::Vector3d::Zero();  // yaw, pitch, roll, over frames >= first
  double au_mae = 0;               // mean over the measured AUs and frames
  Eigen::Vector3d static_std_deg = Eigen::Vector3d::Zero();  // std over the second half
  int frames_to_pose_2deg = -1;    // first frame after which every frame is within 2 deg of the end value... (static only)
  double step_delay_ms = -1;       // time to 90 % of the step (step only)
  // A constant-rate yaw turn (ramp only): the estimate's delay behind the
  // truth, mean(truth - estimate) / rate over the turn's second half, and how
  // far it runs past the end of the turn after the head stops (>= 0).
  double ramp_lag_ms = -1;
  double ramp_overshoot_deg = -1;
  int lost_frames = 0;
  int registered_at_frame = 0;     // tracked frame on which the shape froze (0 = never)
};

// `first`: frames before it are left out of the MAE (registration warm-up).
KernelFigures evaluate_run(const KernelRun& run, const std::vector<SyntheticFrame>& frames, int first, double fps);

}  // namespace ft

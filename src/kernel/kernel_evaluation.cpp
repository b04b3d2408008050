#include "kernel/kernel_evaluation.h"

#include <algorithm>
#include <cmath>

namespace ft {

namespace {

// The yaw turn of a "ramp" sequence: the frames [first, last] on which the
// truth moves, when it moves by the same amount on each (less than 5 deg: a
// step is not a turn); false otherwise.
bool constant_rate_turn(const std::vector<SyntheticFrame>& frames, int& first, int& last, double& per_frame) {
  first = last = -1;
  for (int k = 1; k < static_cast<int>(frames.size()); ++k) {
    const double d = frames[static_cast<size_t>(k)].rotation_deg[0] - frames[static_cast<size_t>(k - 1)].rotation_deg[0];
    if (std::abs(d) < 1e-9) continue;
    if (first < 0) {
      first = k;
      per_frame = d;
    }
    last = k;
  }
  if (first < 0 || last - first < 4 || std::abs(per_frame) >= 5.0) return false;
  // The last moving frame may be a partial one (the turn ends between frames).
  for (int k = first + 1; k < last; ++k) {
    const double d = frames[static_cast<size_t>(k)].rotation_deg[0] - frames[static_cast<size_t>(k - 1)].rotation_deg[0];
    if (std::abs(d - per_frame) > 1e-6 * std::abs(per_frame)) return false;
  }
  return true;
}

void measure_ramp(const KernelRun& run, const std::vector<SyntheticFrame>& frames, double fps, KernelFigures& fig) {
  int first = -1, last = -1;
  double per_frame = 0;
  if (!constant_rate_turn(frames, first, last, per_frame)) return;
  double lag = 0;
  int count = 0;
  for (int k = (first + last) / 2; k < last; ++k) {
    const KernelResult& r = run.results[static_cast<size_t>(k)];
    if (!r.tracking) continue;
    lag += frames[static_cast<size_t>(k)].rotation_deg[0] - r.rotation_deg[0];
    ++count;
  }
  if (count == 0) return;
  fig.ramp_lag_ms = 1000.0 * lag / count / (per_frame * fps);
  const double end = frames[static_cast<size_t>(last)].rotation_deg[0];
  const double sign = per_frame > 0 ? 1.0 : -1.0;
  fig.ramp_overshoot_deg = 0;
  for (size_t k = static_cast<size_t>(last); k < frames.size(); ++k)
    if (run.results[k].tracking) fig.ramp_overshoot_deg = std::max(fig.ramp_overshoot_deg, sign * (run.results[k].rotation_deg[0] - end));
}

}  // namespace

KernelRun run_kernel(FaceKernel& kernel, const std::vector<SyntheticFrame>& frames) {
  KernelRun run;
  for (const auto& f : frames) {
    run.results.push_back(kernel.process(f.input));
    if (!run.results.back().tracking) ++run.lost_frames;
  }
  run.registered_at_frame = kernel.registered_at_frame();
  return run;
}

KernelFigures evaluate_run(const KernelRun& run, const std::vector<SyntheticFrame>& frames, int first, double fps) {
  KernelFigures fig;
  fig.lost_frames = run.lost_frames;
  fig.registered_at_frame = run.registered_at_frame;
  const int n = static_cast<int>(frames.size());
  int counted = 0, au_counted = 0;
  for (int k = first; k < n; ++k) {
    const KernelResult& r = run.results[static_cast<size_t>(k)];
    if (!r.tracking) continue;
    fig.pose_mae_deg += (r.rotation_deg - frames[static_cast<size_t>(k)].rotation_deg).cwiseAbs();
    ++counted;
    for (int au = 0; au < kAuCount; ++au) {
      if (au == kAuLidTightener) continue;  // not measured (see FaceKernel)
      fig.au_mae += std::abs(r.au[static_cast<size_t>(au)] - frames[static_cast<size_t>(k)].au[static_cast<size_t>(au)]);
      ++au_counted;
    }
  }
  if (counted > 0) fig.pose_mae_deg /= counted;
  if (au_counted > 0) fig.au_mae /= au_counted;

  // Jitter: std of the estimate over the second half (the head is still there in "static").
  Eigen::Vector3d mean = Eigen::Vector3d::Zero(), sq = Eigen::Vector3d::Zero();
  int m = 0;
  for (int k = n / 2; k < n; ++k) {
    const KernelResult& r = run.results[static_cast<size_t>(k)];
    if (!r.tracking) continue;
    mean += r.rotation_deg;
    sq += r.rotation_deg.cwiseProduct(r.rotation_deg);
    ++m;
  }
  if (m > 1) {
    mean /= m;
    fig.static_std_deg = (sq / m - mean.cwiseProduct(mean)).cwiseMax(0.0).cwiseSqrt() * std::sqrt(m / (m - 1.0));
  }
  // Convergence: the first frame from which the pose stays within 2 deg of the
  // end value (the mean of the last 30 frames, so that jitter is not counted).
  auto end_value = [&](int axis) {
    double sum = 0;
    int count = 0;
    for (int k = std::max(0, n - 30); k < n; ++k) {
      const KernelResult& r = run.results[static_cast<size_t>(k)];
      if (r.tracking) {
        sum += r.rotation_deg[axis];
        ++count;
      }
    }
    return count > 0 ? sum / count : 0.0;
  };
  if (n > 0 && run.results.back().tracking) {
    const Eigen::Vector3d end(end_value(0), end_value(1), end_value(2));
    for (int k = n - 1; k >= 0; --k) {
      const KernelResult& r = run.results[static_cast<size_t>(k)];
      if (!r.tracking || (r.rotation_deg - end).cwiseAbs().maxCoeff() > 2.0) break;
      fig.frames_to_pose_2deg = k + 1;  // 1-based count of frames needed
    }
  }
  // Step delay: the truth jumps once in yaw; time until the estimate covers 90 %
  // of the step it finally settles to (so a bias is not counted as delay).
  for (int k = 1; k < n; ++k) {
    const double before = frames[static_cast<size_t>(k - 1)].rotation_deg[0];
    const double after = frames[static_cast<size_t>(k)].rotation_deg[0];
    if (std::abs(after - before) < 5.0) continue;
    const double start = run.results[static_cast<size_t>(k - 1)].rotation_deg[0];
    const double settled = end_value(0) - start;
    if (std::abs(settled) < 1e-9) break;
    for (int j = k; j < n; ++j) {
      if ((run.results[static_cast<size_t>(j)].rotation_deg[0] - start) / settled >= 0.9) {
        fig.step_delay_ms = 1000.0 * (j - k + 1) / fps;
        break;
      }
    }
    break;
  }
  measure_ramp(run, frames, fps, fig);
  return fig;
}

}  // namespace ft

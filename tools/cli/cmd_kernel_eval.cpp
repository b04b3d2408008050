// `facetrack kernel-eval`: prints the kernel's verification figures
// (docs/kernel.md): synthetic pose/AU error, jitter, step delay, convergence
// for both motion models, and the paper's Table 3 metric on annotated faces.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <dirent.h>
#include <fstream>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "capi/kernel_map.h"
#include "cli/command.h"
#include "cli/kernel_config_args.h"
#include "common/error.h"
#include "common/model_locator.h"
#include "kernel/kernel_evaluation.h"
#include "landmarks/sdm_model.h"

namespace {

ft::KernelConfig filter_config(const ft::KernelConfig& base, int motion, double noise) {
  ft::KernelConfig config = base;
  config.motion_model = ft::core_motion_model(motion);
  config.fixed_sigma_px = noise;  // the kernel is told the synthetic noise level
  return config;
}


ft::KernelFigures run_one(const ft::FaceBasis& basis, const ft::SyntheticSpec& spec, const ft::KernelConfig& config) {
  auto frames = ft::make_synthetic_sequence(basis, spec);
  ft::FaceKernel kernel(basis, config);
  return ft::evaluate_run(ft::run_kernel(kernel, frames), frames, 10, spec.fps);
}

// Per-seed rows for every scenario, noise and motion model; with several seeds
// also the mean and the worst seed of each figure, and the targets
// checked against the worst seed.
void synthetic_report(const ft::FaceBasis& basis, uint32_t first_seed, uint32_t last_seed, const ft::KernelConfig& base,
                      const std::vector<double>& residual_iod, const std::vector<int>& motions) {
  std::printf("filter: %s updates, manoeuvre gate %g (0 = off), process noise %g deg/sqrt(s), %g mm/sqrt(s), "
              "AU %g/sqrt(s)\n", base.alternating_updates ? "alternating block" : "joint", base.maneuver_gate_chi2,
              base.rotation_rate_deg, base.translation_rate_mm, base.animation_rate);
  std::printf("scenario noise_px motion seed  yaw_mae pitch_mae roll_mae au_mae  std_yaw std_pitch std_roll  "
              "conv_frames step_ms lost reg_frame ramp_ms overshoot\n");
  const std::vector<double> noises = residual_iod.empty() ? std::vector<double>{0.5, 1.5, 3.0}
                                                               : std::vector<double>{-1.0};
  struct Worst {
    Eigen::Vector3d mae = Eigen::Vector3d::Zero(), std = Eigen::Vector3d::Zero();
    int conv = 0, reg_first = 1000000, reg_last = 0;
  };
  Worst sweep_15, static_15, registration;
  // Means at 1.5 px (or the residual noise) per motion model, for the
  // constant-velocity model's claim: less lag for the same jitter.
  std::map<int, double> still_std, ramp_lag;
  for (const char* scenario : {"sweep", "static", "step", "ramp"})
    for (double noise : noises)
      for (int motion : motions) {
        ft::KernelFigures mean;
        mean.step_delay_ms = 0;
        mean.ramp_lag_ms = 0;
        mean.ramp_overshoot_deg = 0;
        Worst worst;
        const int seeds = static_cast<int>(last_seed - first_seed + 1);
        for (uint32_t seed = first_seed; seed <= last_seed; ++seed) {
          ft::SyntheticSpec spec;
          spec.scenario = scenario;
          spec.seed = seed;
          double sigma = noise;
          if (noise < 0) {  // per-landmark noise: the kernel gets the same sigmas, as the tracker does
            spec.noise_per_landmark_iod = residual_iod;
            sigma = 0;
          } else {
            spec.noise_px = noise;
          }
          ft::KernelConfig config = filter_config(base, motion, sigma);
          if (noise < 0)
            for (size_t i = 0; i < residual_iod.size(); ++i) config.landmark_sigma_iod[i] = residual_iod[i];
          ft::KernelFigures f = run_one(basis, spec, config);
          std::printf("%-8s %8s %-6s %4u %8.3f %9.3f %8.3f %6.3f %8.3f %9.3f %8.3f %12d %7.0f %4d %9d %7.1f %9.2f\n",
                      scenario, noise < 0 ? "resid" : ft::format("%.1f", noise).c_str(), motion ? "cv" : "zero", seed,
                      f.pose_mae_deg[0], f.pose_mae_deg[1], f.pose_mae_deg[2], f.au_mae, f.static_std_deg[0],
                      f.static_std_deg[1], f.static_std_deg[2], f.frames_to_pose_2deg, f.step_delay_ms, f.lost_frames,
                      f.registered_at_frame, f.ramp_lag_ms, f.ramp_overshoot_deg);
          mean.pose_mae_deg += f.pose_mae_deg / seeds;
          mean.static_std_deg += f.static_std_deg / seeds;
          mean.au_mae += f.au_mae / seeds;
          mean.step_delay_ms += f.step_delay_ms / seeds;
          mean.ramp_lag_ms += f.ramp_lag_ms / seeds;
          mean.ramp_overshoot_deg = std::max(mean.ramp_overshoot_deg, f.ramp_overshoot_deg);
          mean.lost_frames += f.lost_frames;
          worst.mae = worst.mae.cwiseMax(f.pose_mae_deg);
          worst.std = worst.std.cwiseMax(f.static_std_deg);
          // A run that never settles counts as the whole sequence.
          worst.conv = std::max(worst.conv, f.frames_to_pose_2deg < 0 ? 100000 : f.frames_to_pose_2deg);
          // Never registered counts as later than any frame.
          worst.reg_first = std::min(worst.reg_first, f.registered_at_frame > 0 ? f.registered_at_frame : 1000000);
          worst.reg_last = std::max(worst.reg_last, f.registered_at_frame > 0 ? f.registered_at_frame : 1000000);
        }
        if (seeds > 1) {
          const char* motion_name = motion ? "cv" : "zero";
          // (the overshoot column of the mean row is the worst seed's)
          std::printf("%-8s %8s %-6s mean %8.3f %9.3f %8.3f %6.3f %8.3f %9.3f %8.3f %12s %7.0f %4d %9s %7.1f %9.2f\n",
                      scenario, noise < 0 ? "resid" : ft::format("%.1f", noise).c_str(), motion_name,
                      mean.pose_mae_deg[0], mean.pose_mae_deg[1], mean.pose_mae_deg[2], mean.au_mae,
                      mean.static_std_deg[0], mean.static_std_deg[1], mean.static_std_deg[2], "", mean.step_delay_ms,
                      mean.lost_frames, "", mean.ramp_lag_ms, mean.ramp_overshoot_deg);
          const bool settles = std::string(scenario) == "static";  // the other scenarios keep moving
          std::printf("%-8s %8s %-6s max  %8.3f %9.3f %8.3f %6s %8.3f %9.3f %8.3f %12s\n", scenario,
                      noise < 0 ? "resid" : ft::format("%.1f", noise).c_str(), motion_name, worst.mae[0], worst.mae[1],
                      worst.mae[2], "", worst.std[0], worst.std[1], worst.std[2],
                      settles ? ft::format("%d", worst.conv).c_str() : "-");
        }
        if (noise == 1.5 || noise < 0) {
          if (std::string(scenario) == "static") still_std[motion] = mean.static_std_deg.maxCoeff();
          if (std::string(scenario) == "ramp") ramp_lag[motion] = mean.ramp_lag_ms;
        }
        if (motion == FT_MOTION_ZERO_ORDER && (noise == 1.5 || noise < 0)) {
          if (std::string(scenario) == "sweep") sweep_15 = worst;
          if (std::string(scenario) == "static") static_15 = worst;
          registration.reg_first = std::min(registration.reg_first, worst.reg_first);
          registration.reg_last = std::max(registration.reg_last, worst.reg_last);
        }
      }
  auto verdict = [](bool ok) { return ok ? "met" : "MISSED"; };
  if (still_std.size() == 2) {
    // "Less lag for the same jitter": the constant-velocity model's mean
    // static std at most 10 % above the zero-order one's, and its mean delay
    // on the 60 deg/s turn under half of the zero-order one's, in size (a
    // negative delay is a pose bias, not a lead).
    const int zo = FT_MOTION_ZERO_ORDER, cv = FT_MOTION_CONSTANT_VELOCITY;
    std::printf("constant velocity vs zero-order (mean of seeds %u-%u): static std (worst axis) %.3f vs %.3f deg, "
                "ramp delay %.1f vs %.1f ms  %s\n", first_seed, last_seed, still_std[cv], still_std[zo], ramp_lag[cv],
                ramp_lag[zo], verdict(still_std[cv] <= 1.1 * still_std[zo] && ramp_lag[zo] > 0 &&
                              std::abs(ramp_lag[cv]) < 0.5 * ramp_lag[zo]));
  }
  if (sweep_15.mae.isZero()) return;  // the zero-order model was not run
  std::printf("targets (%s, zero-order, worst of seeds %u-%u):\n", residual_iod.empty() ? "1.5 px" : "residual noise",
              first_seed, last_seed);
  std::printf("  sweep MAE <= 1.0 deg per axis: %.3f %.3f %.3f  %s\n", sweep_15.mae[0], sweep_15.mae[1], sweep_15.mae[2],
              verdict(sweep_15.mae.maxCoeff() <= 1.0));
  std::printf("  static std <= 0.1 deg: %.3f %.3f %.3f  %s\n", static_15.std[0], static_15.std[1], static_15.std[2],
              verdict(static_15.std.maxCoeff() <= 0.1));
  std::printf("  cold start within 2 deg in <= 10 frames (static): %d  %s\n", static_15.conv,
              verdict(static_15.conv <= 10));
  std::printf("  shape registered (converged) in <= 60 frames, every scenario: frames %d-%d  %s\n",
              registration.reg_first, registration.reg_last, verdict(registration.reg_last <= 60));
}

// The jitter/lag trade-off of both motion models over their process noise,
// with the manoeuvre gate as configured: the zero-order model's rotation and
// translation rates scaled by each factor; the constant-velocity model's
// accelerations scaled by each factor (its pose random walk kept at the
// default), over a wider range because without the gate only a large
// acceleration noise lets it learn a turn's rate. Jitter = static std
// (1.5 px), lag = 20 deg step delay, the delay on a 60 deg/s turn (ramp; with
// its overshoot when the head stops) and the sweep MAE (a moving head), mean
// and worst over the seeds.
void tradeoff_report(const ft::FaceBasis& basis, uint32_t first_seed, uint32_t last_seed, const ft::KernelConfig& base,
                     const std::vector<int>& motions) {
  std::printf("tradeoff: 1.5 px, seeds %u-%u, manoeuvre gate %g; noise = factor x the model's default "
              "(zero: rotation rate %g deg/sqrt(s); cv: rotation acceleration %g deg/s/sqrt(s), pose noise kept)\n",
              first_seed, last_seed, base.maneuver_gate_chi2, base.rotation_rate_deg, base.rotation_accel_deg);
  std::printf("motion factor rot_noise  static_std_mean static_std_max  step_ms_mean step_ms_max  ramp_ms_mean "
              "ramp_ms_max overshoot_max  sweep_mae_max\n");
  const int seeds = static_cast<int>(last_seed - first_seed + 1);
  for (int motion : motions)
    for (double factor : motion == FT_MOTION_ZERO_ORDER ? std::vector<double>{0.25, 0.5, 1, 2, 4, 8, 32, 128}
                                                        : std::vector<double>{0.25, 1, 4, 16, 64, 256, 1024, 4096}) {
      ft::KernelConfig config = filter_config(base, motion, 1.5);
      if (motion == FT_MOTION_ZERO_ORDER) {
        config.rotation_rate_deg *= factor;
        config.translation_rate_mm *= factor;
      } else {
        config.rotation_accel_deg *= factor;
        config.translation_accel_mm *= factor;
      }
      double std_mean = 0, std_max = 0, step_mean = 0, step_max = 0, ramp_mean = 0, ramp_max = 0, overshoot_max = 0,
             sweep_max = 0;
      for (uint32_t seed = first_seed; seed <= last_seed; ++seed) {
        ft::SyntheticSpec spec;
        spec.seed = seed;
        spec.scenario = "static";
        const double jitter = run_one(basis, spec, config).static_std_deg.maxCoeff();
        spec.scenario = "step";
        const double step = run_one(basis, spec, config).step_delay_ms;
        spec.scenario = "ramp";
        const ft::KernelFigures ramp = run_one(basis, spec, config);
        spec.scenario = "sweep";
        const double sweep = run_one(basis, spec, config).pose_mae_deg.maxCoeff();
        std_mean += jitter / seeds;
        std_max = std::max(std_max, jitter);
        step_mean += step / seeds;
        step_max = std::max(step_max, step < 0 ? 1e9 : step);
        ramp_mean += ramp.ramp_lag_ms / seeds;
        ramp_max = std::max(ramp_max, ramp.ramp_lag_ms);
        overshoot_max = std::max(overshoot_max, ramp.ramp_overshoot_deg);
        sweep_max = std::max(sweep_max, sweep);
      }
      std::printf("%-6s %7.2f %9.4f %15.3f %14.3f %13.0f %11.0f %13.1f %11.1f %13.2f %14.3f\n", motion ? "cv" : "zero",
                  factor, motion ? config.rotation_accel_deg : config.rotation_rate_deg, std_mean, std_max, step_mean,
                  step_max, ramp_mean, ramp_max, overshoot_max, sweep_max);
    }
}

bool read_pts(const std::string& path, std::array<std::array<float, 2>, 68>& pts) {
  std::ifstream in(path);
  std::string word;
  while (in >> word && word != "{") {
  }
  for (auto& p : pts) {
    if (!(in >> p[0] >> p[1])) return false;
    p[0] -= 1.0f;  // 300-W is 1-based
    p[1] -= 1.0f;
  }
  return true;
}

double dist(const std::array<std::array<float, 2>, 68>& p, int a, int b) {
  return std::hypot(static_cast<double>(p[static_cast<size_t>(a)][0] - p[static_cast<size_t>(b)][0]),
                    static_cast<double>(p[static_cast<size_t>(a)][1] - p[static_cast<size_t>(b)][1]));
}

// Eyelid (mean over both eyes and both lid pairs), mouth width, mouth height.
std::array<double, 3> measures(const std::array<std::array<float, 2>, 68>& p) {
  const ft::MeasureLandmarks m;
  double eyelid = 0;
  for (const auto& pairs : {m.left_eye_pairs, m.right_eye_pairs})
    for (const auto& pr : pairs) eyelid += 0.25 * dist(p, pr[0], pr[1]);
  return {eyelid, dist(p, m.mouth_corners[0], m.mouth_corners[1]), dist(p, m.inner_lip_middle[0], m.inner_lip_middle[1])};
}

// Signed mouth-width error and each corner's error along the annotated mouth
// line (positive = fitted corner outward), by fitted yaw: shows whether the
// corner on the side turning away (iBUG 54 for yaw > 0) is where it misses.
struct YawBins {
  static constexpr double kEdges[] = {-1e9, -30, -20, -10, 0, 10, 20, 30, 1e9};
  static constexpr int kCount = 8;
  std::array<double, kCount> n{}, width{}, far{}, near{};

  void add(double yaw, const std::array<std::array<float, 2>, 68>& gt, const std::array<std::array<float, 2>, 68>& fit,
           double width_error) {
    int k = 0;
    while (k + 1 < kCount && yaw >= kEdges[k + 1]) ++k;
    const Eigen::Vector2d g48(gt[48][0], gt[48][1]), g54(gt[54][0], gt[54][1]);
    const Eigen::Vector2d out = (g54 - g48).normalized();  // outward at 54
    const double o54 = (Eigen::Vector2d(fit[54][0], fit[54][1]) - g54).dot(out);
    const double o48 = -(Eigen::Vector2d(fit[48][0], fit[48][1]) - g48).dot(out);
    const size_t i = static_cast<size_t>(k);
    n[i] += 1;
    width[i] += width_error;
    far[i] += yaw > 0 ? o54 : o48;
    near[i] += yaw > 0 ? o48 : o54;
  }
  void print() const {
    std::printf("yaw_bin_deg faces signed_width_px far_corner_out_px near_corner_out_px\n");
    for (size_t i = 0; i < kCount; ++i) {
      if (n[i] == 0) continue;
      std::printf("[%4.0f,%4.0f) %5.0f %15.2f %17.2f %18.2f\n", std::max(-90.0, kEdges[i]), std::min(90.0, kEdges[i + 1]), n[i],
                  width[i] / n[i], far[i] / n[i], near[i] / n[i]);
    }
  }
};

void faces_report(const ft::FaceBasis& basis, const std::string& dir, const std::string& pose_csv, const ft::KernelConfig& base,
                  double sigma_px, int every, int offset) {
  DIR* d = opendir(dir.c_str());
  if (d == nullptr) throw ft::Error(ft::Status::kIo, "cannot open " + dir);
  std::vector<std::string> names;
  while (dirent* e = readdir(d)) {
    std::string n = e->d_name;
    if (n.size() > 4 && n.substr(n.size() - 4) == ".pts") names.push_back(n.substr(0, n.size() - 4));
  }
  closedir(d);
  std::sort(names.begin(), names.end());
  // --every K --offset J: the faces whose index in name order is J mod K, so
  // a setting can be chosen on one part of a set and checked on the rest.
  std::vector<std::string> picked;
  for (size_t i = 0; i < names.size(); ++i)
    if (static_cast<int>(i % static_cast<size_t>(every)) == offset) picked.push_back(names[i]);
  names.swap(picked);
  std::FILE* poses = pose_csv.empty() ? nullptr : std::fopen(pose_csv.c_str(), "w");
  if (poses)  // err = fit - truth; the eye closures as ft_state.au reports them
    std::fprintf(poses, "face,yaw,pitch,roll,rms_px,eyelid_err_px,mouth_w_err_px,mouth_h_err_px,c48_dx,c48_dy,c54_dx,c54_dy,"
                        "left_eye_closed,right_eye_closed\n");
  std::array<double, 3> sum{};
  int count = 0;
  YawBins bins;
  for (const auto& name : names) {
    std::array<std::array<float, 2>, 68> gt{};
    if (!read_pts(dir + "/" + name + ".pts", gt)) continue;
    cv::Mat img = cv::imread(dir + "/" + name + ".jpg", cv::IMREAD_GRAYSCALE);
    if (img.empty()) continue;
    ft::KernelConfig config = base;
    // Annotations are landmarks of unknown origin: the noise ft_push_landmarks
    // assumes for them, unless --sigma-px fixes it.
    config.landmark_sigma_iod = config.unknown_origin_sigma_iod();
    config.fixed_sigma_px = sigma_px;
    config.registration_frames = 30;
    ft::FaceKernel kernel(basis, config);
    ft::KernelInput in;
    in.points = gt;
    in.image_width = img.cols;
    in.image_height = img.rows;
    ft::KernelResult r;
    for (int k = 0; k < 40; ++k) {  // a still "sequence" of the one face
      in.timestamp_us = 1000000 + 33333LL * k;
      r = kernel.process(in);
    }
    if (!r.tracking) continue;
    std::array<std::array<float, 2>, 68> fit{};
    for (int i = 0; i < 68; ++i)
      fit[static_cast<size_t>(i)] = {static_cast<float>(r.projected_landmarks(0, i)), static_cast<float>(r.projected_landmarks(1, i))};
    auto a = measures(gt), b = measures(fit);
    for (int k = 0; k < 3; ++k) sum[static_cast<size_t>(k)] += std::abs(a[static_cast<size_t>(k)] - b[static_cast<size_t>(k)]);
    ++count;
    bins.add(r.rotation_deg[0], gt, fit, b[1] - a[1]);
    if (poses)
      std::fprintf(poses, "%s,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.3f,%.3f\n", name.c_str(), r.rotation_deg[0],
                   r.rotation_deg[1], r.rotation_deg[2], r.rms_residual_px, b[0] - a[0], b[1] - a[1], b[2] - a[2],
                   fit[48][0] - gt[48][0], fit[48][1] - gt[48][1], fit[54][0] - gt[54][0], fit[54][1] - gt[54][1],
                   r.au[FT_AU_LEFT_EYE_CLOSED], r.au[FT_AU_RIGHT_EYE_CLOSED]);
  }
  if (poses) std::fclose(poses);
  std::printf("table3 faces=%d (of %zu) eyelid_mae_px=%.3f mouth_width_mae_px=%.3f mouth_height_mae_px=%.3f\n", count,
              names.size(), sum[0] / std::max(1, count), sum[1] / std::max(1, count), sum[2] / std::max(1, count));
  bins.print();
}

// "A" or "A-B" -> [A, B].
std::pair<uint32_t, uint32_t> parse_seeds(const std::string& text) {
  const size_t dash = text.find('-');
  const long a = std::strtol(text.c_str(), nullptr, 10);
  const long b = dash == std::string::npos ? a : std::strtol(text.c_str() + dash + 1, nullptr, 10);
  if (a < 0 || b < a || b - a > 1000) throw ft::cli::UsageError("--seeds wants N or A-B with A <= B");
  return {static_cast<uint32_t>(a), static_cast<uint32_t>(b)};
}

int run_eval(int argc, char** argv) {
  ft::cli::Args args(argc, argv, {"--faces", "--poses", "--every", "--offset", "--seed", "--seeds", "--residual-noise", "--sigma-px", "--update", "--gate",
                                      "--motion", "--config"},
                     {"--paper-filter", "--tradeoff"});
  if (args.has("--help")) {
    std::printf("usage: facetrack kernel-eval [--seed N | --seeds A-B] [FILTER]\n"
                "                             [--residual-noise LANDMARK_MODEL.ftlm]  (noise = its measured residuals)\n"
                "       facetrack kernel-eval --tradeoff [--seeds A-B] [FILTER]  (jitter/lag over the process noise)\n"
                "       facetrack kernel-eval --faces DIR_WITH_PTS [--poses POSES.csv] [--sigma-px S] [FILTER]\n"
                "                             [--every K --offset J]  (only the faces J, J+K, ... in name order)\n"
                "FILTER: [--paper-filter] (alternating updates, no gate, the paper's process noise)\n"
                "        [--update joint|alternating] [--gate CHI2] (override one piece; gate 0 = off)\n"
                "        [--motion zero|cv|both] (synthetic and --tradeoff: which motion models; default both)\n"
                "        [--config KEY=VALUE,...] (KernelConfig settings by name, e.g. velocity_damping_s=0.5,\n"
                "         fade_rates=1, maneuver_rate_boost=0, rotation_accel_deg=0.05; bools as 0/1)\n");
    return 0;
  }
  ft::KernelConfig base = args.has("--paper-filter") ? ft::KernelConfig::paper_filter() : ft::KernelConfig{};
  if (args.has("--update")) {
    const std::string update = args.get("--update");
    if (update != "joint" && update != "alternating") throw ft::cli::UsageError("--update wants joint or alternating");
    base.alternating_updates = update == "alternating";
  }
  if (args.has("--gate")) base.maneuver_gate_chi2 = args.get_double("--gate", 0.0);
  if (args.has("--config")) ft::cli::apply_kernel_config(base, args.get("--config"));
  const std::string motion = args.get("--motion", "both");
  if (motion != "zero" && motion != "cv" && motion != "both") throw ft::cli::UsageError("--motion wants zero, cv or both");
  std::vector<int> motions;
  if (motion != "cv") motions.push_back(FT_MOTION_ZERO_ORDER);
  if (motion != "zero") motions.push_back(FT_MOTION_CONSTANT_VELOCITY);
  ft::FaceBasis basis(ft::load_candide3(ft::locate_model(nullptr, "candide3.wfm")));
  if (args.has("--faces")) {
    const int every = static_cast<int>(args.get_int("--every", 1)), offset = static_cast<int>(args.get_int("--offset", 0));
    if (every < 1 || offset < 0 || offset >= every) throw ft::cli::UsageError("--every K --offset J wants K >= 1, 0 <= J < K");
    faces_report(basis, args.get("--faces"), args.get("--poses"), base, args.get_double("--sigma-px", 0.0), every, offset);
    return 0;
  }
  auto seeds = parse_seeds(args.has("--seeds") ? args.get("--seeds") : ft::format("%d", args.get_int("--seed", 1)));
  std::vector<double> residual_iod;
  if (args.has("--residual-noise")) {
    // Noise drawn from the landmark model's measured per-landmark residuals.
    const ft::SdmModel model = ft::load_model(args.get("--residual-noise"));
    residual_iod.assign(model.residual_std_iod.begin(), model.residual_std_iod.end());
    std::printf("landmark noise: %s residuals, %.4f-%.4f IOD (mean %.4f)\n", args.get("--residual-noise").c_str(),
                *std::min_element(residual_iod.begin(), residual_iod.end()),
                *std::max_element(residual_iod.begin(), residual_iod.end()),
                std::accumulate(residual_iod.begin(), residual_iod.end(), 0.0) / static_cast<double>(residual_iod.size()));
  }
  if (args.has("--tradeoff")) {
    tradeoff_report(basis, seeds.first, seeds.second, base, motions);
    return 0;
  }
  synthetic_report(basis, seeds.first, seeds.second, base, residual_iod, motions);
  return 0;
}

}  // namespace

FT_REGISTER_COMMAND("kernel-eval", "print the 3D kernel's verification figures (synthetic, or --faces 300-W dir)",
                    run_eval);

// `facetrack kernel-eval`: prints the kernel's verification figures
// (docs/kernel.md): synthetic pose/AU error, jitter, step delay, convergence
// for both motion models, and the paper's Table 3 metric on annotated faces.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <dirent.h>
#include <fstream>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "cli/command.h"
#include "common/error.h"
#include "common/model_locator.h"
#include "kernel/kernel_evaluation.h"

namespace {

void synthetic_report(const ft::FaceBasis& basis, uint32_t seed) {
  std::printf("scenario noise_px motion  yaw_mae pitch_mae roll_mae au_mae  std_yaw std_pitch std_roll  "
              "conv_frames step_ms lost\n");
  for (const char* scenario : {"sweep", "static", "step"})
    for (double noise : {0.5, 1.5, 3.0})
      for (int motion : {FT_MOTION_ZERO_ORDER, FT_MOTION_CONSTANT_VELOCITY}) {
        ft::SyntheticSpec spec;
        spec.scenario = scenario;
        spec.noise_px = noise;
        spec.seed = seed;
        auto frames = ft::make_synthetic_sequence(basis, spec);
        ft::KernelConfig config;
        config.motion_model = motion;
        config.fixed_sigma_px = noise;
        ft::FaceKernel kernel(basis, config);
        ft::KernelFigures f = ft::evaluate_run(ft::run_kernel(kernel, frames), frames, 10, spec.fps);
        std::printf("%-8s %8.1f %-6s %8.3f %9.3f %8.3f %6.3f %8.3f %9.3f %8.3f %12d %7.0f %4d\n", scenario, noise,
                    motion ? "cv" : "zero", f.pose_mae_deg[0], f.pose_mae_deg[1], f.pose_mae_deg[2], f.au_mae,
                    f.static_std_deg[0], f.static_std_deg[1], f.static_std_deg[2], f.frames_to_pose_2deg,
                    f.step_delay_ms, f.lost_frames);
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

void faces_report(const ft::FaceBasis& basis, const std::string& dir, const std::string& pose_csv) {
  DIR* d = opendir(dir.c_str());
  if (d == nullptr) throw ft::Error(FT_ERR_IO, "cannot open " + dir);
  std::vector<std::string> names;
  while (dirent* e = readdir(d)) {
    std::string n = e->d_name;
    if (n.size() > 4 && n.substr(n.size() - 4) == ".pts") names.push_back(n.substr(0, n.size() - 4));
  }
  closedir(d);
  std::sort(names.begin(), names.end());
  std::FILE* poses = pose_csv.empty() ? nullptr : std::fopen(pose_csv.c_str(), "w");
  if (poses) std::fprintf(poses, "face,yaw,pitch,roll,rms_px,eyelid_err_px,mouth_w_err_px,mouth_h_err_px\n");
  std::array<double, 3> sum{};
  int count = 0;
  for (const auto& name : names) {
    std::array<std::array<float, 2>, 68> gt{};
    if (!read_pts(dir + "/" + name + ".pts", gt)) continue;
    cv::Mat img = cv::imread(dir + "/" + name + ".jpg", cv::IMREAD_GRAYSCALE);
    if (img.empty()) continue;
    ft::KernelConfig config;
    config.fixed_sigma_px = 1.0;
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
    if (poses)
      std::fprintf(poses, "%s,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f\n", name.c_str(), r.rotation_deg[0], r.rotation_deg[1],
                   r.rotation_deg[2], r.rms_residual_px, std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2]));
  }
  if (poses) std::fclose(poses);
  std::printf("table3 faces=%d (of %zu) eyelid_mae_px=%.3f mouth_width_mae_px=%.3f mouth_height_mae_px=%.3f\n", count,
              names.size(), sum[0] / std::max(1, count), sum[1] / std::max(1, count), sum[2] / std::max(1, count));
}

int run_eval(int argc, char** argv) {
  ft::cli::Args args(argc, argv, {"--faces", "--poses", "--seed"});
  if (args.has("--help")) {
    std::printf("usage: facetrack kernel-eval [--seed N] [--faces DIR_WITH_PTS [--poses POSES.csv]]\n");
    return 0;
  }
  ft::FaceBasis basis(ft::load_candide3(ft::locate_model(nullptr, "candide3.wfm")));
  if (args.has("--faces"))
    faces_report(basis, args.get("--faces"), args.get("--poses"));
  else
    synthetic_report(basis, static_cast<uint32_t>(args.get_int("--seed", 1)));
  return 0;
}

}  // namespace

FT_REGISTER_COMMAND("kernel-eval", "print the 3D kernel's verification figures (synthetic, or --faces 300-W dir)",
                    run_eval);

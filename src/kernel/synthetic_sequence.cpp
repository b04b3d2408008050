#include "kernel/synthetic_sequence.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "common/error.h"
#include "kernel/projection.h"

namespace ft {

namespace {

constexpr double kDeg = M_PI / 180.0;

// The "ramp" scenario: yaw turns at a constant rate from -36 to +36 degrees.
constexpr double kRampStartS = 2.0, kRampRateDegS = 60.0, kRampEndDeg = 36.0;

struct Pose {
  Eigen::Vector3d ypr_deg, t_mm;
};

// One smooth AU pulse: 0 -> peak -> 0 over [start, start + length] seconds.
double pulse(double t, double start, double length, double peak) {
  if (t < start || t > start + length) return 0.0;
  return peak * std::pow(std::sin(M_PI * (t - start) / length), 2);
}

// A held AU: up over `ramp` seconds from `start`, held for `hold`, down again.
double plateau(double t, double start, double hold, double peak) {
  constexpr double ramp = 0.1;
  if (t < start || t > start + hold + 2 * ramp) return 0.0;
  if (t < start + ramp) return pulse(t, start, 2 * ramp, peak);
  if (t <= start + ramp + hold) return peak;
  return pulse(t - hold, start, 2 * ramp, peak);
}

// The "lids" scenario, in seconds: what the head mouse must and must not take
// for a closed eye.
struct LidEvent {
  double start, hold, left, right;  // closure units of the subject's left and right eye
  bool raiser_keeps_lids_open;      // with the upper lid raiser that restores the lid gap
};
constexpr LidEvent kLidEvents[] = {
    {2.0, 1.0, 1.0, 1.0, false},    // both eyes shut for 1 s (a long blink)
    {4.0, 0.6, 1.0, 0.0, false},    // left eye shut 0.6 s (a wink)
    {5.6, 0.6, 0.0, 1.0, false},    // right eye shut 0.6 s
    {7.2, 1.3, 0.55, 0.55, false},  // both lids lowered about half way (drowsy, looking down)
    {9.5, 1.2, 0.9, 0.9, true},     // closure units at 0.9, the lids kept open
};

Pose scenario_pose(const std::string& scenario, double t) {
  const Eigen::Vector3d base_t(0, 0, 420);
  Pose p{Eigen::Vector3d::Zero(), base_t};
  if (scenario == "static") {
    p.ypr_deg = Eigen::Vector3d(10, -5, 3);
  } else if (scenario == "lids") {
    p.ypr_deg = Eigen::Vector3d(5, -5, 0);
  } else if (scenario == "step") {
    p.ypr_deg = Eigen::Vector3d(t < 4.0 ? 0.0 : 20.0, 0, 0);
  } else if (scenario == "ramp") {
    p.ypr_deg = Eigen::Vector3d(std::clamp(-kRampEndDeg + kRampRateDegS * (t - kRampStartS), -kRampEndDeg, kRampEndDeg), 0, 0);
  } else {  // sweep
    const double still = 2.0, period = 6.0;
    double u = t - still;
    double phase = 2 * M_PI * std::fmod(std::max(0.0, u), period) / period;
    int axis = u < 0 ? -1 : static_cast<int>(u / period);
    const double amplitude[3] = {35, 25, 35};
    if (axis >= 0 && axis < 3) p.ypr_deg[axis] = amplitude[axis] * std::sin(phase);
    p.t_mm += Eigen::Vector3d(25 * std::sin(0.31 * t), 15 * std::sin(0.23 * t), 40 * std::sin(0.17 * t));
  }
  return p;
}

Eigen::VectorXd lid_animation(const FaceBasis& basis, double t) {
  Eigen::VectorXd a = Eigen::VectorXd::Zero(basis.animation_count());
  for (const LidEvent& e : kLidEvents) {
    a[kAnimLeftEyeClosed] += plateau(t, e.start, e.hold, e.left);
    a[kAnimRightEyeClosed] += plateau(t, e.start, e.hold, e.right);
    if (e.raiser_keeps_lids_open)  // the raiser's weight is the same for both eyes
      a[kAnimUpperLidRaiser] += plateau(t, e.start, e.hold, -e.left / basis.lid_closure_weights(0)[kAnimUpperLidRaiser]);
  }
  return a;
}

Eigen::VectorXd scenario_animation(const FaceBasis& basis, const std::string& scenario, double t) {
  const int count = basis.animation_count();
  if (scenario == "lids") return lid_animation(basis, t);
  Eigen::VectorXd a = Eigen::VectorXd::Zero(count);
  if (scenario != "sweep") return a;
  a[kAnimJawDrop] = pulse(t, 3.0, 1.5, 0.8) + pulse(t, 12.0, 2.0, 0.5);
  a[kAnimLipStretcher] = pulse(t, 7.0, 2.0, 0.6);
  a[kAnimUpperLipRaiser] = pulse(t, 15.0, 1.5, 0.5);
  a[kAnimBrowLowerer] = pulse(t, 9.0, 1.5, 0.7);
  a[kAnimOuterBrowRaiser] = pulse(t, 16.5, 1.5, 0.8);
  a[kAnimLipCornerDepressor] = pulse(t, 18.0, 1.2, 0.6);
  // Blinks (both eyes) every ~3 s, a left wink and a right wink.
  for (double b = 2.5; b < 20; b += 3.1) {
    a[kAnimLeftEyeClosed] += pulse(t, b, 0.3, 1.0);
    a[kAnimRightEyeClosed] += pulse(t, b, 0.3, 1.0);
  }
  a[kAnimLeftEyeClosed] += pulse(t, 6.0, 0.8, 0.9);
  a[kAnimRightEyeClosed] += pulse(t, 10.5, 0.8, 0.9);
  a[kAnimUpperLidRaiser] = pulse(t, 13.5, 1.0, 0.6);
  return a;
}

double duration_s(const std::string& scenario) {
  if (scenario == "static") return 10.0;
  if (scenario == "step") return 8.0;
  if (scenario == "ramp") return 6.0;
  if (scenario == "lids") return 12.0;
  return 20.0;
}

std::array<double, kAuCount> as_public_aus(const FaceBasis& basis, const Eigen::VectorXd& a) {
  std::array<double, kAuCount> au{};
  au[kAuUpperLipRaiser] = a[kAnimUpperLipRaiser];
  au[kAuJawDrop] = a[kAnimJawDrop];
  au[kAuLipStretcher] = a[kAnimLipStretcher];
  au[kAuBrowLowerer] = a[kAnimBrowLowerer];
  au[kAuLipCornerDepressor] = a[kAnimLipCornerDepressor];
  au[kAuOuterBrowRaiser] = a[kAnimOuterBrowRaiser];
  au[kAuNoseWrinkler] = a[kAnimNoseWrinkler];
  au[kAuLipPresser] = a[kAnimLipPresser];
  au[kAuUpperLidRaiser] = a[kAnimUpperLidRaiser];
  // As FaceKernel reports them: the lids' net closure.
  au[kAuLeftEyeClosed] = basis.lid_closure_weights(0).dot(a);
  au[kAuRightEyeClosed] = basis.lid_closure_weights(1).dot(a);
  au[kAuEyesClosed] = 0.5 * (au[kAuLeftEyeClosed] + au[kAuRightEyeClosed]);
  return au;
}

}  // namespace

std::vector<SyntheticFrame> make_synthetic_sequence(const FaceBasis& basis, const SyntheticSpec& spec) {
  if (spec.scenario != "sweep" && spec.scenario != "static" && spec.scenario != "step" && spec.scenario != "ramp" &&
      spec.scenario != "lids")
    throw Error(Status::kInvalidArgument, format("unknown synthetic scenario '%s' (sweep, static, step, ramp, lids)",
                                                spec.scenario.c_str()));
  if (spec.width < 64 || spec.height < 64 || !(spec.fps > 0) || !(spec.noise_px >= 0))
    throw Error(Status::kInvalidArgument, "synthetic sequence: bad image size, fps or noise");
  if (!spec.noise_per_landmark_px.empty() && spec.noise_per_landmark_px.size() != kLandmarkCount)
    throw Error(Status::kInvalidArgument, "synthetic sequence: noise_per_landmark_px needs 68 values");
  if (!spec.noise_per_landmark_iod.empty() && spec.noise_per_landmark_iod.size() != kLandmarkCount)
    throw Error(Status::kInvalidArgument, "synthetic sequence: noise_per_landmark_iod needs 68 values");

  FaceProjection projection(basis, spec.interpupillary_mm, false);
  const StateLayout& L = projection.layout();
  CameraIntrinsics camera{static_cast<double>(spec.width), 0.5 * (spec.width - 1), 0.5 * (spec.height - 1)};
  std::mt19937 rng(spec.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Eigen::VectorXd shape(L.shape_count + 2);
  for (int i = 0; i < L.shape_count; ++i) shape[i] = 0.3 * gauss(rng);
  shape[L.shape_count] = 1.0 + 0.03 * gauss(rng);
  shape[L.shape_count + 1] = 1.0 + 0.03 * gauss(rng);

  const int frames = static_cast<int>(std::lround(duration_s(spec.scenario) * spec.fps));
  std::vector<SyntheticFrame> out;
  out.reserve(static_cast<size_t>(frames));
  for (int k = 0; k < frames; ++k) {
    const double t = k / spec.fps;
    const Pose pose = scenario_pose(spec.scenario, t);
    SyntheticFrame f;
    f.rotation_deg = pose.ypr_deg;
    f.translation_mm = pose.t_mm;
    f.shape = shape;
    f.animation = scenario_animation(basis, spec.scenario, t);
    f.au = as_public_aus(basis, f.animation);
    Eigen::VectorXd x = projection.neutral_state(pose.ypr_deg * kDeg, pose.t_mm);
    x.segment(L.shape(), L.shape_count) = shape.head(L.shape_count);
    x.segment<2>(L.scale()) = shape.tail<2>();
    x.segment(L.animation(), L.animation_count) = f.animation;
    Eigen::Matrix2Xd uv;
    projection.project(x, camera, uv, nullptr);
    f.input.image_width = spec.width;
    f.input.image_height = spec.height;
    f.input.timestamp_us = 1000000 + static_cast<int64_t>(std::llround(t * 1e6));
    const double iod_px = (uv.col(36) - uv.col(45)).norm();
    for (int i = 0; i < kLandmarkCount; ++i) {
      const size_t li = static_cast<size_t>(i);
      const double sigma = !spec.noise_per_landmark_iod.empty() ? spec.noise_per_landmark_iod[li] * iod_px
                           : !spec.noise_per_landmark_px.empty() ? spec.noise_per_landmark_px[li]
                                                                 : spec.noise_px;
      for (int axis = 0; axis < 2; ++axis)
        f.input.points[static_cast<size_t>(i)][static_cast<size_t>(axis)] =
            static_cast<float>(uv(axis, i) + sigma * gauss(rng));
    }
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace ft

#include "kernel/face_kernel.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <opencv2/calib3d.hpp>

#include "common/error.h"
#include "face3d/correspondence.h"
#include "kernel/rotation.h"

namespace ft {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kMinValidPoints = 20;       // of 68
constexpr int kMinValidInnerPoints = 15;  // of the 51 non-contour points
constexpr double kNominalFrameS = 1.0 / 30.0;
constexpr double kMaxFrameGapS = 0.5;     // longer gaps are predicted as this long
constexpr double kLostResidualSigmas = 8; // RMS residual (in noise sigmas) that means a wrong fit
constexpr double kRobustHuberK = 2.5;
constexpr double kMaxManeuverFading = 1e4;  // bounds the adaptive fading factor
// The manoeuvre test measures the landmark noise actually seen (post-fit
// residuals of quiet frames, averaged over ~20 frames), so that a wrong
// assumed noise level neither hides motion nor raises false alarms.
constexpr double kNoiseScaleRate = 0.05, kMinNoiseScale = 0.05, kMaxNoiseScale = 100.0;
// Prior (cold start) standard deviations (the animation units': KernelConfig).
constexpr double kRotationPriorStdDeg = 10, kTranslationPriorStdMm = 30;
// Constant-velocity model: a head is assumed still when found; a turn already
// under way is picked up by the manoeuvre test (the rate boost). Free rates
// during the first frames would let a slow pose drift stand in for the
// shape the registration is still learning.
constexpr double kRatePriorStdDegS = 0.005, kRatePriorStdMmS = 0.3;

bool inside(float x, float y, int w, int h) {
  return std::isfinite(x) && std::isfinite(y) && x >= -0.5f && y >= -0.5f && x <= static_cast<float>(w) - 0.5f &&
         y <= static_cast<float>(h) - 0.5f;
}

// A point the update can use: given inside the image and not marked hidden.
bool usable(const KernelInput& in, int i) {
  const auto& p = in.points[static_cast<size_t>(i)];
  return !in.hidden[static_cast<size_t>(i)] && inside(p[0], p[1], in.image_width, in.image_height);
}

double distance(const Eigen::Matrix3Xd& p, int i, int j) { return (p.col(i) - p.col(j)).norm(); }

// Unit direction of the jaw line (iBUG 0-16) at contour landmark i, from its
// measured neighbours on the line; zero when they are missing or coincide.
Eigen::Vector2d jaw_direction(const KernelInput& in, int i) {
  constexpr int kFirstJaw = 0, kLastJaw = 16;
  const int ia = std::max(kFirstJaw, i - 1), ib = std::min(kLastJaw, i + 1);
  if (!usable(in, ia) || !usable(in, ib)) return Eigen::Vector2d::Zero();
  const auto& a = in.points[static_cast<size_t>(ia)];
  const auto& b = in.points[static_cast<size_t>(ib)];
  const Eigen::Vector2d d(static_cast<double>(b[0] - a[0]), static_cast<double>(b[1] - a[1]));
  return d.norm() > 1.0 ? Eigen::Vector2d(d / d.norm()) : Eigen::Vector2d::Zero();
}

}  // namespace

FaceKernel::FaceKernel(const FaceBasis& basis, const KernelConfig& config)
    : basis_(basis),
      config_(config),
      projection_(basis, config.interpupillary_mm, config.motion_model == MotionModel::kConstantVelocity) {
  pose_index_ = pose_block();
  shape_index_ = shape_block();
  animation_index_ = animation_block();
  reset();
}

void FaceKernel::reset() {
  tracking_ = false;
  have_timestamp_ = false;
  eyes_.reset();
  blinks_.reset();
  reset_registration();
}

void FaceKernel::reset_registration() {
  const StateLayout& L = projection_.layout();
  registered_ = false;
  registration_count_ = 0;
  registration_history_.clear();
  registration_views_.clear();
  view_repeats_ = 0;
  residual_change_sum_ = residual_size_sum_ = 0;
  last_residual_ = Eigen::VectorXd::Constant(2 * kLandmarkCount, std::numeric_limits<double>::quiet_NaN());
  registered_at_frame_ = 0;
  kept_shape_ = Eigen::VectorXd::Zero(L.shape_count + 2);
  kept_shape_.tail<2>().setOnes();
  kept_shape_cov_ = Eigen::MatrixXd::Zero(L.shape_count + 2, L.shape_count + 2);
  kept_shape_cov_.diagonal().head(L.shape_count).setConstant(config_.shape_prior_std * config_.shape_prior_std);
  kept_shape_cov_.diagonal().tail<2>().setConstant(config_.aspect_prior_std * config_.aspect_prior_std);
  if (!tracking_) return;
  // Tracking goes on: the shape block starts again from the prior.
  const std::vector<int>& shape = shape_index_;
  filter_.x()(shape) = kept_shape_;
  filter_.P()(shape, Eigen::all).setZero();
  filter_.P()(Eigen::all, shape).setZero();
  filter_.P()(shape, shape) = kept_shape_cov_;
}

std::vector<int> FaceKernel::pose_block() const {
  const StateLayout& L = projection_.layout();
  std::vector<int> b;
  for (int i = L.rotation(); i < L.size(); ++i) b.push_back(i);  // r, t (and their rates)
  return b;
}

std::vector<int> FaceKernel::shape_block() const {
  const StateLayout& L = projection_.layout();
  std::vector<int> b;
  for (int i = 0; i < L.shape_count; ++i) b.push_back(L.shape() + i);
  b.push_back(L.scale());
  b.push_back(L.scale() + 1);
  return b;
}

std::vector<int> FaceKernel::animation_block() const {
  const StateLayout& L = projection_.layout();
  std::vector<int> b;
  for (int i = 0; i < L.animation_count; ++i) b.push_back(L.animation() + i);
  return b;
}

std::vector<int> FaceKernel::joint_block(bool with_shape) const {
  std::vector<int> b = pose_index_;
  if (with_shape) b.insert(b.end(), shape_index_.begin(), shape_index_.end());
  b.insert(b.end(), animation_index_.begin(), animation_index_.end());
  return b;
}

void FaceKernel::set_camera(int width, int height) {
  camera_.focal_px = config_.focal_length_px > 0 ? static_cast<double>(config_.focal_length_px) : width;
  // Pixel centres are at integers, so the image centre is at (w - 1) / 2.
  camera_.principal_x = config_.principal_x > 0 ? static_cast<double>(config_.principal_x) : 0.5 * (width - 1);
  camera_.principal_y = config_.principal_y > 0 ? static_cast<double>(config_.principal_y) : 0.5 * (height - 1);
}

bool FaceKernel::collect(const KernelInput& in, Measurements& m, std::string& reason) const {
  const auto& table = ibug68_to_candide3();
  std::vector<int> valid;
  int inner = 0;
  for (int i = 0; i < kLandmarkCount; ++i) {
    if (!usable(in, i)) continue;
    valid.push_back(i);
    if (!table[static_cast<size_t>(i)].contour) ++inner;
  }
  if (static_cast<int>(valid.size()) < kMinValidPoints || inner < kMinValidInnerPoints) {
    reason = format("only %zu usable landmarks (%d off the jaw line); need %d (%d)", valid.size(), inner,
                    kMinValidPoints, kMinValidInnerPoints);
    return false;
  }
  Eigen::Matrix2Xd pts(2, static_cast<Eigen::Index>(valid.size()));
  for (size_t k = 0; k < valid.size(); ++k) {
    const auto& p = in.points[static_cast<size_t>(valid[k])];
    pts.col(static_cast<Eigen::Index>(k)) = Eigen::Vector2d(p[0], p[1]);
  }
  Eigen::Matrix2Xd centred = pts.colwise() - pts.rowwise().mean();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> spread(centred * centred.transpose() / static_cast<double>(pts.cols()));
  const double minor_px = std::sqrt(std::max(0.0, spread.eigenvalues()[0]));
  const double major_px = std::sqrt(std::max(0.0, spread.eigenvalues()[1]));
  if (minor_px < 2.0 || minor_px < 0.05 * major_px) {
    reason = format("degenerate landmarks: spread %.2f x %.2f px (collinear or a single point)", major_px, minor_px);
    return false;
  }
  // Inter-ocular distance in pixels: the unit of the landmark noise.
  double iod_px;
  const auto& a = in.points[36];
  const auto& b = in.points[45];
  if (usable(in, 36) && usable(in, 45))
    iod_px = std::hypot(static_cast<double>(a[0] - b[0]), static_cast<double>(a[1] - b[1]));
  else
    iod_px = 0.9 * major_px;  // the landmark cloud's main spread is about one inter-ocular distance
  const double yaw = tracking_ ? turned_away_yaw() : 0.0;
  const bool jaw_slides = jaw_convention_ == JawConvention::kOutline || config_.surface_jaw_as_contour;

  m.rows.resize(2 * static_cast<Eigen::Index>(valid.size()));
  m.z.resize(m.rows.size());
  m.base_variance.resize(m.rows.size());
  m.along = Eigen::Matrix2Xd::Zero(2, static_cast<Eigen::Index>(valid.size()));
  for (size_t k = 0; k < valid.size(); ++k) {
    const int i = valid[k];
    const LandmarkVertex& lv = table[static_cast<size_t>(i)];
    double sigma = config_.fixed_sigma_px > 0 ? config_.fixed_sigma_px
                                              : config_.landmark_sigma_iod[static_cast<size_t>(i)] * iod_px;
    sigma = std::max(sigma, config_.min_sigma_px);
    if (i >= kFirstBrowPoint && i <= kLastBrowPoint) sigma *= config_.brow_noise_factor;
    double sigma_along = sigma;
    if (lv.contour && jaw_slides) {
      // The side turning away from the camera (+X is the subject's left, which
      // turns away for yaw > 0) shows its silhouette, not the jaw line.
      const double side = basis_.landmark_mean()[3 * i];
      const double away = side * yaw > 0 ? 1.0 + 4.0 * std::abs(std::sin(yaw)) : 1.0;
      const Eigen::Vector2d along = jaw_direction(in, i);
      if (along.isZero()) {  // no neighbour to tell the direction: the larger noise both ways
        sigma *= config_.contour_noise_factor * away;
        sigma_along = sigma;
      } else {
        m.along.col(static_cast<Eigen::Index>(k)) = along;
        sigma_along = sigma * config_.contour_noise_factor * away;
        sigma *= config_.contour_normal_noise_factor * away;
      }
    }
    for (int axis = 0; axis < 2; ++axis) {
      const Eigen::Index r = 2 * static_cast<Eigen::Index>(k) + axis;
      m.rows[r] = 2 * i + axis;
      m.z[r] = in.points[static_cast<size_t>(i)][static_cast<size_t>(axis)];
    }
    m.base_variance[2 * static_cast<Eigen::Index>(k)] = sigma * sigma;  // (u or across the jaw)
    m.base_variance[2 * static_cast<Eigen::Index>(k) + 1] = sigma_along * sigma_along;  // (v or along it)
  }
  return true;
}

void FaceKernel::Measurements::to_noise_frame(Eigen::Ref<Eigen::MatrixXd> rows_uv) const {
  for (Eigen::Index k = 0; k < along.cols(); ++k) {
    const Eigen::Vector2d t = along.col(k);
    if (t.isZero()) continue;
    // (across, along) = [n^T; t^T] (u, v), n = t rotated by 90 degrees.
    Eigen::Matrix2d to;
    to << -t.y(), t.x(), t.x(), t.y();
    rows_uv.middleRows<2>(2 * k) = (to * rows_uv.middleRows<2>(2 * k)).eval();
  }
}

Eigen::MatrixXd FaceKernel::initial_covariance() const {
  const StateLayout& L = projection_.layout();
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(L.size(), L.size());
  const std::vector<int>& shape = shape_index_;
  P(shape, shape) = kept_shape_cov_;
  P.diagonal().segment(L.animation(), L.animation_count).setConstant(config_.animation_prior_std * config_.animation_prior_std);
  P.diagonal().segment<3>(L.rotation()).setConstant(std::pow(kRotationPriorStdDeg * kDeg, 2));
  P.diagonal().segment<3>(L.translation()).setConstant(kTranslationPriorStdMm * kTranslationPriorStdMm);
  if (L.velocity) {
    P.diagonal().segment<3>(L.pose_velocity()).setConstant(std::pow(kRatePriorStdDegS * kDeg, 2));
    P.diagonal().segment<3>(L.pose_velocity() + 3).setConstant(kRatePriorStdMmS * kRatePriorStdMmS);
  }
  return P;
}

bool FaceKernel::initialise(const Measurements& m) {
  const StateLayout& L = projection_.layout();
  Eigen::VectorXd x = projection_.neutral_state(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 1));
  x(shape_index_) = kept_shape_;
  // Model landmarks in the head frame, mm (at zero angles R = R0, undone here).
  Eigen::VectorXd at_origin = x;
  at_origin.segment<3>(L.rotation()).setZero();
  at_origin.segment<3>(L.translation()).setZero();
  const Eigen::Matrix3d r0 = head_rotation(Eigen::Vector3d::Zero());
  // (The table's corners: the view-dependent shift is for a known pose.)
  Eigen::Matrix3Xd head = r0.transpose() * projection_.camera_landmarks(at_origin, false);

  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  const auto& table = ibug68_to_candide3();
  for (Eigen::Index r = 0; r < m.rows.size(); r += 2) {
    const int i = m.rows[r] / 2;
    if (table[static_cast<size_t>(i)].contour) continue;
    object.emplace_back(head(0, i), head(1, i), head(2, i));
    image.emplace_back(m.z[r], m.z[r + 1]);
  }
  cv::Matx33d K(camera_.focal_px, 0, camera_.principal_x, 0, camera_.focal_px, camera_.principal_y, 0, 0, 1);
  cv::Vec3d rvec, tvec;
  if (!cv::solvePnP(object, image, K, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_EPNP)) return false;
  cv::solvePnP(object, image, K, cv::noArray(), rvec, tvec, true, cv::SOLVEPNP_ITERATIVE);
  cv::Matx33d rm;
  cv::Rodrigues(rvec, rm);
  Eigen::Matrix3d head_to_camera;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) head_to_camera(r, c) = rm(r, c);
  const Eigen::Vector3d t(tvec[0], tvec[1], tvec[2]);
  if (!t.allFinite() || t.z() <= 0 || !head_to_camera.allFinite()) return false;
  x.segment<3>(L.rotation()) = yaw_pitch_roll_from(head_to_camera);
  x.segment<3>(L.translation()) = t;
  filter_.reset(x, initial_covariance());
  return true;
}

void FaceKernel::predict(double dt) {
  const StateLayout& L = projection_.layout();
  const int n = L.size();
  Eigen::MatrixXd F = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd alpha = Eigen::VectorXd::Constant(n, config_.fading_alpha);
  Q.diagonal().segment(L.animation(), L.animation_count).setConstant(config_.animation_rate * config_.animation_rate * dt);
  if (!registered_) {
    for (int i : shape_index_) Q(i, i) = config_.shape_rate * config_.shape_rate * dt;
  } else {
    for (int i : shape_index_) alpha[i] = 1.0;  // frozen: neither fades nor drifts
  }
  const double rotation_var = std::pow(config_.rotation_rate_deg * kDeg, 2) * dt;
  const double translation_var = config_.translation_rate_mm * config_.translation_rate_mm * dt;
  if (!L.velocity) {
    Q.diagonal().segment<3>(L.rotation()).setConstant(rotation_var);
    Q.diagonal().segment<3>(L.translation()).setConstant(translation_var);
  } else {
    // Pose integrates its rate (eq. 14 extended); the rate is driven by white
    // acceleration noise of density q, which over dt gives the exact
    // discretisation q [dt^3/3, dt^2/2; dt^2/2, dt] on each (pose, rate) pair.
    // (exact without damping; with it the rate decays towards zero, a
    // first-order Gauss-Markov rate, and the block is the usual approximation).
    // The fading memory stands for unmodelled pose drift, so by default it
    // leaves the rates alone: fading them too shortens the memory of a rate
    // and makes a still head jitter more (docs/kernel.md).
    const double decay = config_.velocity_damping_s > 0 ? std::exp(-dt / config_.velocity_damping_s) : 1.0;
    const double pose_fraction2 = config_.cv_pose_noise_fraction * config_.cv_pose_noise_fraction;
    for (int k = 0; k < 6; ++k) {
      const int p = L.rotation() + k, v = L.pose_velocity() + k;
      const double q = k < 3 ? std::pow(config_.rotation_accel_deg * kDeg, 2)
                             : config_.translation_accel_mm * config_.translation_accel_mm;
      F(p, v) = dt;
      F(v, v) = decay;
      Q(p, p) = q * dt * dt * dt / 3.0 + pose_fraction2 * (k < 3 ? rotation_var : translation_var);
      Q(p, v) = Q(v, p) = q * dt * dt / 2.0;
      Q(v, v) = q * dt;
      if (!config_.fade_rates) alpha[v] = 1.0;
    }
  }
  filter_.predict(F, Q, alpha);
}

FaceKernel::Linearisation FaceKernel::linearise() const {
  Linearisation l;
  projection_.project(filter_.x(), camera_, l.uv, &l.J);
  return l;
}

bool FaceKernel::update_block(const std::vector<int>& block, const Measurements& m, const Linearisation& at,
                              double& rms_px, double variance_scale) {
  const Eigen::Map<const Eigen::VectorXd> predicted(at.uv.data(), at.uv.size());
  Eigen::VectorXd residual = m.z - predicted(m.rows);
  Eigen::MatrixXd H = at.J(m.rows, block);
  m.to_noise_frame(residual);
  m.to_noise_frame(H);
  Eigen::VectorXd variance = variance_scale * m.base_variance;
  rms_px = std::sqrt(residual.squaredNorm() / static_cast<double>(residual.size()));
  if (config_.robust_landmarks) {
    // Huber weights per landmark on its 2D residual in noise units.
    for (Eigen::Index r = 0; r + 1 < residual.size(); r += 2) {
      const double e = std::sqrt(residual[r] * residual[r] / variance[r] + residual[r + 1] * residual[r + 1] / variance[r + 1]);
      if (e > kRobustHuberK) {
        variance[r] *= e / kRobustHuberK;
        variance[r + 1] *= e / kRobustHuberK;
      }
    }
  }
  return filter_.update(block, residual, H, variance);
}

Eigen::MatrixXd solve_landmark_noise(const Eigen::VectorXd& diagonal, const Eigen::MatrixXd& H, const Eigen::MatrixXd& P,
                                     const Eigen::MatrixXd& X) {
  // N = D + H P H^T is m x m (m up to 136 rows) but of low rank over D: with
  // P = F F^T (F from P's eigen-decomposition, P may be singular, e.g. frozen
  // states) and G = H F, Woodbury's identity gives
  //   N^-1 X = D^-1 X - D^-1 G (I + G^T D^-1 G)^-1 G^T D^-1 X,
  // one k x k solve (k = P's size, ~20) instead of an m x m factorisation,
  // which had been three quarters of the kernel's time per frame.
  const Eigen::VectorXd inv_d = diagonal.cwiseInverse();
  const Eigen::MatrixXd inv_d_x = inv_d.asDiagonal() * X;
  if (P.size() == 0) return inv_d_x;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(P);
  const Eigen::MatrixXd F = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  const Eigen::MatrixXd G = H * F;
  const Eigen::MatrixXd inv_d_g = inv_d.asDiagonal() * G;
  Eigen::MatrixXd inner = G.transpose() * inv_d_g;
  inner.diagonal().array() += 1.0;
  return inv_d_x - inv_d_g * inner.ldlt().solve(G.transpose() * inv_d_x);
}

double FaceKernel::fade_pose_on_maneuver(const Measurements& m, const Linearisation& at, double dt) {
  // The pose correction delta this frame alone asks for (least squares over
  // the 6 pose states; the other states' predicted uncertainty counts as
  // measurement noise) has covariance C + P_pose when the motion model holds.
  const StateLayout& L = projection_.layout();
  const Eigen::Map<const Eigen::VectorXd> predicted(at.uv.data(), at.uv.size());
  Eigen::VectorXd innovation = m.z - predicted(m.rows);
  std::vector<int> pose;
  for (int i = L.rotation(); i < L.translation() + 3; ++i) pose.push_back(i);
  // (The shape, while registering, is uncertain whether or not this frame teaches it.)
  std::vector<int> other = joint_block(!registered_);
  other.erase(other.begin(), other.begin() + static_cast<std::ptrdiff_t>(pose_index_.size()));
  Eigen::MatrixXd H_pose = at.J(m.rows, pose);
  Eigen::MatrixXd H_other = at.J(m.rows, other);
  m.to_noise_frame(innovation);
  m.to_noise_frame(H_pose);
  m.to_noise_frame(H_other);
  const Eigen::MatrixXd whitened =
      solve_landmark_noise(noise_scale_ * m.base_variance, H_other, filter_.P()(other, other), H_pose);
  const Eigen::Matrix<double, 6, 6> information = H_pose.transpose() * whitened;
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> info_ldlt(information);
  const Eigen::Matrix<double, 6, 1> delta = info_ldlt.solve(whitened.transpose() * innovation);
  const Eigen::Matrix<double, 6, 6> frame_cov = info_ldlt.solve(Eigen::Matrix<double, 6, 6>::Identity());
  const Eigen::Matrix<double, 6, 6> pose_cov = filter_.P()(pose, pose);
  auto chi2 = [&](double fading) { return delta.dot((frame_cov + fading * pose_cov).ldlt().solve(delta)); };
  const double d2 = chi2(1.0);
  const bool maneuver_before = maneuver_before_;
  maneuver_before_ = false;
  if (!std::isfinite(d2) || d2 <= config_.maneuver_gate_chi2) return 1.0;
  maneuver_before_ = true;
  // The consistent factor is capped at d^2 (the kChi2 rule): where the
  // statistic is dominated by a direction the pose is sure of, bringing it
  // down to its mean would inflate every pose direction, and a noise false
  // alarm then jumped the pitch by 2.5 deg at 3 px (docs/kernel.md).
  const double fading = std::min(d2, config_.maneuver_fading == KernelConfig::ManeuverFading::kChi2
                                         ? kMaxManeuverFading
                                         : consistent_fading(chi2));
  std::vector<int> faded = pose_index_;
  const double root = std::sqrt(fading);
  const Eigen::VectorXd pose_var = filter_.P().diagonal().segment<6>(L.rotation());
  filter_.P()(faded, Eigen::all) *= root;
  filter_.P()(Eigen::all, faded) *= root;
  if (L.velocity && config_.maneuver_rate_boost > 0 && (maneuver_before || !config_.rate_boost_needs_repeat)) {
    // Fading alone multiplies the rates' variance, which on a head that was
    // still is near zero, so a turn's rate would be learnt only slowly. The
    // unexpected pose change, if a change of rate made it, happened within
    // the frame: the rate may have changed by that much over dt. Only when
    // the test fires twice in a row: a lone noise false alarm (1 %) that
    // freed the rates let a still head wander (docs/kernel.md).
    for (int k = 0; k < 6; ++k)
      filter_.P()(L.pose_velocity() + k, L.pose_velocity() + k) +=
          config_.maneuver_rate_boost * (fading - 1.0) * pose_var[k] / (dt * dt);
  }
  return fading;
}

void FaceKernel::learn_noise_scale(const Measurements& m, const Eigen::VectorXd& residual_after, int updated_states) {
  // Post-fit chi-square per degree of freedom over the inner (non-jaw)
  // landmarks: 1 when their assumed noise is right. The jaw's noise carries a
  // deliberate allowance for sliding (contour_noise_factor), not a measured
  // level, so it is left out. The fit used up about one degree of freedom per
  // updated state.
  const auto& table = ibug68_to_candide3();
  double chi2 = 0;
  Eigen::Index rows = 0;
  for (Eigen::Index r = 0; r < residual_after.size(); ++r) {
    if (table[static_cast<size_t>(m.rows[r] / 2)].contour) continue;
    chi2 += residual_after[r] * residual_after[r] / m.base_variance[r];
    ++rows;
  }
  const double used = static_cast<double>(updated_states) * static_cast<double>(rows) /
                      static_cast<double>(residual_after.size());
  const double dof = std::max(0.5 * static_cast<double>(rows), static_cast<double>(rows) - used);
  const double ratio = chi2 / dof;
  if (!std::isfinite(ratio) || rows == 0) return;
  noise_scale_ = std::clamp((1.0 - kNoiseScaleRate) * noise_scale_ + kNoiseScaleRate * ratio, kMinNoiseScale, kMaxNoiseScale);
}

double FaceKernel::consistent_fading(const std::function<double(double)>& chi2) {
  // chi2(fading) decreases with the fading; find where it meets its mean (6
  // dof), bisecting on log(fading): a false alarm just over the gate then
  // fades little, a real manoeuvre as much as it needs.
  constexpr double kPoseDof = 6;
  if (chi2(kMaxManeuverFading) >= kPoseDof) return kMaxManeuverFading;
  double lo = 0, hi = std::log(kMaxManeuverFading);
  for (int k = 0; k < 30; ++k) {
    const double mid = 0.5 * (lo + hi);
    (chi2(std::exp(mid)) > kPoseDof ? lo : hi) = mid;
  }
  return std::exp(hi);
}

Eigen::Vector3d FaceKernel::line_of_sight_in_head() const {
  const StateLayout& L = projection_.layout();
  const Eigen::VectorXd& x = filter_.x();
  const Eigen::Vector3d to_camera = -x.segment<3>(L.translation());
  return head_rotation(x.segment<3>(L.rotation())).transpose() * to_camera.normalized();
}

double FaceKernel::pitch_from_line_of_sight() const {
  // The line of sight (head -> camera) in the head frame with the head's roll
  // undone (a roll about the face's normal turns the head frame's x and y axes and
  // would mix the yaw into y): (-sin yaw, -sin pitch cos yaw, cos pitch cos yaw)
  // for a head at the image centre.
  const double roll = filter_.x()[projection_.layout().rotation() + 2];
  const Eigen::Vector3d v = Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()) * line_of_sight_in_head();
  return std::atan2(-v.y(), v.z());
}

double FaceKernel::turned_away_yaw() const {
  if (!config_.turn_from_line_of_sight) return filter_.x()[projection_.layout().rotation()];
  // The line of sight (head -> camera) is (-sin yaw, 0, cos yaw) for a head at
  // the image centre turned by yaw alone.
  const Eigen::Vector3d v = line_of_sight_in_head();
  return std::atan2(-v.x(), v.z());
}

bool FaceKernel::view_teaches_shape(const Eigen::Vector3d& now) const {
  if (config_.registration_view_change_deg <= 0) return true;
  if (registration_count_ < config_.registration_first_frames_teach) return true;
  const double min_cos = std::cos(config_.registration_view_change_deg * kDeg);
  return std::none_of(registration_views_.begin(), registration_views_.end(),
                      [&](const Eigen::Vector3d& seen) { return seen.dot(now) > min_cos; });
}

double FaceKernel::repeated_view_share() const {
  // Measured: the ratio of the sums over the registration so far (1 = white until measured),
  // read as white from kWhiteFloor up: on white synthetic errors it reads 0.96-0.98 over the
  // first frames while the fit settles, and the sweep's pitch already misses its target
  // when a still start's white errors are counted as 1 % systematic (docs/kernel.md).
  constexpr double kWhiteFloor = 0.9;
  const double measured =
      residual_size_sum_ > 0 ? std::min(1.0, residual_change_sum_ / residual_size_sum_ / kWhiteFloor) : 1.0;
  const double w = std::clamp(config_.repeated_view_white_fraction < 0 ? measured : config_.repeated_view_white_fraction,
                              0.0, 1.0);
  // Information of n frames of one view relative to one frame's.
  auto information = [w](double n) { return 1.0 / ((1.0 - w) + w / n); };
  const double n = std::max(2, view_repeats_);
  return information(n) - information(n - 1);
}

void FaceKernel::measure_white_fraction(const Measurements& m, const Eigen::VectorXd& after) {
  // What of the post-fit residual no pose, shape or AU can explain (the part
  // orthogonal to the model's Jacobian, in noise units) is landmark error
  // alone: errors of an unknown shape are not in it, model mismatch and noise
  // are. How much of it changes from frame to frame is its white share
  // (independent errors change by sqrt(2) of their size: ratio 1; errors that
  // repeat with the view do not change: 0). Over the inner landmarks (the
  // jaw's noise is an allowance for sliding, not a measured level).
  const auto& table = ibug68_to_candide3();
  std::vector<int> inner, rows;  // indices into m's rows, and the stacked (u, v) rows they are
  for (Eigen::Index r = 0; r < m.rows.size(); ++r)
    if (!table[static_cast<size_t>(m.rows[r] / 2)].contour) {
      inner.push_back(static_cast<int>(r));
      rows.push_back(m.rows[r]);
    }
  const Linearisation at = linearise();
  const Eigen::VectorXd sigma = m.base_variance(inner).cwiseSqrt();
  const Eigen::VectorXd residual = after(inner).cwiseQuotient(sigma);
  const Eigen::MatrixXd H = sigma.cwiseInverse().asDiagonal() * at.J(rows, joint_block(true));
  const Eigen::VectorXd unexplained = residual - H * H.colPivHouseholderQr().solve(residual);
  Eigen::VectorXd now = Eigen::VectorXd::Constant(last_residual_.size(), std::numeric_limits<double>::quiet_NaN());
  for (size_t k = 0; k < inner.size(); ++k) {
    const int row = rows[k];
    now[row] = unexplained[static_cast<Eigen::Index>(k)];
    const double before = last_residual_[row];
    if (!std::isfinite(before)) continue;
    residual_change_sum_ += (now[row] - before) * (now[row] - before);
    residual_size_sum_ += now[row] * now[row] + before * before;
  }
  last_residual_ = now;
}

KernelResult FaceKernel::lose(const std::string& reason) {
  tracking_ = false;
  blinks_.lost();
  KernelResult r;
  r.lost_reason = reason;
  r.shape_registered = registered_;
  return r;
}

void FaceKernel::slide_far_mouth_corner() {
  // +X (iBUG 54's side, the subject's left) turns away for yaw > 0.
  const double yaw = turned_away_yaw();
  const double shift = -config_.mouth_corner_far_slide * std::abs(std::sin(yaw));
  Eigen::Vector2d dw = yaw > 0 ? Eigen::Vector2d(0, shift) : Eigen::Vector2d(shift, 0);
  if (config_.mouth_corner_blend >= 0)
    for (size_t j = 0; j < FaceBasis::kMouthCorners.size(); ++j)
      dw[static_cast<Eigen::Index>(j)] +=
          config_.mouth_corner_blend - ibug68_to_candide3()[static_cast<size_t>(FaceBasis::kMouthCorners[j])].w;
  projection_.set_corner_shift(dw);
}

void FaceKernel::place_source_geometry() {
  if (source_offset_.cols() == 0) {
    projection_.set_neutral_offset(Eigen::Matrix3Xd());
    return;
  }
  // Before the first pose the head is taken as frontal (the cold start's PnP
  // uses the inner points, which the offset hardly moves).
  const double turn_deg = tracking_ ? std::abs(turned_away_yaw()) / kDeg : 0.0;
  const double span = std::max(1e-6, source_zero_from_deg_ - source_full_below_deg_);
  const double w = std::clamp((source_zero_from_deg_ - turn_deg) / span, 0.0, 1.0);
  projection_.set_neutral_offset(w * source_offset_);
}

KernelResult FaceKernel::process(const KernelInput& in) {
  if (have_timestamp_ && in.timestamp_us <= last_timestamp_us_)
    throw Error(Status::kInvalidArgument,
                format("timestamp_us %lld is not after the previous frame's %lld%s", static_cast<long long>(in.timestamp_us),
                       static_cast<long long>(last_timestamp_us_),
                       last_arrival_time_ ? " (that frame had timestamp_us = 0 and was stamped with its arrival time, "
                                            "microseconds of a steady clock: give every frame a timestamp, or none)"
                                          : ""));
  const double dt = have_timestamp_ ? std::min(kMaxFrameGapS, 1e-6 * static_cast<double>(in.timestamp_us - last_timestamp_us_))
                                    : kNominalFrameS;
  have_timestamp_ = true;
  last_timestamp_us_ = in.timestamp_us;
  last_arrival_time_ = in.arrival_time;
  set_camera(in.image_width, in.image_height);

  Measurements m;
  std::string reason;
  if (!collect(in, m, reason)) return lose(reason);
  const bool cold = !tracking_;
  if (!tracking_) {
    last_residual_.setConstant(std::numeric_limits<double>::quiet_NaN());  // (a new sighting: nothing to compare)
    place_source_geometry();  // for the PnP, which reads the model's landmarks (predict does not)
    if (!initialise(m)) return lose("pose initialisation (PnP) failed");
    tracking_ = true;
    maneuver_before_ = false;
  } else {
    predict(dt);
  }
  slide_far_mouth_corner();
  place_source_geometry();
  // While registering: is this frame's view new, and what share of the frame's
  // evidence does the shape get?
  const bool registering = !registered_;
  const Eigen::Vector3d view = registering ? line_of_sight_in_head() : Eigen::Vector3d::Zero();
  const bool new_view = registering && view_teaches_shape(view);
  if (registering) view_repeats_ = new_view ? 1 : view_repeats_ + 1;
  const double shape_share = new_view ? 1.0 : registering ? repeated_view_share() : 0.0;
  constexpr double kNegligibleShare = 1e-3;
  const bool shape_learns = shape_share > kNegligibleShare;
  const std::vector<int> joint = joint_block(shape_learns);
  // The predicted state's linearisation serves the manoeuvre test (which moves
  // only P) and the first update.
  const Linearisation predicted = linearise();
  if (!cold) {
    last_pose_fading_ = config_.maneuver_gate_chi2 > 0 ? fade_pose_on_maneuver(m, predicted, dt) : 1.0;
  }
  double rms_px = 0, ignored = 0;
  bool ok;
  if (config_.alternating_updates) {
    // Section 4: pose first, then the person's shape while registering, then the animation.
    ok = update_block(pose_index_, m, predicted, rms_px);
    if (ok && new_view) ok = update_block(shape_index_, m, linearise(), ignored);
    if (ok) ok = update_block(animation_index_, m, linearise(), ignored);
  } else {
    // The shape's share of the frame's information jointly with pose and AUs,
    // the rest to pose and AUs alone: the frame counts once for them.
    const bool split = shape_learns && shape_share < 1.0 - kNegligibleShare;
    ok = update_block(joint, m, predicted, rms_px, shape_learns ? 1.0 / shape_share : 1.0);
    if (ok && split) ok = update_block(joint_block(false), m, linearise(), ignored, 1.0 / (1.0 - shape_share));
  }
  if (!ok || !filter_.x().allFinite() || !filter_.P().allFinite()) return lose("filter update failed (not finite)");
  if (projection_.camera_landmarks(filter_.x()).row(2).minCoeff() <= 0) return lose("fitted face behind the camera");
  Eigen::Matrix2Xd uv;
  projection_.project(filter_.x(), camera_, uv, nullptr);
  const Eigen::Map<const Eigen::VectorXd> fitted(uv.data(), uv.size());
  const Eigen::VectorXd after = m.z - fitted(m.rows);
  const double rms_after = std::sqrt(after.squaredNorm() / static_cast<double>(after.size()));
  const double sigma_rms = std::sqrt(m.base_variance.mean());
  if (rms_after > kLostResidualSigmas * sigma_rms && rms_after > 4.0)
    return lose(format("landmarks do not fit a face (RMS residual %.1f px)", rms_after));
  if (cold) noise_scale_ = 1.0;
  if (last_pose_fading_ == 1.0) learn_noise_scale(m, after, static_cast<int>(joint.size()));

  if (!registered_) {
    if (config_.repeated_view_white_fraction < 0) measure_white_fraction(m, after);
    ++registration_count_;
    bool converged = false;
    if (new_view) {
      registration_views_.push_back(view);
      converged = registration_converged(m);
    }
    if (converged || registration_count_ >= config_.registration_frames) freeze_shape();
  }
  // (Neither the noise scale nor the freeze moves the state: uv is still its projection.)
  KernelResult r = result(rms_after, uv);
  measure_eyes(in, r);
  return r;
}

void FaceKernel::measure_eyes(const KernelInput& in, KernelResult& r) {
  // Each landmark's noise in pixels, as the update assumes it (collect()).
  const auto& p = in.points;
  const double iod_px = std::hypot(static_cast<double>(p[36][0]) - p[45][0], static_cast<double>(p[36][1]) - p[45][1]);
  std::array<double, kLandmarkCount> sigma_px{};
  for (size_t i = 0; i < sigma_px.size(); ++i) {
    const double s = config_.fixed_sigma_px > 0 ? config_.fixed_sigma_px : config_.landmark_sigma_iod[i] * iod_px;
    sigma_px[i] = std::isfinite(s) ? std::max(config_.min_sigma_px, s) : config_.min_sigma_px;
  }
  const std::array<EyeReading, 2> eyes = eyes_.measure(p, sigma_px);
  const int au_of_eye[2] = {kAuLeftEyeClosed, kAuRightEyeClosed};
  std::array<bool, 2> closed{};
  for (size_t e = 0; e < 2; ++e) {
    if (!eyes[e].measured) continue;  // a lid point missing: the fitted model's closure stays
    const auto au = static_cast<size_t>(au_of_eye[e]);
    r.au[au] = eyes[e].closure;
    r.au_std[au] = eyes[e].closure_std;
    r.eyelid_mm[e] = r.neutral_eyelid_mm[e] * std::max(0.0, 1.0 - eyes[e].closure);
    closed[e] = eyes[e].closure >= eyes_.config().closed_at;
  }
  const double sl = r.au_std[kAuLeftEyeClosed], sr = r.au_std[kAuRightEyeClosed];
  r.au[kAuEyesClosed] = 0.5 * (r.au[kAuLeftEyeClosed] + r.au[kAuRightEyeClosed]);
  r.au_std[kAuEyesClosed] = 0.5 * std::sqrt(sl * sl + sr * sr);
  blinks_.update(closed, in.timestamp_us);
}

bool FaceKernel::registration_converged(const Measurements& m) {
  // How far the shape's remaining uncertainty, and this frame's change of it,
  // move the landmarks, in units of each landmark's noise: once both are a
  // small fraction of the noise for a while, more frames would not change the
  // fitted face noticeably.
  Eigen::Matrix2Xd uv;
  Eigen::MatrixXd J;
  projection_.project(filter_.x(), camera_, uv, &J);
  Eigen::MatrixXd H = J(m.rows, shape_index_);
  m.to_noise_frame(H);
  // The shape's covariance given the other states (their Schur complement):
  // what trades against the pose (size against distance, say) is not left
  // undetermined by the landmarks once the pose is known.
  std::vector<int> other = pose_index_;
  other.insert(other.end(), animation_index_.begin(), animation_index_.end());
  const Eigen::MatrixXd& P = filter_.P();
  const Eigen::MatrixXd cross = P(shape_index_, other);
  const Eigen::MatrixXd given =
      P(shape_index_, shape_index_) - cross * P(other, other).ldlt().solve(cross.transpose());
  const Eigen::VectorXd spread = (H * given).cwiseProduct(H).rowwise().sum();
  const double rows = static_cast<double>(m.rows.size());
  const double uncertainty = std::sqrt((spread.array() / m.base_variance.array()).sum() / rows);
  // History over the window: the uncertainty then, and the shape then.
  const int window = std::max(1, config_.registration_window);
  registration_history_.push_back({uncertainty, filter_.x()(shape_index_)});
  if (static_cast<int>(registration_history_.size()) <= window) return false;
  registration_history_.pop_front();
  const RegistrationSample& then = registration_history_.front();
  const Eigen::VectorXd moved = H * (filter_.x()(shape_index_) - then.shape) / window;
  const double change = std::sqrt((moved.array().square() / m.base_variance.array()).sum() / rows);
  const double shrink = 1.0 - uncertainty / then.uncertainty;
  return shrink < config_.registration_shrink_tolerance && change < config_.registration_change_tolerance &&
         std::isfinite(shrink + change);
}

void FaceKernel::freeze_shape() {
  registered_ = true;
  registered_at_frame_ = registration_count_;
  const std::vector<int>& shape = shape_index_;
  kept_shape_ = filter_.x()(shape);
  kept_shape_cov_ = filter_.P()(shape, shape);
  // Frozen: the shape is a known constant from now on, uncorrelated with the rest.
  Eigen::MatrixXd keep = kept_shape_cov_;
  filter_.P()(shape, Eigen::all).setZero();
  filter_.P()(Eigen::all, shape).setZero();
  filter_.P()(shape, shape) = keep;
}

KernelResult FaceKernel::result(double rms_px, const Eigen::Matrix2Xd& projected) const {
  const StateLayout& L = projection_.layout();
  const Eigen::VectorXd& x = filter_.x();
  const Eigen::MatrixXd& P = filter_.P();
  KernelResult r;
  r.tracking = true;
  r.shape_registered = registered_;
  r.rms_residual_px = rms_px;
  // The reported head frame is the model's turned by the source's level reference.
  const double fitted_yaw = x[L.rotation()];
  const double fade = level_fades_with_yaw_ ? std::pow(std::cos(fitted_yaw), 2) : 1.0;
  const double level_deg = fade * (level_pitch_deg_ + (level_gain_ != 0 ? level_gain_ * pitch_from_line_of_sight() / kDeg : 0.0));
  const Eigen::Matrix3d reported =
      head_rotation(x.segment<3>(L.rotation())) * Eigen::AngleAxisd(level_deg * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d ypr = level_deg == 0 ? Eigen::Vector3d(x.segment<3>(L.rotation())) : yaw_pitch_roll_from(reported);
  r.rotation_deg = ypr / kDeg;
  r.translation_mm = x.segment<3>(L.translation());
  for (int k = 0; k < 3; ++k) {
    r.rotation_std_deg[k] = std::sqrt(std::max(0.0, P(L.rotation() + k, L.rotation() + k))) / kDeg;
    r.translation_std_mm[k] = std::sqrt(std::max(0.0, P(L.translation() + k, L.translation() + k)));
  }
  r.rotation_std_deg[1] *= std::fabs(1.0 - level_gain_ * fade);
  Eigen::Quaterniond q(reported);
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  r.quaternion = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());

  auto est = [&](int i) { return x[L.animation() + i]; };
  auto var = [&](int i, int j) { return P(L.animation() + i, L.animation() + j); };
  auto set = [&](int au, int i) {
    r.au[static_cast<size_t>(au)] = est(i);
    r.au_std[static_cast<size_t>(au)] = std::sqrt(std::max(0.0, var(i, i)));
  };
  set(kAuUpperLipRaiser, kAnimUpperLipRaiser);
  set(kAuJawDrop, kAnimJawDrop);
  set(kAuLipStretcher, kAnimLipStretcher);
  set(kAuBrowLowerer, kAnimBrowLowerer);
  set(kAuLipCornerDepressor, kAnimLipCornerDepressor);
  set(kAuOuterBrowRaiser, kAnimOuterBrowRaiser);
  set(kAuNoseWrinkler, kAnimNoseWrinkler);
  set(kAuLipPresser, kAnimLipPresser);
  set(kAuUpperLidRaiser, kAnimUpperLidRaiser);
  // The closures are the lids' net closure, not the closure units: the fit can
  // raise a closure unit and the upper lid raiser together and leave the lids
  // open, and an avatar's blink must follow the lids (FaceBasis).
  const auto a = x.segment(L.animation(), L.animation_count);
  const auto P_aa = P.block(L.animation(), L.animation(), L.animation_count, L.animation_count);
  auto set_combination = [&](int au, const Eigen::RowVectorXd& w) {
    r.au[static_cast<size_t>(au)] = w.dot(a);
    r.au_std[static_cast<size_t>(au)] = std::sqrt(std::max(0.0, (w * P_aa * w.transpose())(0, 0)));
  };
  const Eigen::RowVectorXd& left = basis_.lid_closure_weights(0);
  const Eigen::RowVectorXd& right = basis_.lid_closure_weights(1);
  set_combination(kAuLeftEyeClosed, left);
  set_combination(kAuRightEyeClosed, right);
  set_combination(kAuEyesClosed, 0.5 * (left + right));  // both eyes: the mean (AUV6 is their sum)
  // AUV7 (lid tightener) cannot be told from eye closure + upper lid raiser
  // with 68 landmarks: not measured, so 0 with the prior's uncertainty.
  r.au[kAuLidTightener] = 0;
  r.au_std[kAuLidTightener] = config_.animation_prior_std;

  // Metric measures on the fitted model (Table 3 measures, in mm).
  Eigen::VectorXd at_origin = x;
  at_origin.segment<3>(L.rotation()).setZero();
  at_origin.segment<3>(L.translation()).setZero();
  const Eigen::Matrix3Xd mm = projection_.camera_landmarks(at_origin, false);  // the physical corners
  const MeasureLandmarks ml;
  auto eyelid = [&](const Eigen::Matrix3Xd& points, const std::array<std::array<int, 2>, 2>& pairs) {
    return 0.5 * (distance(points, pairs[0][0], pairs[0][1]) + distance(points, pairs[1][0], pairs[1][1]));
  };
  r.eyelid_mm[0] = eyelid(mm, ml.left_eye_pairs);
  r.eyelid_mm[1] = eyelid(mm, ml.right_eye_pairs);
  // The same face with every animation unit at 0: the opening a closure of 0 means.
  Eigen::VectorXd neutral = at_origin;
  neutral.segment(L.animation(), L.animation_count).setZero();
  const Eigen::Matrix3Xd open = projection_.camera_landmarks(neutral, false);
  r.neutral_eyelid_mm[0] = eyelid(open, ml.left_eye_pairs);
  r.neutral_eyelid_mm[1] = eyelid(open, ml.right_eye_pairs);
  r.mouth_width_mm = distance(mm, ml.mouth_corners[0], ml.mouth_corners[1]);
  r.mouth_height_mm = distance(mm, ml.inner_lip_middle[0], ml.inner_lip_middle[1]);
  r.projected_landmarks = projected;
  return r;
}

bool FaceKernel::projected_mesh(std::vector<cv::Point2f>& vertices, std::vector<cv::Vec3i>& triangles) const {
  if (!tracking_) return false;
  const StateLayout& L = projection_.layout();
  const Eigen::VectorXd& x = filter_.x();
  const Eigen::Matrix3Xd mesh = basis_.mesh(x.segment(L.shape(), L.shape_count), x.segment(L.animation(), L.animation_count));
  const Eigen::Matrix2Xd uv = project_points(projection_.to_camera(x, mesh), camera_);
  vertices.resize(static_cast<size_t>(uv.cols()));
  for (Eigen::Index i = 0; i < uv.cols(); ++i)
    vertices[static_cast<size_t>(i)] = cv::Point2f(static_cast<float>(uv(0, i)), static_cast<float>(uv(1, i)));
  triangles.clear();
  for (const auto& f : basis_.model().faces) triangles.emplace_back(f[0], f[1], f[2]);
  return true;
}

}  // namespace ft

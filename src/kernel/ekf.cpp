#include "kernel/ekf.h"

#include <Eigen/Cholesky>

namespace ft {

void BlockKalmanFilter::reset(const Eigen::VectorXd& x, const Eigen::MatrixXd& P) {
  x_ = x;
  P_ = P;
}

void BlockKalmanFilter::predict(const Eigen::MatrixXd& F, const Eigen::MatrixXd& Q, const Eigen::VectorXd& alpha) {
  x_ = F * x_;
  const Eigen::VectorXd a = alpha.cwiseSqrt();
  P_ = a.asDiagonal() * (F * P_ * F.transpose()) * a.asDiagonal();
  P_ += Q;
  P_ = 0.5 * (P_ + P_.transpose());
}

bool BlockKalmanFilter::update(const std::vector<int>& block, const Eigen::VectorXd& residual,
                               const Eigen::MatrixXd& H, const Eigen::VectorXd& noise_variance) {
  const Eigen::Index b = static_cast<Eigen::Index>(block.size());
  if (residual.size() == 0 || !residual.allFinite() || !H.allFinite() || !noise_variance.allFinite()) return false;
  const Eigen::MatrixXd P_bb = P_(block, block);
  // K = P H^T (H P H^T + R)^-1, computed in information form, which needs only
  // b x b solves (b <= 16) instead of an m x m one (m up to 136):
  //   K = (P^-1 + H^T R^-1 H)^-1 H^T R^-1
  const Eigen::VectorXd inv_r = noise_variance.cwiseInverse();
  const Eigen::MatrixXd Ht_Rinv = H.transpose() * inv_r.asDiagonal();
  Eigen::LDLT<Eigen::MatrixXd> prior(P_bb);
  if (prior.info() != Eigen::Success) return false;
  const Eigen::MatrixXd info = prior.solve(Eigen::MatrixXd::Identity(b, b)) + Ht_Rinv * H;
  Eigen::LDLT<Eigen::MatrixXd> posterior(info);
  if (posterior.info() != Eigen::Success) return false;
  const Eigen::MatrixXd K = posterior.solve(Ht_Rinv);
  const Eigen::VectorXd dx = K * residual;
  if (!dx.allFinite() || !K.allFinite()) return false;

  const Eigen::MatrixXd I_KH = Eigen::MatrixXd::Identity(b, b) - K * H;
  const Eigen::MatrixXd joseph = I_KH * P_bb * I_KH.transpose() + K * noise_variance.asDiagonal() * K.transpose();
  // Cross covariance of the block with the rest of the state: (I - KH) P_B*.
  const Eigen::MatrixXd rows = I_KH * P_(block, Eigen::all);
  P_(block, Eigen::all) = rows;
  P_(Eigen::all, block) = rows.transpose();
  P_(block, block) = 0.5 * (joseph + joseph.transpose());
  x_(block) += dx;
  return true;
}

}  // namespace ft

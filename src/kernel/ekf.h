// ft::BlockKalmanFilter - the Extended Kalman Filter of the paper (eq. 14-17),
// with the update restricted to one block of the state at a time (Section 4's
// alternating pose -> shape -> animation strategy).
//
// Represents: the state mean x and covariance P.
//   predict: x <- F x,  P <- A F P F^T A + Q,  A = diag(sqrt(alpha_i))
//            (eq. 14-15c; F = I for the zero-order model, alpha the fading-memory
//            factor, per state so that a frozen block does not fade)
//   update on block B (a set of state indices) with linearised measurements
//            residual v = z - h(x), Jacobian H (rows = measurements), noise R (diagonal):
//            K = P_BB H_B^T (H_B P_BB H_B^T + R)^-1        (eq. 16a)
//            x_B <- x_B + K v                               (eq. 17)
//            P_BB <- (I - K H_B) P_BB (I - K H_B)^T + K R K^T   (Joseph form, eq. 16c)
//            P_BO <- (I - K H_B) P_BO (cross terms with the other blocks)
//   The other blocks are held fixed during a block's update.
// Requires: P symmetric positive definite, R > 0, finite inputs.
// Promises: P stays symmetric; update() returns false (and changes nothing)
// when the numbers are not finite.
// Thread safety: none; one owner.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace ft {

class BlockKalmanFilter {
 public:
  void reset(const Eigen::VectorXd& x, const Eigen::MatrixXd& P);
  void predict(const Eigen::MatrixXd& F, const Eigen::MatrixXd& Q, const Eigen::VectorXd& alpha);
  // H_block: one column per entry of `block`, in that order.
  bool update(const std::vector<int>& block, const Eigen::VectorXd& residual, const Eigen::MatrixXd& H_block,
              const Eigen::VectorXd& noise_variance);

  const Eigen::VectorXd& x() const { return x_; }
  Eigen::VectorXd& x() { return x_; }
  const Eigen::MatrixXd& P() const { return P_; }
  Eigen::MatrixXd& P() { return P_; }

 private:
  Eigen::VectorXd x_;
  Eigen::MatrixXd P_;
};

}  // namespace ft

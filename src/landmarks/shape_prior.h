// ShapePrior - the shapes faces take, as a statistical shape model that pulls a
// fitted shape towards them.
//
// Represents: the mean and principal modes v_k (variance var_k) of annotated
// shapes, each similarity-aligned to the mean, and one shrink factor per mode,
// w_k = var_k / (var_k + noise^2): the least-squares (Wiener) estimate of a
// shape seen through isotropic landmark noise of standard deviation `noise`
// (given as a fraction of the mean's inter-ocular distance). apply(s) aligns s
// to the mean, keeps w_k of its deviation along each mode and maps it back.
// Why: the cascade's error has a part along directions annotated shapes hardly
// ever take; the truth has little there, so shrinking them removes error
// (docs/landmarks.md, "Shape prior": -0.09 points of mean NME over five folds).
// Photos rarely catch a blink (46 of the 2012 training faces have both eyes
// shut) and video does: a prior of photos alone shrinks a closing lid back open
// (docs/landmarks.md, "Shape prior"), so the trainer fits it on the faces plus
// their with_shut_eye_copies().
// Requires: fit() at least 2 finite shapes and 0 < noise; from_parts() a mean
// of 136 values, modes K x 136 and K shrink factors in [0, 1].
// Promises: an empty prior returns its input unchanged; apply() of a finite
// shape is finite; the filter is symmetric, with eigenvalues w_k.
// Thread safety: immutable after construction; apply() is reentrant.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "landmarks/shape.h"

namespace ft {

// The shapes, then for each a copy with both eyes shut and one with one eye
// shut (the subject's left eye for odd positions, the right for even): each
// upper and lower lid point of the shut eye moved to a quarter of the way from
// the lower lid to the upper, where annotators put a closed lid.
std::vector<Shape> with_shut_eye_copies(const std::vector<Shape>& shapes);

class ShapePrior {
 public:
  using Modes = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  ShapePrior() = default;  // empty: apply() is the identity
  static ShapePrior fit(const std::vector<Shape>& shapes, float noise_iod);
  // Throws ft::Error(Status::kBadModel) naming what is inconsistent.
  static ShapePrior from_parts(const Eigen::VectorXf& mean, const Modes& modes, const Eigen::VectorXf& shrink);

  bool empty() const { return shrink_.size() == 0; }
  Shape apply(const Shape& s) const;
  // How far each point of s is from where the mean puts it, counting only s's
  // deviation along the `modes` largest modes: displacements in s's own image
  // frame (the mean aligned to s), all zero for an empty prior, modes <= 0 or an
  // s that cannot be aligned (not finite, collapsed).
  Shape largest_modes_offset(const Shape& s, int modes) const;

  const Eigen::VectorXf& mean() const { return mean_; }
  const Modes& modes() const { return modes_; }
  const Eigen::VectorXf& shrink() const { return shrink_; }

 private:
  void build_filter();
  // s similarity-aligned to the mean (to_mean) and its deviation from it; false
  // when s cannot be aligned (not finite, collapsed, or a degenerate fit).
  bool aligned_deviation(const Shape& s, Similarity& to_mean, float* deviation) const;

  Eigen::VectorXf mean_;   // 136, the aligned shapes' mean
  Modes modes_;            // K x 136, orthonormal rows
  Eigen::VectorXf shrink_; // K
  Shape mean_shape_{};
  // modes^T diag(shrink) modes, 136 x 136 (symmetric), streamed by the hot
  // loops' accumulate_linear: Eigen's product without AVX2 took about 7 us of
  // the 0.24 ms a cascade costs.
  Modes filter_;
};

}  // namespace ft

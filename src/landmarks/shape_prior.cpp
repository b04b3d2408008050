#include "landmarks/shape_prior.h"

#include <cmath>

#include <Eigen/Eigenvalues>

#include "common/error.h"
#include "landmarks/hot_loops.h"

namespace ft {

namespace {

constexpr int kDims = 2 * kShapePoints;

Shape shape_of(const Eigen::VectorXf& v) {
  Shape s;
  as_vector(s) = v;
  return s;
}

void shut(Shape& s, const EyeLandmarks& eye) {
  for (const auto& pair : eye.lids) {
    const cv::Point2f closed = s[pair[1]] + 0.25f * (s[pair[0]] - s[pair[1]]);
    s[pair[0]] = s[pair[1]] = closed;
  }
}

}  // namespace

std::vector<Shape> with_shut_eye_copies(const std::vector<Shape>& shapes) {
  std::vector<Shape> out = shapes;
  out.reserve(3 * shapes.size());
  for (size_t i = 0; i < shapes.size(); ++i) {
    Shape both = shapes[i], one = shapes[i];
    shut(both, kEyes[0]);
    shut(both, kEyes[1]);
    shut(one, kEyes[i % 2 == 1 ? 1 : 0]);
    out.push_back(both);
    out.push_back(one);
  }
  return out;
}

ShapePrior ShapePrior::fit(const std::vector<Shape>& shapes, float noise_iod) {
  if (shapes.size() < 2) throw Error(Status::kInvalidArgument, "a shape prior needs at least 2 shapes");
  if (!(noise_iod > 0.0f)) throw Error(Status::kInvalidArgument, "the shape prior's noise must be > 0");
  for (const Shape& s : shapes)
    if (!is_finite(s)) throw Error(Status::kInvalidArgument, "a shape for the shape prior is not finite");
  // In the frame of the shapes' mean at unit inter-ocular distance, so the
  // noise is noise_iod itself.
  const Shape target = generalised_procrustes_mean(shapes, 1.0f);
  std::vector<Eigen::VectorXd> aligned;
  aligned.reserve(shapes.size());
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(kDims);
  for (const Shape& s : shapes) {
    aligned.push_back(as_vector(transform(estimate_similarity(s, target), s)).cast<double>());
    mean += aligned.back();
  }
  mean /= static_cast<double>(shapes.size());
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(kDims, kDims);
  for (const auto& a : aligned) cov.noalias() += (a - mean) * (a - mean).transpose();
  cov /= static_cast<double>(shapes.size());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
  const double noise = noise_iod * inter_ocular(shape_of(mean.cast<float>()));
  Modes modes(kDims, kDims);
  Eigen::VectorXf shrink(kDims);
  for (int k = 0; k < kDims; ++k) {  // largest variance first
    const int j = kDims - 1 - k;
    const double var = std::max(0.0, eig.eigenvalues()[j]);
    modes.row(k) = eig.eigenvectors().col(j).transpose().cast<float>();
    shrink[k] = static_cast<float>(var / (var + noise * noise));
  }
  return from_parts(mean.cast<float>(), modes, shrink);
}

ShapePrior ShapePrior::from_parts(const Eigen::VectorXf& mean, const Modes& modes, const Eigen::VectorXf& shrink) {
  if (mean.size() != kDims || modes.cols() != kDims || modes.rows() != shrink.size() || shrink.size() > kDims)
    throw Error(Status::kBadModel, "shape prior: inconsistent sizes of mean, modes and shrink factors");
  if (!mean.allFinite() || !modes.allFinite() || !shrink.allFinite() || (shrink.size() > 0 &&
      (shrink.minCoeff() < 0.0f || shrink.maxCoeff() > 1.0f)))
    throw Error(Status::kBadModel, "shape prior: values not finite or shrink factors outside 0..1");
  if (shrink.size() > 0 && !(inter_ocular(shape_of(mean)) > 0.0f))
    throw Error(Status::kBadModel, "shape prior: the mean shape has no inter-ocular distance");
  ShapePrior p;
  p.mean_ = mean;
  p.modes_ = modes;
  p.shrink_ = shrink;
  p.build_filter();
  return p;
}

void ShapePrior::build_filter() {
  mean_shape_ = shape_of(mean_);
  filter_ = modes_.transpose() * shrink_.asDiagonal() * modes_;
}

bool ShapePrior::aligned_deviation(const Shape& s, Similarity& to_mean, float* deviation) const {
  if (empty() || !is_finite(s)) return false;
  const cv::Rect2f extent = bounding_box(s);
  if (extent.width + extent.height < 1e-3f) return false;  // a collapsed shape: nothing to align
  to_mean = estimate_similarity(s, mean_shape_);
  const float scale = to_mean.scale();
  if (!(std::isfinite(scale) && scale > 0.0f)) return false;
  Eigen::Map<Eigen::VectorXf>(deviation, kDims) = as_vector(transform(to_mean, s)) - mean_;
  return true;
}

Shape ShapePrior::largest_modes_offset(const Shape& s, int modes) const {
  Shape offset{};
  Similarity to_mean;
  float deviation[kDims];
  if (modes <= 0 || !aligned_deviation(s, to_mean, deviation)) return offset;
  const auto top = modes_.topRows(std::min<Eigen::Index>(modes, modes_.rows()));
  Shape kept;
  as_vector(kept) = mean_ + top.transpose() * (top * Eigen::Map<const Eigen::VectorXf>(deviation, kDims));
  const Similarity back = to_mean.inverse();
  const Shape moved = transform(back, kept), at_mean = transform(back, mean_shape_);
  for (int i = 0; i < kShapePoints; ++i) offset[static_cast<size_t>(i)] = moved[static_cast<size_t>(i)] - at_mean[static_cast<size_t>(i)];
  return offset;
}

Shape ShapePrior::apply(const Shape& s) const {
  Similarity to_mean;
  float deviation[kDims];
  if (!aligned_deviation(s, to_mean, deviation)) return s;
  Shape pulled;
  as_vector(pulled) = mean_;
  accumulate_linear(deviation, filter_.data(), kDims, kDims, &pulled[0].x);
  return transform(to_mean.inverse(), pulled);
}

}  // namespace ft

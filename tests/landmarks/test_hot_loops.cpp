// The hot loops (projection onto the PCA basis, the linear update) against
// plain Eigen products, on the blocked path (dims a multiple of 8, pairs of
// points; with AVX-512 dims a multiple of 16, groups of eight and four) and the general
// one (other dims, the last points), and the update from half-float weights
// against the product with the same weights as floats. ctest runs them on each
// set of loops the CPU has (.portable_loops, .avx2_loops).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "landmarks/hot_loops.h"

namespace {

using RowMat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

void expect_projection_matches(int points, int length, int dims) {
  RowMat descriptors = RowMat::Random(points, length);
  Eigen::RowVectorXf mean = Eigen::RowVectorXf::Random(length);
  RowMat basis_t = RowMat::Random(length, dims);
  RowMat phi(points, dims);
  ft::project_rows(descriptors.data(), mean.data(), basis_t.data(), points, length, dims, phi.data());
  RowMat expected = (descriptors.rowwise() - mean) * basis_t;
  EXPECT_LT((phi - expected).cwiseAbs().maxCoeff(), 1e-3f) << points << " points, dims " << dims;
}

TEST(HotLoops, ProjectionMatchesTheMatrixProduct) {
  expect_projection_matches(68, 128, 32);  // the shipped models: blocked path
  expect_projection_matches(67, 128, 64);  // blocked pairs plus an odd last point
  expect_projection_matches(68, 128, 24);  // blocked, a 24-output block
  expect_projection_matches(68, 128, 40);  // blocked, 32 then 8
  expect_projection_matches(68, 128, 20);  // general path (not a multiple of 8)
  expect_projection_matches(1, 16, 32);
  expect_projection_matches(66, 128, 48);  // AVX-512: groups of eight, 32 then 16 outputs; two points left
  expect_projection_matches(76, 128, 32);  // AVX-512: nine groups of eight, then one of four
  expect_projection_matches(3, 128, 32);   // fewer points than a group of four
}

// A model stage keeps the mean's projection (SdmStage::pca_offset); projecting
// with it gives what project_rows gives, bit for bit.
TEST(HotLoops, ProjectionFromAKeptOffsetIsTheSame) {
  for (int dims : {32, 48, 20}) {
    RowMat descriptors = RowMat::Random(68, 128);
    Eigen::RowVectorXf mean = Eigen::RowVectorXf::Random(128);
    RowMat basis_t = RowMat::Random(128, dims);
    Eigen::RowVectorXf offset(dims);
    ft::mean_projection(mean.data(), basis_t.data(), 128, dims, offset.data());
    EXPECT_LT((offset - mean * basis_t).cwiseAbs().maxCoeff(), 1e-3f);
    RowMat direct(68, dims), kept(68, dims);
    ft::project_rows(descriptors.data(), mean.data(), basis_t.data(), 68, 128, dims, direct.data());
    ft::project_rows_offset(descriptors.data(), offset.data(), basis_t.data(), 68, 128, dims, kept.data());
    EXPECT_EQ(direct, kept) << "dims " << dims;
  }
}

TEST(HotLoops, LinearUpdateAddsTheProduct) {
  // Output widths of the shipped models (rank 40 or 64, 136 coordinates) and
  // ones that leave 8-wide and single-column tails.
  for (int outputs : {40, 64, 136, 13, 3}) {
    for (int features : {2176, 7, 1}) {
      Eigen::RowVectorXf phi = Eigen::RowVectorXf::Random(features);
      RowMat weights = RowMat::Random(features, outputs);
      Eigen::RowVectorXf out = Eigen::RowVectorXf::Random(outputs);
      Eigen::RowVectorXf expected = out + phi * weights;
      ft::accumulate_linear(phi.data(), weights.data(), features, outputs, out.data());
      EXPECT_LT((out - expected).cwiseAbs().maxCoeff(), 1e-2f) << features << " features, " << outputs << " outputs";
    }
  }
}

TEST(HotLoops, HalfWeightUpdateAddsTheProductOfTheRoundedWeights) {
  for (int outputs : {40, 64, 136, 13, 3}) {
    for (int features : {2176, 7, 1}) {
      Eigen::RowVectorXf phi = Eigen::RowVectorXf::Random(features);
      RowMat weights = RowMat::Random(features, outputs);
      cv::Mat halves;
      cv::Mat(features, outputs, CV_32F, weights.data()).convertTo(halves, CV_16F);
      cv::Mat rounded(features, outputs, CV_32F, weights.data());  // the floats now hold the halves' values
      halves.convertTo(rounded, CV_32F);
      Eigen::RowVectorXf out = Eigen::RowVectorXf::Random(outputs);
      Eigen::RowVectorXf expected = out + phi * weights;
      ft::accumulate_linear_half(phi.data(), halves.ptr<uint16_t>(), weights.data(), features, outputs, out.data());
      // Float summation error only (the unrounded weights would be ~1e-2 off).
      EXPECT_LT((out - expected).cwiseAbs().maxCoeff(), 1e-3f) << features << " features, " << outputs << " outputs";
    }
  }
}

}  // namespace

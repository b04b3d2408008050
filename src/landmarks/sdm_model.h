// SdmModel - a trained landmark model and its file format (.ftlm).
//
// Represents: everything inference needs. The normalised face frame; the mapping
// from a detector box to the starting shape (box_shape, fitted on the boxes the
// detector gave on the training faces); T stages, each a shared PCA projection
// of the per-point 128-value descriptor (whitened, to `dims` values) followed by
// the linear update delta = W [phi; 1] of the normalised shape (paper eq. 2-3);
// the update is reduced-rank: W = weights * out_basis, rank r << 136 (shape
// updates live in a low-dimensional space), which keeps the model small and
// each stage's weights in cache; optionally a detection lead (a stage on a few of
// the points, on a coarse canvas, that places a detector box's start before the
// cascade restarts: SdmRegressor::fit_restarted); the confidence classifier on
// the last stage's features; the per-landmark
// residual standard deviation measured on held-out faces; the shape prior
// applied to the cascade's final shape (ShapePrior; empty = none), and, if
// prior_every_stage, also to each stage's output before the next stage (the
// stages were then trained on such inputs); free-form metadata.
//
// File layout (little-endian): "FTLM" | u32 version | u64 payload bytes |
// u64 FNV-1a checksum of the payload | payload. load_model() refuses a missing
// file (Status::kNotFound), and a truncated file, wrong magic, unknown version,
// bad checksum or inconsistent/non-finite contents (Status::kBadModel), each with
// a message naming the file and the problem. save_model() writes a temporary
// file and renames it into place.
// Thread safety: a loaded model is immutable and can be shared by threads.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "landmarks/shape.h"
#include "landmarks/shape_features.h"
#include "landmarks/shape_prior.h"

namespace ft {

// Version 2 added each stage's descriptor normalisation, version 3 the shape
// prior, version 4 where it applies (prior_every_stage), version 5 the
// detection lead; older files (all kSift, no prior, the prior on the final
// shape only, no detection lead) still load.
constexpr uint32_t kModelVersion = 5;
constexpr uint32_t kOldestModelVersion = 1;
constexpr const char* kDefaultLandmarkModel = "landmarks68.ftlm";
// The bundled model for turned heads (one view: kProfileCascadeView; docs/landmarks.md, "Turned heads").
constexpr const char* kDefaultProfileModel = "landmarks68_profile.ftlm";

struct SdmStage {
  int cell = 4;                                   // descriptor cell size, canvas pixels
  DescriptorNorm norm = DescriptorNorm::kSift;    // how the stage's descriptors are normalised
  FaceFrame frame;                                // this stage's canvas (coarse stages use a smaller one)
  Eigen::VectorXf pca_mean;                       // kDescriptorSize
  // pca_mean projected through pca_basis (hot_loops.h, mean_projection): what
  // every projection subtracts, derived once with the PCA (set_pca_offset()),
  // not stored in the file.
  Eigen::VectorXf pca_offset;
  // Both stored input-major (the layout the hot loops stream through).
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> pca_basis;  // 128 x dims
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> weights;    // (68 * dims) x rank
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> out_basis;  // rank x 136
  Eigen::VectorXf bias;                           // 136
  // `weights` as IEEE half floats, what the AVX2 update streams (hot_loops.h,
  // accumulate_linear_half); filled by pack_half_weights(), not stored in the file.
  std::vector<uint16_t> weights_half;
  // The landmarks the stage describes, ascending (a detection lead's few);
  // empty: all kShapePoints. Its update still moves every point.
  std::vector<int> points;

  int point_count() const { return points.empty() ? kShapePoints : static_cast<int>(points.size()); }
  int dims() const { return static_cast<int>(pca_basis.cols()); }
  int feature_size() const { return point_count() * dims(); }
  int rank() const { return static_cast<int>(out_basis.rows()); }
};

struct ConfidenceClassifier {
  Eigen::VectorXf weights;  // on the last stage's features
  float bias = 0.0f;
  float logistic_a = 1.0f, logistic_b = 0.0f;  // p = 1 / (1 + exp(-(a * score + b)))
};

struct SdmModel {
  std::vector<std::pair<std::string, std::string>> metadata;
  FaceFrame frame;                 // the finest stage's canvas: sets the prepared image's scale
  Shape box_shape;                 // start shape in detector-box units: (p - box.tl) / box.width
  std::string detector_cascade;    // cascade file name the box mapping was fitted with
  int detector_min_face_px = 60;
  std::vector<SdmStage> stages;
  std::optional<SdmStage> lead;    // the detection lead (version 5), if trained
  ConfidenceClassifier confidence;
  std::array<float, kShapePoints> residual_std_iod{};  // per axis, in inter-ocular distances
  ShapePrior shape_prior;          // applied to the final shape; empty in version 1-2 files
  bool prior_every_stage = false;  // also between stages (needs a prior; false before version 4)

  std::string meta(const std::string& key) const;
  void set_meta(const std::string& key, const std::string& value);
};

// Fills stage.weights_half from stage.weights; false (and weights_half empty)
// if a weight is beyond the half-float range (|w| > 65504), which no trained
// stage comes near.
bool pack_half_weights(SdmStage& stage);

// Fills stage.pca_offset from stage.pca_mean and stage.pca_basis.
void set_pca_offset(SdmStage& stage);

// `version` may name an older format, for facetrack builds that read only
// that one; contents it cannot hold (a kRootSift stage in version 1, a shape
// prior before version 3, prior_every_stage before version 4, a detection lead
// before version 5) are refused with
// Status::kUnsupported.
std::string serialize_model(const SdmModel& model, uint32_t version = kModelVersion);
SdmModel parse_model(const std::string& bytes, const std::string& name_for_errors);

SdmModel load_model(const std::string& path);
void save_model(const SdmModel& model, const std::string& path);

uint64_t fnv1a64(const char* data, size_t size);

}  // namespace ft

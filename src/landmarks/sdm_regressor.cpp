#include "landmarks/sdm_regressor.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "landmarks/hot_loops.h"

namespace ft {

void project_descriptors(const SdmStage& stage, const float* descriptors, float* phi) {
  if (stage.pca_offset.size() == stage.dims())
    project_rows_offset(descriptors, stage.pca_offset.data(), stage.pca_basis.data(), stage.point_count(),
                        kDescriptorSize, stage.dims(), phi);
  else  // a stage built in memory whose offset was never set (tests)
    project_rows(descriptors, stage.pca_mean.data(), stage.pca_basis.data(), stage.point_count(), kDescriptorSize,
                 stage.dims(), phi);
}

Shape apply_stage(const SdmStage& stage, const StageInput& input, const float* phi) {
  float reduced[2 * kShapePoints] = {};
  if (stage.weights_half.size() == static_cast<size_t>(stage.weights.size()))
    accumulate_linear_half(phi, stage.weights_half.data(), stage.weights.data(), stage.feature_size(), stage.rank(),
                           reduced);
  else  // a stage built in memory and never packed (tests)
    accumulate_linear(phi, stage.weights.data(), stage.feature_size(), stage.rank(), reduced);
  Shape moved = input.corners;
  as_vector(moved) += stage.bias;
  accumulate_linear(reduced, stage.out_basis.data(), stage.rank(), 2 * kShapePoints, &moved[0].x);
  return transform(input.to_canvas.inverse(), moved);
}

float confidence_of(const ConfidenceClassifier& c, const float* phi) {
  Eigen::Map<const Eigen::VectorXf> features(phi, c.weights.size());
  float score = c.weights.dot(features) + c.bias;
  float z = std::clamp(c.logistic_a * score + c.logistic_b, -30.0f, 30.0f);
  return 1.0f / (1.0f + std::exp(-z));
}

Shape shape_in_box(const Shape& box_shape, const cv::Rect2f& box) {
  Shape s;
  for (int i = 0; i < kShapePoints; ++i)
    s[i] = {box.x + box_shape[i].x * box.width, box.y + box_shape[i].y * box.width};
  return s;
}

Shape aligned_reference(const FaceFrame& frame, const Shape& previous) {
  return transform(estimate_similarity(frame.reference, previous), frame.reference);
}

Shape box_start_for(const SdmModel& model, const Shape& previous) {
  return transform(estimate_similarity(model.box_shape, previous), model.box_shape);
}

Shape between_stages(const SdmModel& model, bool next_follows, const Shape& s) {
  return model.prior_every_stage && next_follows ? model.shape_prior.apply(s) : s;
}

SdmRegressor::SdmRegressor(std::shared_ptr<const SdmModel> model) : model_(std::move(model)) {
  if (!model_ || model_->stages.empty()) throw Error(Status::kBadModel, "landmark model has no stages");
  int max_features = 0;
  for (const auto& s : model_->stages) max_features = std::max(max_features, s.feature_size());
  if (model_->lead) max_features = std::max(max_features, model_->lead->feature_size());
  descriptors_.resize(static_cast<size_t>(kShapePoints) * kDescriptorSize);
  phi_.resize(static_cast<size_t>(max_features));
}

FitResult SdmRegressor::fit(const cv::Mat& gray, const Shape& start) {
  FitResult r = run_stages(prepare_face(gray, start, model_->frame), start);
  r.shape = model_->shape_prior.apply(r.cascade_shape);
  return r;
}

FitResult SdmRegressor::fit_restarted(const cv::Mat& gray, const Shape& start, int lead_stages, bool model_lead) {
  if (lead_stages <= 0) return fit(gray, start);
  const size_t lead = std::min(static_cast<size_t>(lead_stages), model_->stages.size());
  // The restart's start lies within the detector's error of the box's start, well
  // inside the region prepared around it (a margin of 0.4 face sizes), so both
  // passes share it: one resampling of the face per box.
  const PreparedFace face = prepare_face(gray, start, model_->frame);
  const Shape placed = model_lead && model_->lead ? run_lead(face, start) : run_stages(face, start, 0, lead).cascade_shape;
  if (!is_finite(placed)) return fit(gray, start);
  FitResult r = run_stages(face, aligned_reference(model_->frame, placed));
  r.shape = model_->shape_prior.apply(r.cascade_shape);
  return r;
}

FitResult SdmRegressor::mirror_refine(const cv::Mat& gray, const FitResult& first, int stages) {
  if (!is_finite(first.shape)) return first;
  // The flipped view works in the prepared region's pixels: flipping the region
  // (not the whole image) is cheap, and a similarity cannot express the flip.
  PreparedFace face = prepare_face(gray, first.shape, model_->frame);
  cv::flip(face.image, flipped_storage_, 1);  // reuses the buffer when the size is unchanged
  const cv::Mat& flipped = flipped_storage_;
  PreparedFace mirrored{flipped, Similarity{}};
  const int width = flipped.cols;
  Shape local = mirror_shape(transform(face.image_to_local, first.shape), width);
  const int total = static_cast<int>(model_->stages.size());
  const size_t first_stage = static_cast<size_t>(total - std::clamp(stages, 1, total));
  // The whole cascade starts from the reference shape aligned to the first
  // view, as tracking mode does; later stages alone refine the mirrored shape itself.
  const Shape start = first_stage == 0 ? aligned_reference(model_->frame, local) : local;
  FitResult second = run_stages(mirrored, start, first_stage);
  Shape back = transform(face.image_to_local.inverse(), mirror_shape(second.cascade_shape, width));
  FitResult r;
  for (int i = 0; i < kShapePoints; ++i) r.cascade_shape[i] = 0.5f * (first.cascade_shape[i] + back[i]);
  r.shape = model_->shape_prior.apply(r.cascade_shape);
  r.confidence = std::min(first.confidence, second.confidence);
  return r;
}

Shape SdmRegressor::run_lead(const PreparedFace& face, const Shape& start) {
  const SdmStage& lead = *model_->lead;
  StageInput in = describe_shape(face, start, lead.frame, lead.cell, lead.norm, scratch_, descriptors_.data(), lead.points);
  project_descriptors(lead, descriptors_.data(), phi_.data());
  return apply_stage(lead, in, phi_.data());
}

FitResult SdmRegressor::run_stages(const PreparedFace& face, const Shape& start, size_t first_stage,
                                   size_t end_stage) {
  const SdmModel& m = *model_;
  FitResult r;
  r.shape = start;
  end_stage = std::min(end_stage, m.stages.size());
  for (size_t t = first_stage; t < end_stage; ++t) {
    const SdmStage& stage = m.stages[t];
    StageInput in = describe_shape(face, r.shape, stage.frame, stage.cell, stage.norm, scratch_, descriptors_.data());
    project_descriptors(stage, descriptors_.data(), phi_.data());
    r.shape = between_stages(m, t + 1 < m.stages.size(), apply_stage(stage, in, phi_.data()));
  }
  // phi_ still holds the last stage's features: the classifier's input (a
  // cascade stopped early has no confidence).
  r.confidence = end_stage == m.stages.size() ? confidence_of(m.confidence, phi_.data()) : 0.0f;
  r.cascade_shape = r.shape;
  return r;
}

}  // namespace ft

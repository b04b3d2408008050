// SdmRegressor - runs a trained cascade on one face: S_t = S_{t-1} + [phi, 1] W_t.
//
// Represents: inference with an SdmModel. fit() takes a start shape (from a
// detector box, or from the previous frame's shape in tracking mode), prepares
// the face region once, then runs every stage: describe the 68 points in the
// normalised frame, project each descriptor with the stage's PCA basis, apply
// the stage's linear update in the normalised frame and map back. The
// confidence is the calibrated linear classifier on the last stage's features.
// The model's shape prior (if any) is applied once to the final shape: after
// the cascade in fit(), after averaging the two views in mirror_refine(); with
// prior_every_stage also to each stage's output but the last's, in every view.
// Requires: a CV_8UC1 image and a finite start shape.
// Promises: a finite shape (the normalised update is bounded by the canvas),
// confidence in [0, 1].
// Thread safety: one fit() at a time per instance (it owns scratch buffers);
// the shared model is immutable, so one instance per thread is fine.
#pragma once

#include <memory>
#include <vector>

#include "landmarks/sdm_model.h"

namespace ft {

// Detection mode's lead stages (SdmRegressor::fit_restarted): the tracker's,
// the landmark commands' default and what `train --train-restart` trains for.
constexpr int kDetectionLeadStages = 1;

struct FitResult {
  Shape shape;          // the result: the cascade's shape with the model's shape prior applied
  Shape cascade_shape;  // before the prior (what views are averaged on)
  float confidence = 0.0f;
};

// The stage's features: the PCA projection of each point's descriptor (phi).
void project_descriptors(const SdmStage& stage, const float* descriptors, float* phi);

// The new shape (source image pixels) after applying the stage's update.
Shape apply_stage(const SdmStage& stage, const StageInput& input, const float* phi);

float confidence_of(const ConfidenceClassifier& c, const float* phi);

// Start shape for a detector box (the learned box -> shape mapping).
Shape shape_in_box(const Shape& box_shape, const cv::Rect2f& box);

// Tracking-mode start: the reference shape similarity-aligned to a previous shape.
Shape aligned_reference(const FaceFrame& frame, const Shape& previous);

// A detector-like start for a face already fitted: the model's box -> shape
// mapping (box_shape) similarity-aligned to the previous shape, i.e. the start
// a detector box on that face gives, without the detector's error.
Shape box_start_for(const SdmModel& model, const Shape& previous);

// A stage's output as the next stage sees it: pulled by the model's shape prior
// if the model applies it between stages and a next stage follows (the
// trainer's starts and fit() alike).
Shape between_stages(const SdmModel& model, bool next_follows, const Shape& s);

class SdmRegressor {
 public:
  explicit SdmRegressor(std::shared_ptr<const SdmModel> model);
  FitResult fit(const cv::Mat& gray, const Shape& start);
  // Detection mode's fit from a detector box's start: the model's detection
  // lead if it has one and `model_lead`, otherwise the cascade's first
  // `lead_stages` stages (clamped to 1..T), only place the face; then the whole
  // cascade runs again from the reference shape aligned to where they led, the
  // start tracking mode takes from a previous frame. lead_stages 0 or less:
  // fit() alone. The box's start is off in pose and size (the detector's error)
  // as well as in shape; one stage corrects the pose, and the cascade from the
  // aligned reference no longer carries the box start's shape error
  // (docs/landmarks.md, "Detection mode"). Only the similarity of the lead's
  // shape is used; the model's detection lead is not followed by the shape
  // prior (the first stage as the lead is, as between any two stages with
  // prior_every_stage). Both passes read the face region prepared once for the
  // box's start.
  FitResult fit_restarted(const cv::Mat& gray, const Shape& start, int lead_stages, bool model_lead = true);
  // The cascade once more on the face region flipped left-right, started from
  // `first` (a fit on this image, mirrored), and the two shapes averaged: two
  // views of the face whose errors are only partly shared. By default the
  // mirrored view runs the whole cascade from the reference shape aligned to
  // `first` (one fit()'s cost); with fewer `stages` (clamped to 1..T) only the
  // last ones, from `first`'s mirrored shape itself. The confidence is the
  // lower of the two.
  FitResult mirror_refine(const cv::Mat& gray, const FitResult& first, int stages = kAllStages);
  static constexpr int kAllStages = 1 << 20;
  const SdmModel& model() const { return *model_; }

 private:
  // Stages [first_stage, end_stage) of the cascade (end_stage clamped to T).
  FitResult run_stages(const PreparedFace& face, const Shape& start, size_t first_stage = 0,
                       size_t end_stage = kAllStages);

  // The model's detection lead from `start` (the model must have one).
  Shape run_lead(const PreparedFace& face, const Shape& start);

  std::shared_ptr<const SdmModel> model_;
  FeatureScratch scratch_;
  cv::Mat flipped_storage_;  // holds the mirrored view, reused between fits
  std::vector<float> descriptors_, phi_;
};

}  // namespace ft

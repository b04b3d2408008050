// The SDM trainer: fits an SdmModel on a directory of annotated faces.
//
// Represents: the paper's training (Sensors 2016, Section 2, eq. 1-6):
//  1. the detector runs on every training face; the box -> start-shape mapping
//     is the mean of the true shapes in the coordinates of the boxes it found;
//  2. every face and its mirror image get `augment` starts (eq. 1): the
//     detector's own box, boxes perturbed by the detector's measured error,
//     other faces' shapes in such boxes, and tracking-mode starts (the
//     reference shape aligned to the truth, with frame-to-frame motion);
//     optionally (small_starts > 0) also a copy of each face reduced to webcam
//     size (40-90 px between the outer eye corners) with small_starts starts,
//     and (shut_eye_starts > 0) that many more on each face whose annotation
//     shows an eye shut or nearly (eye_aspect < kShutEyeAspect): photos rarely
//     catch a blink (about 5% of the training faces), a blink click needs it
//     (with shut_eye_lids_only, each stage fits the other points' updates
//     without those starts); optionally (photometric_share > 0) a share of
//     the starts see their face region degraded like a webcam frame;
//  3. for each stage: a PCA basis of the descriptors, then the ridge regression
//     (eq. 3) of the normalised shape residual on [phi, 1], accumulating X^T X
//     in blocks; the starts move on by the learned update; optionally first the
//     detection lead, the same regression on a few points' descriptors on a
//     coarse canvas, from the first stage's starts (which it does not move);
//  4. the confidence classifier: least squares on the last stage's features of
//     starts that converged (label 1) or ended far off / on background (label
//     0), then a logistic calibration of its score;
//  5. optionally (shape_prior_noise > 0) the shape prior (ShapePrior) of the
//     annotated training faces as they are (not mirrored, not the webcam-size
//     copies) and their shut-eye copies (with_shut_eye_copies), fitted before
//     the stages: with prior_every_stage it pulls every stage's output before
//     the next stage trains on it, as inference then does;
//  6. the per-landmark residual standard deviation, and the NME, on the
//     held-out faces (every holdout_every-th face by name from holdout_offset,
//     never trained on; other offsets give the folds of a cross-validation).
// Requires: a readable directory of NAME.{jpg,png} + NAME.pts (68 points).
// Promises: deterministic for a given seed and thread count; throws ft::Error on
// unreadable images or malformed .pts files (naming the file).
// Thread safety: reentrant; uses `threads` worker threads internally.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "detect/face_detector.h"
#include "landmarks/sdm_model.h"

namespace ft {

// An eye whose lid gap is below this share of its width counts as shut for
// TrainOptions::shut_eye_starts (an open eye's is about 0.3).
constexpr float kShutEyeAspect = 0.15f;

struct TrainOptions {
  std::string data_dir;
  int stages = 5;
  int augment = 10;          // L: starts per face and per mirror image
  float lambda = 0.05f;      // ridge strength, relative to the sample count (features are whitened)
  int threads = 2;
  uint32_t seed = 1;
  int holdout_every = 10;    // 0 = train on every face, no held-out measurements
  int holdout_offset = 0;    // hold out faces offset, offset + holdout_every, ... (by name)
  int pca_dims = 32;
  int rank = 40;             // rank of each stage's update (<= 136)
  int small_starts = 0;      // starts on a webcam-size copy of each face (0 = no copies)
  int shut_eye_starts = 0;   // more starts on each full-size face with a shut eye (kShutEyeAspect)
  bool shut_eye_lids_only = false;  // those starts fit the lid points' updates only
  float small_iod_lo = 40.0f, small_iod_hi = 90.0f;  // the copies' outer-eye-corner distance, px
  std::vector<int> cells;    // descriptor cell size per stage (canvas px); empty = default schedule
  std::vector<float> iods;   // canvas scale per stage: inter-ocular distance in canvas px; empty = default
  DescriptorNorm descriptor_norm = DescriptorNorm::kSift;  // every stage's
  float shape_prior_noise = 0.0f;  // the prior's landmark noise, in inter-ocular distances; 0 = no prior
  bool prior_every_stage = false;  // also apply the prior to each stage's output (needs a prior)
  // Train the stages after detection mode's lead stages on what detection mode
  // hands them: the starts from a box are restarted there (the reference aligned
  // to their shape, the lead stages again), as SdmRegressor::fit_restarted does.
  bool train_restart = false;
  // Share of the starts (0-1) whose face region is degraded like a webcam frame
  // (blur, contrast, tone curve, noise, JPEG: photometric.h), drawn per start.
  float photometric_share = 0.0f;
  // Memory (MB) for keeping the starts' prepared face regions between the stages
  // that read them; beyond it a region is prepared again each time it is read.
  // The weights do not depend on it, only the time and the peak memory do.
  int region_cache_mb = 4096;
  // Ridge strength of the confidence classifier (on the last stage's inputs, not
  // whitened): 0.1 is what the bundled models were trained with.
  double confidence_ridge = 0.1;
  // If set, the confidence classifier reads only the points visible at this |yaw|
  // (degrees) with the nose to the image's left (visible_landmarks_at_yaw: the
  // one-view profile model's view); its weights for the hidden points are zero.
  // Beyond 60 degrees those points show hair or background on a well-fitted face.
  std::optional<float> confidence_yaw_deg;
  // If not empty, the faces whose name holds this text (e.g. turn-stills' "_t15"
  // copies) train the regression only: neither their starts nor their probes are
  // rows of the confidence classifier, which then learns from the other faces.
  std::string confidence_skip;
  // If not empty, the faces whose name holds this text (e.g. frontal_faces.py's
  // "zz_aflw_" faces) train the inner points only: each stage's updates of the jaw
  // outline and the brows (points 0-26) are fitted without their starts. Data sets
  // annotate those points by conventions of their own (AFLW2000-3D's re-annotation
  // against 300-W's), while the eyes, nose and mouth agree.
  std::string outline_skip;
  // If weighted_faces is not empty, the starts of the faces whose name holds it (and
  // their mirror images) weigh weighted_faces_weight (> 0) in every stage's ridge
  // regression and rank reduction, instead of 1: a data set's share of the fit set
  // without copying its faces (copies cost the trainer's memory; turned_heads.txt,
  // fifty-third and fifty-fourth rounds). A weight of 1 or a text naming no face
  // trains exactly the model trained without it.
  std::string weighted_faces;
  float weighted_faces_weight = 1.0f;
  // The detection lead (SdmModel::lead), if lead_points is not empty: a stage
  // on these landmarks (ascending, 0-based) on a canvas of lead_iod px between
  // the outer eye corners, cells of lead_cell px, trained on the first stage's
  // starts; detection mode then places a box's start with it instead of the
  // cascade's first stage (SdmRegressor::fit_restarted).
  std::vector<int> lead_points;
  float lead_iod = 16.0f;
  int lead_cell = 2;
  // Train on the faces as they are, without their mirror images (each face
  // gets a second copy with starts of its own instead): a model for one view
  // of a turned head (the profile model; docs/landmarks.md, "Turned heads").
  bool one_view = false;
  DetectorOptions detector;
  // A CnnFaceDetector model file: the box -> shape mapping is fitted to its
  // boxes instead of the cascade's (a profile model for the CNN's turned-head
  // search); empty = the cascade of `detector`.
  std::string cnn_detector;
  std::string detection_cache;  // optional file keeping the detector's boxes between runs
  std::string command_line;  // recorded in the model's metadata
  std::function<void(const std::string&)> log;      // one line per event
  std::function<void(int done, int total)> progress;  // within the current step
};

struct TrainReport {
  std::vector<float> stage_train_nme;  // mean NME of the training starts after each stage
  float start_train_nme = 0.0f;
  float holdout_nme = 0.0f;
  int holdout_faces = 0, holdout_missed = 0;
  double seconds = 0.0;
};

SdmModel train_sdm(const TrainOptions& options, TrainReport* report = nullptr);

// What TrainOptions::lead_points must be: landmark indices in 0..67, strictly
// ascending (an empty list is no lead).
bool valid_lead_points(const std::vector<int>& points);

// Default schedules, coarse to fine.
std::vector<int> default_cells(int stages);
std::vector<float> default_iods(int stages);

}  // namespace ft

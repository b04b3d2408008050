// ft::FaceBasis - Candide-3 as the linear face model of the paper's eq. 7,
//     b_m = g + S s + A a,
// evaluated at the whole mesh and at the 68 landmarks.
//
// Represents: the neutral shape g, the shape units S (all 14 Candide-3 SUs) and
// the animation units A the kernel estimates, dense, vertex-major
// (row 3*v + axis). The animation set is kAnimationCount units:
//   the Candide AUVs 0, 11, 2, 3, 14, 5, 8, 9, 10 and one closure unit per eye
//   built from the eyelid FAPs (19 + 21 left, 20 + 22 right), scaled so that 1
//   closes the lids exactly as AUV6 (eyes closed) does for both eyes.
// Candide's AUV6 (eyes closed) is the sum of the two eye closures and AUV7 (lid
// tightener) is a combination of them and AUV10 on the eyelids, so neither can
// be told apart from the 68 landmarks: they are not estimated (see
// FaceKernel for what is reported instead).
// Because the closure units and AUV10 (upper lid raiser) move the same lids in
// opposite directions, a fit can raise both and leave the lids where they were;
// lid_closure_weights() turns the units into the lids' net closure instead.
// The landmarks' neutral positions are learned from real faces
// (landmark_geometry.h) unless the caller asks for Candide's own; the units
// move them by the correspondence table's blends of the vertices' motion.
// Requires: a Candide-3 model with 113 vertices and the units above.
// Promises: throws ft::Error(Status::kBadModel) naming what is missing.
// Thread safety: immutable after construction.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "face3d/candide_model.h"
#include "face3d/correspondence.h"
#include "face3d/landmark_geometry.h"

namespace ft {

// Index of each estimated animation unit in the `a` vector.
enum AnimationIndex : int {
  kAnimUpperLipRaiser = 0,     // AUV0
  kAnimJawDrop = 1,            // AUV11
  kAnimLipStretcher = 2,       // AUV2
  kAnimBrowLowerer = 3,        // AUV3
  kAnimLipCornerDepressor = 4, // AUV14
  kAnimOuterBrowRaiser = 5,    // AUV5
  kAnimNoseWrinkler = 6,       // AUV8
  kAnimLipPresser = 7,         // AUV9
  kAnimUpperLidRaiser = 8,     // AUV10
  kAnimLeftEyeClosed = 9,      // FAP19 + FAP21
  kAnimRightEyeClosed = 10,    // FAP20 + FAP22
  kAnimationCount = 11
};

class FaceBasis {
 public:
  // neutral_landmarks: where the 68 landmarks sit on the neutral face (3 x 68,
  // model units; landmark_geometry.h); the default is the table learned from
  // real faces, an empty matrix Candide-3's own vertices (candide_landmarks).
  explicit FaceBasis(CandideModel model, const Eigen::Matrix3Xd& neutral_landmarks = shipped_neutral_landmarks());

  const CandideModel& model() const { return model_; }
  int shape_count() const { return static_cast<int>(shape_full_.cols()); }
  int animation_count() const { return kAnimationCount; }
  const std::vector<std::string>& animation_names() const { return animation_names_; }
  const std::vector<std::string>& shape_names() const { return shape_names_; }

  // Deformed mesh (3 x vertices) and landmarks (3 x 68), model units.
  Eigen::Matrix3Xd mesh(const Eigen::VectorXd& s, const Eigen::VectorXd& a) const;
  Eigen::Matrix3Xd landmarks(const Eigen::VectorXd& s, const Eigen::VectorXd& a) const;

  // Landmark-level basis: rows 3*i + axis for landmark i.
  const Eigen::VectorXd& landmark_mean() const { return mean_lm_; }
  const Eigen::MatrixXd& landmark_shape() const { return shape_lm_; }
  const Eigen::MatrixXd& landmark_animation() const { return anim_lm_; }

  // The lids' net closure of one eye (0: subject's left, 1: right) as a linear
  // function of the animation vector, closure = w . a: how far the units
  // together narrow the vertical gap between the eyelid landmarks
  // (MeasureLandmarks' pairs), in units of what that eye's closure unit alone
  // does at 1. So the closure unit alone reads as itself, 1 = shut, 0 = the
  // neutral gap, and below 0 = wider than neutral (the upper lid raiser counts
  // against it). Linear because the basis is, and independent of s.
  const Eigen::RowVectorXd& lid_closure_weights(int eye) const { return lid_closure_[eye == 0 ? 0 : 1]; }

  // The outer mouth corners (iBUG 48, 54) sit on a blend of Candide's lip
  // corner and inner corner vertices (correspondence.cpp). A view-dependent
  // shift dw of that blend weight moves corner j (0: iBUG 48, 1: iBUG 54) by
  // dw * (slide_mean + slide_shape s + slide_anim a), rows 3*j + axis.
  static constexpr std::array<int, 2> kMouthCorners = {{48, 54}};
  const Eigen::VectorXd& corner_slide_mean() const { return slide_mean_; }
  const Eigen::MatrixXd& corner_slide_shape() const { return slide_shape_; }
  const Eigen::MatrixXd& corner_slide_animation() const { return slide_anim_; }

  // Pupil centres (model units) and their derivative with respect to s (3 x ns).
  Eigen::Vector3d left_pupil(const Eigen::VectorXd& s) const { return pupil_l_ + pupil_l_s_ * s; }
  Eigen::Vector3d right_pupil(const Eigen::VectorXd& s) const { return pupil_r_ + pupil_r_s_ * s; }
  const Eigen::Matrix3Xd& left_pupil_shape() const { return pupil_l_s_; }
  const Eigen::Matrix3Xd& right_pupil_shape() const { return pupil_r_s_; }

 private:
  Eigen::VectorXd dense_unit(const DeformationUnit& unit) const;
  void add_animation(const std::string& name, const Eigen::VectorXd& column, int index);
  Eigen::MatrixXd landmark_rows(const Eigen::MatrixXd& full) const;
  Eigen::MatrixXd corner_slide_rows(const Eigen::MatrixXd& full) const;
  Eigen::RowVectorXd lid_gap_rows(const std::array<std::array<int, 2>, 2>& pairs) const;

  CandideModel model_;
  Eigen::VectorXd mean_full_;
  Eigen::MatrixXd shape_full_, anim_full_;
  Eigen::VectorXd mean_lm_;
  Eigen::MatrixXd shape_lm_, anim_lm_;
  Eigen::VectorXd slide_mean_;
  Eigen::MatrixXd slide_shape_, slide_anim_;
  std::array<Eigen::RowVectorXd, 2> lid_closure_;
  Eigen::Vector3d pupil_l_, pupil_r_;
  Eigen::Matrix3Xd pupil_l_s_, pupil_r_s_;
  std::vector<std::string> animation_names_, shape_names_;
};

}  // namespace ft

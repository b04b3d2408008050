#include "face3d/face_basis.h"

#include "common/error.h"

namespace ft {

namespace {

constexpr int kCandide3Vertices = 113;

// Mean of the listed vertices' rows of a vertex-major matrix.
Eigen::MatrixXd vertex_mean(const Eigen::MatrixXd& full, const std::array<int, 4>& vertices) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(3, full.cols());
  for (int v : vertices) m += full.middleRows(3 * v, 3);
  return m / static_cast<double>(vertices.size());
}

}  // namespace

FaceBasis::FaceBasis(CandideModel model, const Eigen::Matrix3Xd& neutral_landmarks) : model_(std::move(model)) {
  if (model_.vertex_count() != kCandide3Vertices)
    throw Error(Status::kBadModel, format("face model has %d vertices; the 68-point correspondence needs "
                                         "Candide-3 with %d", model_.vertex_count(), kCandide3Vertices));
  const int n = model_.vertex_count();
  mean_full_ = Eigen::Map<const Eigen::VectorXd>(model_.vertices.data(), 3 * n);

  shape_full_.resize(3 * n, static_cast<Eigen::Index>(model_.shape_units.size()));
  for (size_t i = 0; i < model_.shape_units.size(); ++i) {
    shape_full_.col(static_cast<Eigen::Index>(i)) = dense_unit(model_.shape_units[i]);
    shape_names_.push_back(model_.shape_units[i].name);
  }
  if (shape_full_.cols() == 0) throw Error(Status::kBadModel, "face model has no shape units");

  anim_full_.resize(3 * n, kAnimationCount);
  animation_names_.resize(kAnimationCount);
  const char* auvs[] = {"AUV0", "AUV11", "AUV2", "AUV3", "AUV14", "AUV5", "AUV8", "AUV9", "AUV10"};
  for (int i = 0; i < kAnimLeftEyeClosed; ++i) {
    const DeformationUnit& u = model_.animation_unit(auvs[i]);
    add_animation(u.name, dense_unit(u), i);
  }
  // AUV6 moves the upper lid centre (vertex 21/54) down by 0.062 and the lower
  // (22/55) up by 0.020: together they meet. The FAPs move those vertices by 1
  // per unit, so these weights make one eye's closure half of AUV6.
  const double upper = 0.062, lower = 0.020;
  add_animation("left eye closed (FAP19 + FAP21)",
                upper * dense_unit(model_.animation_unit("FAP19")) + lower * dense_unit(model_.animation_unit("FAP21")),
                kAnimLeftEyeClosed);
  add_animation("right eye closed (FAP20 + FAP22)",
                upper * dense_unit(model_.animation_unit("FAP20")) + lower * dense_unit(model_.animation_unit("FAP22")),
                kAnimRightEyeClosed);

  mean_lm_ = landmark_rows(mean_full_);
  if (neutral_landmarks.cols() != 0) {
    if (neutral_landmarks.cols() != kLandmarkCount || !neutral_landmarks.allFinite())
      throw Error(Status::kBadModel, format("landmark geometry: %d positions, expected %d finite ones",
                                           static_cast<int>(neutral_landmarks.cols()), kLandmarkCount));
    mean_lm_ = Eigen::Map<const Eigen::VectorXd>(neutral_landmarks.data(), 3 * kLandmarkCount);
  }
  shape_lm_ = landmark_rows(shape_full_);
  anim_lm_ = landmark_rows(anim_full_);
  slide_mean_ = corner_slide_rows(mean_full_);
  slide_shape_ = corner_slide_rows(shape_full_);
  slide_anim_ = corner_slide_rows(anim_full_);
  const MeasureLandmarks lids;
  const std::array<int, 2> closure_unit = {{kAnimLeftEyeClosed, kAnimRightEyeClosed}};
  const std::array<std::array<std::array<int, 2>, 2>, 2> pairs = {{lids.left_eye_pairs, lids.right_eye_pairs}};
  for (size_t eye = 0; eye < 2; ++eye) {
    const Eigen::RowVectorXd gap = lid_gap_rows(pairs[eye]);
    const double full = gap[closure_unit[eye]];
    if (!(full < 0))
      throw Error(Status::kBadModel, format("face model: the %s eye's closure unit does not narrow its lids",
                                           eye == 0 ? "left" : "right"));
    lid_closure_[eye] = gap / full;
  }
  Eigen::MatrixXd mean_as_matrix = mean_full_;
  pupil_l_ = vertex_mean(mean_as_matrix, left_pupil_vertices()).col(0);
  pupil_r_ = vertex_mean(mean_as_matrix, right_pupil_vertices()).col(0);
  pupil_l_s_ = vertex_mean(shape_full_, left_pupil_vertices());
  pupil_r_s_ = vertex_mean(shape_full_, right_pupil_vertices());
}

Eigen::VectorXd FaceBasis::dense_unit(const DeformationUnit& unit) const {
  Eigen::VectorXd column = Eigen::VectorXd::Zero(3 * model_.vertex_count());
  for (const auto& [vertex, d] : unit.displacements) column.segment<3>(3 * vertex) += d;
  return column;
}

void FaceBasis::add_animation(const std::string& name, const Eigen::VectorXd& column, int index) {
  anim_full_.col(index) = column;
  animation_names_[static_cast<size_t>(index)] = name;
}

Eigen::MatrixXd FaceBasis::landmark_rows(const Eigen::MatrixXd& full) const {
  Eigen::MatrixXd out(3 * kLandmarkCount, full.cols());
  const auto& table = ibug68_to_candide3();
  for (int i = 0; i < kLandmarkCount; ++i) {
    const LandmarkVertex& lv = table[static_cast<size_t>(i)];
    out.middleRows(3 * i, 3) = (1.0 - lv.w) * full.middleRows(3 * lv.a, 3) + lv.w * full.middleRows(3 * lv.b, 3);
  }
  return out;
}

Eigen::MatrixXd FaceBasis::corner_slide_rows(const Eigen::MatrixXd& full) const {
  Eigen::MatrixXd out(3 * kMouthCorners.size(), full.cols());
  for (size_t j = 0; j < kMouthCorners.size(); ++j) {
    const LandmarkVertex& lv = ibug68_to_candide3()[static_cast<size_t>(kMouthCorners[j])];
    out.middleRows(3 * static_cast<Eigen::Index>(j), 3) = full.middleRows(3 * lv.b, 3) - full.middleRows(3 * lv.a, 3);
  }
  return out;
}

// Per animation unit, the change of the mean vertical (model y) gap between the
// upper and lower lid landmarks of the pairs; negative = the lids come closer.
Eigen::RowVectorXd FaceBasis::lid_gap_rows(const std::array<std::array<int, 2>, 2>& pairs) const {
  Eigen::RowVectorXd gap = Eigen::RowVectorXd::Zero(anim_lm_.cols());
  for (const auto& [upper, lower] : pairs) gap += anim_lm_.row(3 * upper + 1) - anim_lm_.row(3 * lower + 1);
  return gap / static_cast<double>(pairs.size());
}

Eigen::Matrix3Xd FaceBasis::mesh(const Eigen::VectorXd& s, const Eigen::VectorXd& a) const {
  Eigen::VectorXd flat = mean_full_ + shape_full_ * s + anim_full_ * a;
  return Eigen::Map<const Eigen::Matrix3Xd>(flat.data(), 3, model_.vertex_count());
}

Eigen::Matrix3Xd FaceBasis::landmarks(const Eigen::VectorXd& s, const Eigen::VectorXd& a) const {
  Eigen::VectorXd flat = mean_lm_ + shape_lm_ * s + anim_lm_ * a;
  return Eigen::Map<const Eigen::Matrix3Xd>(flat.data(), 3, kLandmarkCount);
}

}  // namespace ft

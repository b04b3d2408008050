#include "face3d/landmark_geometry.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>

#include <Eigen/Dense>
#include <Eigen/SVD>

#include "common/error.h"
#include "face3d/correspondence.h"

namespace ft {

namespace {

constexpr int kFirstInner = 17;  // iBUG 0-16 are the jaw: silhouette points, left out of the fits

Eigen::Vector3d inner_centroid(const Eigen::Matrix3Xd& p) {
  return p.rightCols(kLandmarkCount - kFirstInner).rowwise().mean();
}

// The face turned back into its head frame, centred on its inner points and
// scaled to unit RMS size over them.
Eigen::Matrix3Xd normalised_head_frame(const PosedLandmarks3d& face) {
  Eigen::Matrix3Xd q = face.rotation.transpose() * face.points;
  q.colwise() -= inner_centroid(q);
  const double rms = std::sqrt(q.rightCols(kLandmarkCount - kFirstInner).colwise().squaredNorm().mean());
  return q / rms;
}

void check_face(const PosedLandmarks3d& f, size_t index) {
  const double orthogonality = (f.rotation.transpose() * f.rotation - Eigen::Matrix3d::Identity()).norm();
  if (f.points.cols() != kLandmarkCount || !f.points.allFinite() || !f.rotation.allFinite() || orthogonality > 1e-6 ||
      f.rotation.determinant() < 0)
    throw Error(Status::kInvalidArgument, format("learning face %zu: needs 68 finite points and a rotation", index));
}

// Least-squares weak-perspective fit of one face: annotated ~ scale * (R q)_xy + shift.
void fit_scale_shift(const Eigen::Matrix2Xd& projected, const Eigen::Matrix2Xd& annotated, double& scale,
                     Eigen::Vector2d& shift) {
  const Eigen::Vector2d pc = projected.rowwise().mean(), ac = annotated.rowwise().mean();
  const Eigen::Matrix2Xd p = projected.colwise() - pc, a = annotated.colwise() - ac;
  scale = (p.array() * a.array()).sum() / std::max(p.squaredNorm(), 1e-12);
  shift = ac - scale * pc;
}

// Alternating least squares on the annotated 2D points, from `shape` (the
// normalised head-frame mean): per face scale and shift, then per landmark its
// 3D position from all faces' rows (3 unknowns, 2 equations per face).
Eigen::Matrix3Xd refine_on_2d(const std::vector<PosedLandmarks3d>& faces, Eigen::Matrix3Xd shape) {
  constexpr int kIterations = 15;
  for (int it = 0; it < kIterations; ++it) {
    std::vector<Eigen::Matrix3d> normal(kLandmarkCount, Eigen::Matrix3d::Zero());
    std::vector<Eigen::Vector3d> rhs(kLandmarkCount, Eigen::Vector3d::Zero());
    for (const PosedLandmarks3d& f : faces) {
      if (f.annotated.cols() != kLandmarkCount) continue;
      const Eigen::Matrix<double, 2, 3> top = f.rotation.topRows<2>();
      double scale;
      Eigen::Vector2d shift;
      fit_scale_shift(top * shape, f.annotated, scale, shift);
      const Eigen::Matrix<double, 2, 3> A = scale * top;
      for (int i = 0; i < kLandmarkCount; ++i) {
        normal[static_cast<size_t>(i)] += A.transpose() * A;
        rhs[static_cast<size_t>(i)] += A.transpose() * (f.annotated.col(i) - shift);
      }
    }
    for (int i = 0; i < kLandmarkCount; ++i)  // a small pull to the previous estimate keeps unseen depths put
      shape.col(i) = (normal[static_cast<size_t>(i)] + 1e-6 * Eigen::Matrix3d::Identity())
                         .ldlt()
                         .solve(rhs[static_cast<size_t>(i)] + 1e-6 * shape.col(i));
    shape.colwise() -= inner_centroid(shape);
    shape /= std::sqrt(shape.rightCols(kLandmarkCount - kFirstInner).colwise().squaredNorm().mean());
  }
  return shape;
}

}  // namespace

Eigen::Matrix3Xd candide_landmarks(const CandideModel& model) {
  Eigen::Matrix3Xd out(3, kLandmarkCount);
  const auto& table = ibug68_to_candide3();
  for (int i = 0; i < kLandmarkCount; ++i) {
    const LandmarkVertex& lv = table[static_cast<size_t>(i)];
    out.col(i) = (1.0 - lv.w) * model.vertices.col(lv.a) + lv.w * model.vertices.col(lv.b);
  }
  return out;
}

Eigen::Matrix3Xd learn_neutral_landmarks(const std::vector<PosedLandmarks3d>& faces, const CandideModel& model,
                                         GeometryVariant variant) {
  if (faces.empty()) throw Error(Status::kInvalidArgument, "learning the landmark geometry needs at least one face");
  Eigen::Matrix3Xd mean = Eigen::Matrix3Xd::Zero(3, kLandmarkCount);
  for (size_t i = 0; i < faces.size(); ++i) {
    check_face(faces[i], i);
    mean += normalised_head_frame(faces[i]);
  }
  mean /= static_cast<double>(faces.size());
  if (variant == GeometryVariant::kRefinedOn2d) {
    size_t annotated = 0;
    for (const PosedLandmarks3d& f : faces) annotated += f.annotated.cols() == kLandmarkCount ? 1 : 0;
    if (annotated == 0) throw Error(Status::kInvalidArgument, "refining the landmark geometry needs 2D annotations");
    mean = refine_on_2d(faces, mean);
  }

  const Eigen::Matrix3Xd candide = candide_landmarks(model);
  const Eigen::Vector3d c0 = inner_centroid(candide);
  const Eigen::Matrix3Xd c = (candide.colwise() - c0).rightCols(kLandmarkCount - kFirstInner);
  const Eigen::Matrix3Xd m = mean.rightCols(kLandmarkCount - kFirstInner);  // centred already
  if (variant != GeometryVariant::kLevelReference) {
    const double scale = (m.array() * c.array()).sum() / m.squaredNorm();
    Eigen::Matrix3Xd placed = (scale * mean).colwise() + c0;
    // The mouth keeps Candide-3's shape (its corner blends and far-corner slide
    // were fitted to the 300-W mouth widths, docs/kernel.md "Table 3"), moved to
    // where the real faces' mouth sits: with the learned mouth points the
    // fitted mouth came out ~3 px narrower than annotated.
    // The eyes likewise (their closure units were scaled on Candide-3's lids).
    for (const auto& [first, count] : {std::pair<int, int>{48, 20}, {36, 6}, {42, 6}}) {
      const Eigen::Vector3d shift =
          placed.middleCols(first, count).rowwise().mean() - candide.middleCols(first, count).rowwise().mean();
      placed.middleCols(first, count) = candide.middleCols(first, count).colwise() + shift;
    }
    return placed;
  }
  // Kabsch: the rotation R minimising sum |R c_i - m_i|^2.
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m * c.transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Eigen::Matrix3d R = svd.matrixU() * d * svd.matrixV().transpose();
  return (R * (candide.colwise() - c0)).colwise() + c0;
}

void write_landmark_geometry(const std::string& path, const Eigen::Matrix3Xd& positions, const std::string& comment) {
  std::ofstream out(path);
  if (!out) throw Error(Status::kIo, format("%s: cannot write", path.c_str()));
  out << "# " << comment << "\n# 68 landmarks (iBUG order): x y z, Candide-3 model units\n";
  out.precision(9);
  for (int i = 0; i < positions.cols(); ++i)
    out << positions(0, i) << ' ' << positions(1, i) << ' ' << positions(2, i) << '\n';
  if (!out) throw Error(Status::kIo, format("%s: write failed", path.c_str()));
}

Eigen::Matrix3Xd read_landmark_geometry(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(Status::kIo, format("%s: cannot read", path.c_str()));
  Eigen::Matrix3Xd out(3, kLandmarkCount);
  std::string line;
  int n = 0, line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    double x, y, z;
    std::string extra;
    if (n >= kLandmarkCount || !(row >> x >> y >> z) || (row >> extra) || !std::isfinite(x) || !std::isfinite(y) ||
        !std::isfinite(z))
      throw Error(Status::kBadModel, format("%s:%d: expected %d lines of three finite numbers", path.c_str(), line_no,
                                           kLandmarkCount));
    out.col(n++) = Eigen::Vector3d(x, y, z);
  }
  if (n != kLandmarkCount)
    throw Error(Status::kBadModel, format("%s: %d landmarks, expected %d", path.c_str(), n, kLandmarkCount));
  return out;
}

void write_landmark_geometry_cpp(const std::string& path, const Eigen::Matrix3Xd& positions, const std::string& comment,
                                 const std::string& function) {
  std::ofstream out(path);
  if (!out) throw Error(Status::kIo, format("%s: cannot write", path.c_str()));
  out << "// Generated by `facetrack learn-geometry`; do not edit (docs/kernel.md, \"Real faces\").\n// " << comment
      << "\n#include \"face3d/landmark_geometry.h\"\n\n#include <iterator>\n\nnamespace ft {\n\nnamespace {\n\n"
         "// iBUG 68 landmarks on the neutral Candide-3 face: x, y, z in model units.\n"
         "constexpr double kPositions[][3] = {\n";
  out.precision(6);
  out << std::fixed;
  for (int i = 0; i < positions.cols(); ++i)
    out << "    {" << positions(0, i) << ", " << positions(1, i) << ", " << positions(2, i) << "},\n";
  out << "};\n\n}  // namespace\n\nEigen::Matrix3Xd " << function << "() {\n"
         "  Eigen::Matrix3Xd p(3, std::size(kPositions));\n"
         "  for (Eigen::Index i = 0; i < p.cols(); ++i) p.col(i) = Eigen::Vector3d(kPositions[i][0], kPositions[i][1], kPositions[i][2]);\n"
         "  return p;\n}\n\n}  // namespace ft\n";
  if (!out) throw Error(Status::kIo, format("%s: write failed", path.c_str()));
}

}  // namespace ft

#include "cli/pose_labels.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <Eigen/Geometry>

#include "cli/command.h"
#include "cli/state_csv_reader.h"
#include "common/error.h"
#include "kernel/rotation.h"

namespace ft::cli {

namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Matrix3d axis_rotation(int axis, double radians) {
  return Eigen::AngleAxisd(radians, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

}  // namespace

PoseConvention pose_convention_from(const std::string& name) {
  if (name == "aflw") return PoseConvention::kAflw;
  if (name == "facetrack") return PoseConvention::kFacetrack;
  throw UsageError("--convention takes aflw or facetrack, got '" + name + "'");
}

std::vector<PoseLabel> read_pose_labels(const std::string& csv_path) {
  std::ifstream in(csv_path);
  if (!in) throw Error(ft::Status::kIo, format("%s: cannot read", csv_path.c_str()));
  std::string line;
  std::getline(in, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string> header = split_cells(line);
  const size_t columns = 4 + 3 * 68;
  if (header.size() != columns || header[0] != "name" || header[1] != "yaw_deg")
    throw Error(ft::Status::kBadModel, format("%s: header must be name,yaw_deg,pitch_deg,roll_deg,x0,y0,z0,...,z67",
                                         csv_path.c_str()));
  std::vector<PoseLabel> labels;
  for (size_t line_no = 2; std::getline(in, line); ++line_no) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> cells = split_cells(line);
    if (cells.size() != columns)
      throw Error(ft::Status::kBadModel, format("%s:%zu: %zu columns, expected %zu", csv_path.c_str(), line_no,
                                           cells.size(), columns));
    std::vector<double> v(columns);
    for (size_t c = 1; c < columns; ++c) {
      char* end = nullptr;
      v[c] = std::strtod(cells[c].c_str(), &end);
      if (cells[c].empty() || *end != '\0' || !std::isfinite(v[c]))
        throw Error(ft::Status::kBadModel, format("%s:%zu: column %s: '%s' is not a number", csv_path.c_str(), line_no,
                                             header[c].c_str(), cells[c].c_str()));
    }
    PoseLabel label;
    label.name = cells[0];
    label.angles_deg = Eigen::Vector3d(v[1], v[2], v[3]);
    label.points.resize(3, 68);
    for (int i = 0; i < 68; ++i)
      label.points.col(i) = Eigen::Vector3d(v[4 + 3 * i], v[5 + 3 * i], v[6 + 3 * i]);
    labels.push_back(std::move(label));
  }
  return labels;
}

Eigen::Matrix3d rotation_from_angles(const Eigen::Vector3d& ypr_deg, PoseConvention convention) {
  const Eigen::Vector3d r = ypr_deg * kDeg;
  if (convention == PoseConvention::kAflw)
    return axis_rotation(0, -r[1]) * axis_rotation(1, -r[0]) * axis_rotation(2, -r[2]);
  return axis_rotation(1, r[0]) * axis_rotation(0, -r[1]) * axis_rotation(2, r[2]);
}

Eigen::Vector3d angles_from_rotation(const Eigen::Matrix3d& m, PoseConvention convention) {
  if (convention == PoseConvention::kFacetrack) {
    const Eigen::Matrix3d r0 = Eigen::Vector3d(1, -1, -1).asDiagonal();
    return yaw_pitch_roll_from(r0 * m) / kDeg;
  }
  // m = Rx(a) Ry(b) Rz(c): m(0,2) = sin b, m(1,2) = -sin a cos b, m(2,2) = cos a cos b,
  // m(0,1) = -cos b sin c, m(0,0) = cos b cos c; a = -pitch, b = -yaw, c = -roll.
  const double b = std::asin(std::clamp(m(0, 2), -1.0, 1.0));
  const double a = std::atan2(-m(1, 2), m(2, 2));
  const double c = std::atan2(-m(0, 1), m(0, 0));
  return Eigen::Vector3d(-b, -a, -c) / kDeg;
}

Eigen::Matrix3d rotation_from_facetrack(const float rotation_deg[3]) {
  return rotation_from_angles(Eigen::Vector3d(rotation_deg[0], rotation_deg[1], rotation_deg[2]),
                              PoseConvention::kFacetrack);
}

bool within_protocol(const PoseLabel& label) { return label.angles_deg.cwiseAbs().maxCoeff() <= 99.0; }

}  // namespace ft::cli

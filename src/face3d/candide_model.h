// ft::CandideModel - the Candide-3 wireframe face model as read from a .wfm file.
//
// Represents: the neutral mesh (vertices in the model frame: +X the subject's
// left, +Y up, +Z out of the face; the origin is the model's own, between the
// cheekbones behind the nose bridge, see docs/kernel.md), its triangles, and
// its named deformation units: animation units (11 AUVs + MPEG-4 FAPs) and
// shape units, each a sparse list of per-vertex displacements.
// Requires: a Candide-3 .wfm text file (Ahlberg's format: "# VERTEX LIST:",
// "# FACE LIST:", "# ANIMATION UNITS LIST:", "# SHAPE UNITS LIST:" sections).
// Promises: load_candide3() returns a model whose every index is in range and
// every number finite, or throws ft::Error: Status::kIo when the file cannot be
// read, Status::kBadModel with the line number and section of the first problem.
// Thread safety: an immutable value once loaded; share it freely.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace ft {

struct DeformationUnit {
  std::string name;  // the comment line naming the unit, e.g. "AUV11 Jaw drop (AU26/27)"
  std::vector<std::pair<int, Eigen::Vector3d>> displacements;  // vertex index, displacement per unit
};

struct CandideModel {
  std::string version;             // from the first header comment, e.g. "Candide-3.1.6"
  Eigen::Matrix3Xd vertices;       // neutral shape, one column per vertex
  std::vector<Eigen::Vector3i> faces;
  std::vector<DeformationUnit> animation_units;
  std::vector<DeformationUnit> shape_units;

  int vertex_count() const { return static_cast<int>(vertices.cols()); }
  // The animation unit whose name starts with `prefix` followed by a space
  // ("AUV6", "FAP19"); throws Status::kBadModel naming it when absent.
  const DeformationUnit& animation_unit(const std::string& prefix) const;
};

// Reads and validates a .wfm file (see the class comment for the errors).
CandideModel load_candide3(const std::string& path);

// Same, from text already in memory; `source_name` names it in error messages.
CandideModel parse_candide3(const std::string& text, const std::string& source_name);

}  // namespace ft

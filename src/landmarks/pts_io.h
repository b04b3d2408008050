// Reading and writing 300-W .pts landmark files, and listing annotated faces.
//
// Represents: the 300-W text format (`version: 1`, `n_points: 68`, `{`, 68 lines
// `x y`, `}`), whose coordinates are 1-based (pixel centres at integers). Shapes
// in memory are 0-based: read_pts subtracts 1, write_pts adds it back.
// Promises: read_pts throws ft::Error naming the file and the problem (missing,
// wrong point count, malformed number); write_pts writes a temporary file and
// renames it, so a reader never sees half a file.
// Thread safety: reentrant.
#pragma once

#include <string>
#include <vector>

#include "landmarks/shape.h"

namespace ft {

Shape read_pts(const std::string& path);
Shape parse_pts(const std::string& text, const std::string& name_for_errors);
void write_pts(const std::string& path, const Shape& shape);

// One annotated face of a data set directory: NAME.jpg|png + NAME.pts.
struct AnnotatedFace {
  std::string name;        // file name without extension
  std::string image_path;
  std::string pts_path;
};

// Faces of a 300-W style directory, sorted by name (deterministic order).
// Throws Status::kNotFound when the directory does not exist or holds no pair.
std::vector<AnnotatedFace> list_annotated_faces(const std::string& dir);

// Image files (.jpg .jpeg .png .bmp .pgm .ppm) of a directory, sorted.
std::vector<std::string> list_images(const std::string& dir);

// File name without directory and extension.
std::string stem_of(const std::string& path);

}  // namespace ft

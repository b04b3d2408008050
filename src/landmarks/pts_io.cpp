#include "landmarks/pts_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.h"

namespace ft {

namespace fs = std::filesystem;

Shape parse_pts(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  std::string word;
  int n_points = -1;
  // Header: free-form "key: value" lines until "{".
  while (in >> word && word != "{") {
    if (word == "n_points:" && !(in >> n_points))
      throw Error(Status::kInvalidArgument, format("%s: n_points is not a number", name.c_str()));
  }
  if (word != "{") throw Error(Status::kInvalidArgument, format("%s: no '{' opening the points", name.c_str()));
  if (n_points != kShapePoints)
    throw Error(Status::kInvalidArgument,
                format("%s: n_points = %d, expected %d (iBUG 68-point markup)", name.c_str(), n_points,
                       kShapePoints));
  Shape s;
  for (int i = 0; i < kShapePoints; ++i) {
    std::string xs, ys;
    if (!(in >> xs) || xs == "}" || !(in >> ys) || ys == "}")
      throw Error(Status::kInvalidArgument,
                  format("%s: only %d of %d points before '}'", name.c_str(), i, kShapePoints));
    char* end_x = nullptr;
    char* end_y = nullptr;
    float x = std::strtof(xs.c_str(), &end_x), y = std::strtof(ys.c_str(), &end_y);
    if (*end_x != '\0' || *end_y != '\0' || !std::isfinite(x) || !std::isfinite(y))
      throw Error(Status::kInvalidArgument,
                  format("%s: point %d '%s %s' is not a pair of numbers", name.c_str(), i + 1, xs.c_str(),
                         ys.c_str()));
    s[i] = {x - 1.0f, y - 1.0f};
  }
  if (!(in >> word) || word != "}")
    throw Error(Status::kInvalidArgument,
                format("%s: more than %d points (or no closing '}')", name.c_str(), kShapePoints));
  return s;
}

Shape read_pts(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw Error(Status::kIo, format("%s: cannot open", path.c_str()));
  std::stringstream buffer;
  buffer << f.rdbuf();
  return parse_pts(buffer.str(), path);
}

void write_pts(const std::string& path, const Shape& shape) {
  std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw Error(Status::kIo, format("%s: cannot write", tmp.c_str()));
    f << "version: 1\nn_points:  68\n{\n";
    char line[64];
    for (const auto& p : shape) {
      std::snprintf(line, sizeof(line), "%.3f %.3f\n", p.x + 1.0f, p.y + 1.0f);
      f << line;
    }
    f << "}\n";
    if (!f.flush()) throw Error(Status::kIo, format("%s: write failed", tmp.c_str()));
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw Error(Status::kIo, format("%s: cannot rename into place: %s", path.c_str(), ec.message().c_str()));
}

namespace {

bool is_image_extension(std::string ext) {
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".bmp" || ext == ".pgm" || ext == ".ppm";
}

void require_directory(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Error(Status::kNotFound, format("%s: not a directory", dir.c_str()));
}

}  // namespace

std::vector<std::string> list_images(const std::string& dir) {
  require_directory(dir);
  std::vector<std::string> out;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file() && is_image_extension(entry.path().extension().string()))
      out.push_back(entry.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<AnnotatedFace> list_annotated_faces(const std::string& dir) {
  std::vector<AnnotatedFace> faces;
  for (const auto& image : list_images(dir)) {
    fs::path pts = fs::path(image).replace_extension(".pts");
    std::error_code ec;
    if (fs::is_regular_file(pts, ec)) faces.push_back({stem_of(image), image, pts.string()});
  }
  if (faces.empty()) throw Error(Status::kNotFound, format("%s: no image + .pts pairs", dir.c_str()));
  return faces;
}

std::string stem_of(const std::string& path) { return fs::path(path).stem().string(); }

}  // namespace ft

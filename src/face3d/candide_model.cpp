#include "face3d/candide_model.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "common/error.h"

namespace ft {

namespace {

// Walks the data lines of a .wfm file, remembering the comments seen since the
// previous data line: sections and unit names are announced by comments.
class WfmReader {
 public:
  WfmReader(const std::string& text, std::string source) : source_(std::move(source)) {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      lines_.push_back(line);
    }
  }

  // The next non-blank, non-comment line, split into numbers. Returns false at end of text.
  bool next(std::vector<double>& numbers) {
    comments_.clear();
    while (index_ < lines_.size()) {
      const std::string& raw = lines_[index_++];
      size_t first = raw.find_first_not_of(" \t");
      if (first == std::string::npos) continue;
      if (raw[first] == '#') {
        comments_.push_back(trim(raw.substr(first + 1)));
        continue;
      }
      numbers = split_numbers(raw);
      return true;
    }
    return false;
  }

  // Reads the line that must follow `section`'s header comment: its item count.
  int section_count(const std::string& section, int min_count, int max_count) {
    std::vector<double> n;
    section_ = section;
    if (!next(n)) fail("missing (file ends before it)");
    if (!announced(section + ":")) fail("expected the '# " + section + ":' header before this line");
    return count_from(n, min_count, max_count);
  }

  int count_from(const std::vector<double>& n, int min_count, int max_count) {
    if (n.size() != 1 || n[0] != std::floor(n[0]) || n[0] < min_count || n[0] > max_count)
      fail(format("expected one item count in %d..%d", min_count, max_count));
    return static_cast<int>(n[0]);
  }

  bool announced(const std::string& header) const {
    for (const auto& c : comments_)
      if (c.rfind(header, 0) == 0) return true;
    return false;
  }
  const std::vector<std::string>& comments() const { return comments_; }

  [[noreturn]] void fail(const std::string& what) const {
    throw Error(Status::kBadModel, format("%s line %zu (%s): %s", source_.c_str(), index_, section_.c_str(),
                                         what.c_str()));
  }

  void set_section(const std::string& s) { section_ = s; }

 private:
  static std::string trim(const std::string& s) {
    size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
    return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
  }

  std::vector<double> split_numbers(const std::string& line) const {
    std::vector<double> out;
    std::istringstream words(line);
    std::string w;
    while (words >> w) {
      char* end = nullptr;
      double v = std::strtod(w.c_str(), &end);
      if (end == w.c_str() || *end != '\0' || !std::isfinite(v)) fail("'" + w + "' is not a finite number");
      out.push_back(v);
    }
    return out;
  }

  std::string source_;
  std::vector<std::string> lines_;
  std::vector<std::string> comments_;
  size_t index_ = 0;
  std::string section_ = "header";
};

constexpr int kMaxItems = 100000;

int as_index(WfmReader& r, double v, int vertex_count) {
  if (v != std::floor(v) || v < 0 || v >= vertex_count)
    r.fail(format("vertex index %g is not in 0..%d", v, vertex_count - 1));
  return static_cast<int>(v);
}

Eigen::Matrix3Xd read_vertices(WfmReader& r) {
  int n = r.section_count("VERTEX LIST", 3, kMaxItems);
  Eigen::Matrix3Xd v(3, n);
  std::vector<double> xyz;
  for (int i = 0; i < n; ++i) {
    if (!r.next(xyz)) r.fail(format("file ends after %d of %d vertices", i, n));
    if (xyz.size() != 3) r.fail(format("vertex %d: expected 3 coordinates, got %zu numbers", i, xyz.size()));
    v.col(i) = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  }
  return v;
}

std::vector<Eigen::Vector3i> read_faces(WfmReader& r, int vertex_count) {
  int n = r.section_count("FACE LIST", 1, kMaxItems);
  std::vector<Eigen::Vector3i> faces;
  std::vector<double> ijk;
  for (int i = 0; i < n; ++i) {
    if (!r.next(ijk)) r.fail(format("file ends after %d of %d faces", i, n));
    if (ijk.size() != 3) r.fail(format("face %d: expected 3 vertex indices, got %zu numbers", i, ijk.size()));
    faces.emplace_back(as_index(r, ijk[0], vertex_count), as_index(r, ijk[1], vertex_count),
                       as_index(r, ijk[2], vertex_count));
  }
  return faces;
}

std::vector<DeformationUnit> read_units(WfmReader& r, const std::string& section, int vertex_count) {
  int n = r.section_count(section, 0, kMaxItems);
  std::vector<DeformationUnit> units;
  std::vector<double> line;
  for (int u = 0; u < n; ++u) {
    if (!r.next(line)) r.fail(format("file ends after %d of %d units", u, n));
    DeformationUnit unit;
    unit.name = r.comments().empty() ? format("unit %d", u) : r.comments().front();
    int entries = r.count_from(line, 0, vertex_count);
    for (int e = 0; e < entries; ++e) {
      if (!r.next(line)) r.fail(format("unit '%s' ends after %d of %d entries", unit.name.c_str(), e, entries));
      if (line.size() != 4)
        r.fail(format("unit '%s': expected 'vertex dx dy dz', got %zu numbers", unit.name.c_str(), line.size()));
      unit.displacements.emplace_back(as_index(r, line[0], vertex_count), Eigen::Vector3d(line[1], line[2], line[3]));
    }
    units.push_back(std::move(unit));
  }
  return units;
}

std::string version_from_header(const std::string& text) {
  std::istringstream in(text);
  std::string first;
  std::getline(in, first);
  size_t at = first.find("Candide-");
  if (at == std::string::npos) return {};
  size_t end = first.find_first_of(" \t\r", at);
  return first.substr(at, end == std::string::npos ? std::string::npos : end - at);
}

}  // namespace

const DeformationUnit& CandideModel::animation_unit(const std::string& prefix) const {
  for (const auto& u : animation_units)
    if (u.name.rfind(prefix + " ", 0) == 0 || u.name == prefix) return u;
  throw Error(Status::kBadModel, format("Candide-3 model %s has no animation unit '%s'", version.c_str(),
                                       prefix.c_str()));
}

CandideModel parse_candide3(const std::string& text, const std::string& source_name) {
  CandideModel model;
  model.version = version_from_header(text);
  WfmReader reader(text, source_name);
  if (model.version.empty()) reader.fail("first line must name the model ('# Candide-3...')");
  model.vertices = read_vertices(reader);
  model.faces = read_faces(reader, model.vertex_count());
  model.animation_units = read_units(reader, "ANIMATION UNITS LIST", model.vertex_count());
  model.shape_units = read_units(reader, "SHAPE UNITS LIST", model.vertex_count());
  return model;
}

CandideModel load_candide3(const std::string& path) {
  if (path.empty())
    throw Error(Status::kIo, "Candide-3 model candide3.wfm not found (set ft_config.face_model_path or "
                           "$FACETRACK_MODEL_DIR)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(Status::kIo, format("cannot read Candide-3 model '%s'", path.c_str()));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_candide3(text.str(), path);
}

}  // namespace ft

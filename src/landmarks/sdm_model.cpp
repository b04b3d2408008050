#include "landmarks/sdm_model.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/core.hpp>

#include "common/error.h"
#include "landmarks/hot_loops.h"

namespace ft {

namespace {

constexpr char kMagic[4] = {'F', 'T', 'L', 'M'};
constexpr size_t kHeaderSize = 4 + 4 + 8 + 8;
// Sanity limits: a file that claims more is corrupt (and must not make us allocate it).
constexpr uint32_t kMaxStages = 16;
constexpr uint32_t kMaxCanvas = 1024;
constexpr uint32_t kMaxString = 1 << 20;
constexpr uint32_t kMaxMetadata = 256;

class Writer {
 public:
  template <typename T>
  void pod(const T& v) {
    out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void u32(uint32_t v) { pod(v); }
  void f32(float v) { pod(v); }
  void str(const std::string& s) {
    u32(static_cast<uint32_t>(s.size()));
    out_.append(s);
  }
  void floats(const float* p, size_t n) { out_.append(reinterpret_cast<const char*>(p), n * sizeof(float)); }
  void shape(const Shape& s) { floats(&s[0].x, 2 * kShapePoints); }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(const char* data, size_t size, const std::string& name) : p_(data), end_(data + size), name_(name) {}
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(Status::kBadModel, format("%s: %s", name_.c_str(), what.c_str()));
  }
  void need(size_t n, const char* what) const {
    if (static_cast<size_t>(end_ - p_) < n) fail(format("truncated while reading %s", what));
  }
  template <typename T>
  T pod(const char* what) {
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, p_, sizeof(T));
    p_ += sizeof(T);
    return v;
  }
  uint32_t u32(const char* what) { return pod<uint32_t>(what); }
  uint32_t count(const char* what, uint32_t lo, uint32_t hi) {
    uint32_t v = u32(what);
    if (v < lo || v > hi) fail(format("%s = %u is outside %u..%u", what, v, lo, hi));
    return v;
  }
  float f32(const char* what) {
    float v = pod<float>(what);
    if (!std::isfinite(v)) fail(format("%s is not finite", what));
    return v;
  }
  std::string str(const char* what) {
    uint32_t n = count(what, 0, kMaxString);
    need(n, what);
    std::string s(p_, n);
    p_ += n;
    return s;
  }
  void floats(float* out, size_t n, const char* what) {
    if (n > static_cast<size_t>(end_ - p_) / sizeof(float)) fail(format("truncated while reading %s", what));
    std::memcpy(out, p_, n * sizeof(float));
    p_ += n * sizeof(float);
    for (size_t i = 0; i < n; ++i)
      if (!std::isfinite(out[i])) fail(format("%s holds a non-finite value", what));
  }
  void shape(Shape& s, const char* what) { floats(&s[0].x, 2 * kShapePoints, what); }
  bool done() const { return p_ == end_; }

 private:
  const char* p_;
  const char* end_;
  std::string name_;
};

void write_frame(Writer& w, const FaceFrame& f) {
  w.u32(static_cast<uint32_t>(f.canvas_width));
  w.u32(static_cast<uint32_t>(f.canvas_height));
  w.shape(f.reference);
}

FaceFrame read_frame(Reader& r) {
  FaceFrame f;
  f.canvas_width = static_cast<int>(r.count("canvas width", 8, kMaxCanvas));
  f.canvas_height = static_cast<int>(r.count("canvas height", 8, kMaxCanvas));
  r.shape(f.reference, "reference shape");
  return f;
}

void write_stage(Writer& w, const SdmStage& s, uint32_t version) {
  w.u32(static_cast<uint32_t>(s.cell));
  if (version >= 2) {
    w.u32(static_cast<uint32_t>(s.norm));
  } else if (s.norm != DescriptorNorm::kSift) {
    throw Error(Status::kUnsupported, "model format version 1 cannot hold a stage with RootSIFT descriptors");
  }
  write_frame(w, s.frame);
  w.u32(static_cast<uint32_t>(s.dims()));
  w.floats(s.pca_mean.data(), kDescriptorSize);
  w.floats(s.pca_basis.data(), static_cast<size_t>(s.pca_basis.size()));
  w.u32(static_cast<uint32_t>(s.rank()));
  w.floats(s.weights.data(), static_cast<size_t>(s.weights.size()));
  w.floats(s.out_basis.data(), static_cast<size_t>(s.out_basis.size()));
  w.floats(s.bias.data(), 2 * kShapePoints);
}

SdmStage read_stage(Reader& r, uint32_t version, std::vector<int> points = {}) {
  SdmStage s;
  s.points = std::move(points);
  s.cell = static_cast<int>(r.count("stage cell size", 1, kMaxCell));
  if (version >= 2)
    s.norm = static_cast<DescriptorNorm>(r.count("stage descriptor normalisation", 0, kDescriptorNormCount - 1));
  s.frame = read_frame(r);
  int dims = static_cast<int>(r.count("stage PCA dimensions", 1, kDescriptorSize));
  s.pca_mean.resize(kDescriptorSize);
  r.floats(s.pca_mean.data(), kDescriptorSize, "PCA mean");
  s.pca_basis.resize(kDescriptorSize, dims);
  r.floats(s.pca_basis.data(), static_cast<size_t>(s.pca_basis.size()), "PCA basis");
  set_pca_offset(s);
  int rank = static_cast<int>(r.count("stage rank", 1, 2 * kShapePoints));
  s.weights.resize(s.point_count() * dims, rank);
  r.floats(s.weights.data(), static_cast<size_t>(s.weights.size()), "stage weights");
  s.out_basis.resize(rank, 2 * kShapePoints);
  r.floats(s.out_basis.data(), static_cast<size_t>(s.out_basis.size()), "stage output basis");
  s.bias.resize(2 * kShapePoints);
  r.floats(s.bias.data(), 2 * kShapePoints, "stage bias");
  if (!pack_half_weights(s)) r.fail("stage weights beyond the half-float range");
  return s;
}

// Version 3: u32 K (0 = no prior), then the mean (136), the K modes (K x 136)
// and the K shrink factors.
void write_shape_prior(Writer& w, const ShapePrior& p, uint32_t version) {
  if (version < 3) {
    if (!p.empty())
      throw Error(Status::kUnsupported, format("model format version %u cannot hold a shape prior", version));
    return;
  }
  w.u32(static_cast<uint32_t>(p.shrink().size()));
  if (p.empty()) return;
  w.floats(p.mean().data(), 2 * kShapePoints);
  w.floats(p.modes().data(), static_cast<size_t>(p.modes().size()));
  w.floats(p.shrink().data(), static_cast<size_t>(p.shrink().size()));
}

ShapePrior read_shape_prior(Reader& r) {
  const uint32_t k = r.count("shape prior modes", 0, 2 * kShapePoints);
  if (k == 0) return {};
  Eigen::VectorXf mean(2 * kShapePoints), shrink(k);
  ShapePrior::Modes modes(k, 2 * kShapePoints);
  r.floats(mean.data(), 2 * kShapePoints, "shape prior mean");
  r.floats(modes.data(), static_cast<size_t>(modes.size()), "shape prior modes");
  r.floats(shrink.data(), k, "shape prior shrink factors");
  try {
    return ShapePrior::from_parts(mean, modes, shrink);
  } catch (const Error& e) {
    r.fail(e.what());
  }
}

// Version 4: u32 where the prior applies, 0 = the final shape only, 1 = also
// after every stage but the last.
void write_prior_use(Writer& w, const SdmModel& m, uint32_t version) {
  if (m.prior_every_stage && m.shape_prior.empty())
    throw Error(Status::kInvalidArgument, "a prior between stages needs a shape prior");
  if (version < 4) {
    if (m.prior_every_stage)
      throw Error(Status::kUnsupported, format("model format version %u cannot hold a prior between stages", version));
    return;
  }
  w.u32(m.prior_every_stage ? 1u : 0u);
}

// Version 5: u32 0 (no detection lead) or 1, then the lead's u32 point count,
// its point indices (u32 each, ascending) and the stage.
void write_lead(Writer& w, const SdmModel& m, uint32_t version) {
  if (version < 5) {
    if (m.lead)
      throw Error(Status::kUnsupported, format("model format version %u cannot hold a detection lead", version));
    return;
  }
  w.u32(m.lead ? 1u : 0u);
  if (!m.lead) return;
  w.u32(static_cast<uint32_t>(m.lead->point_count()));
  for (int i = 0; i < m.lead->point_count(); ++i)
    w.u32(static_cast<uint32_t>(m.lead->points.empty() ? i : m.lead->points[static_cast<size_t>(i)]));
  write_stage(w, *m.lead, version);
}

std::optional<SdmStage> read_lead(Reader& r, uint32_t version) {
  if (r.count("detection lead", 0, 1) == 0) return std::nullopt;
  const uint32_t n = r.count("detection lead points", 1, kShapePoints);
  std::vector<int> points;
  for (uint32_t i = 0; i < n; ++i) {
    const int p = static_cast<int>(r.count("detection lead point", 0, kShapePoints - 1));
    if (!points.empty() && p <= points.back()) r.fail("detection lead points are not ascending");
    points.push_back(p);
  }
  if (static_cast<int>(points.size()) == kShapePoints) points.clear();  // all of them
  return read_stage(r, version, std::move(points));
}

std::string serialize_payload(const SdmModel& m, uint32_t version) {
  Writer w;
  w.u32(static_cast<uint32_t>(m.metadata.size()));
  for (const auto& [k, v] : m.metadata) {
    w.str(k);
    w.str(v);
  }
  w.u32(kShapePoints);
  write_frame(w, m.frame);
  w.shape(m.box_shape);
  w.str(m.detector_cascade);
  w.u32(static_cast<uint32_t>(m.detector_min_face_px));
  w.u32(static_cast<uint32_t>(m.stages.size()));
  for (const auto& s : m.stages) {
    if (!s.points.empty()) throw Error(Status::kInvalidArgument, "a cascade stage describes every point");
    write_stage(w, s, version);
  }
  w.u32(static_cast<uint32_t>(m.confidence.weights.size()));
  w.floats(m.confidence.weights.data(), static_cast<size_t>(m.confidence.weights.size()));
  w.f32(m.confidence.bias);
  w.f32(m.confidence.logistic_a);
  w.f32(m.confidence.logistic_b);
  w.floats(m.residual_std_iod.data(), kShapePoints);
  write_shape_prior(w, m.shape_prior, version);
  write_prior_use(w, m, version);
  write_lead(w, m, version);
  return std::move(w.bytes());
}

SdmModel parse_payload(Reader& r, uint32_t version) {
  SdmModel m;
  uint32_t n_meta = r.count("metadata entries", 0, kMaxMetadata);
  for (uint32_t i = 0; i < n_meta; ++i) {
    std::string k = r.str("metadata key");
    std::string v = r.str("metadata value");
    m.metadata.emplace_back(std::move(k), std::move(v));
  }
  r.count("landmark count", kShapePoints, kShapePoints);
  m.frame = read_frame(r);
  r.shape(m.box_shape, "box shape");
  m.detector_cascade = r.str("detector cascade name");
  m.detector_min_face_px = static_cast<int>(r.count("detector min face", 8, 16384));
  uint32_t n_stages = r.count("stage count", 1, kMaxStages);
  for (uint32_t i = 0; i < n_stages; ++i) m.stages.push_back(read_stage(r, version));
  uint32_t n_conf = r.count("confidence weights", 0, kShapePoints * kDescriptorSize);
  if (n_conf != static_cast<uint32_t>(m.stages.back().feature_size()))
    r.fail(format("confidence classifier has %u weights, the last stage gives %d features", n_conf,
                  m.stages.back().feature_size()));
  m.confidence.weights.resize(n_conf);
  r.floats(m.confidence.weights.data(), n_conf, "confidence weights");
  m.confidence.bias = r.f32("confidence bias");
  m.confidence.logistic_a = r.f32("confidence calibration");
  m.confidence.logistic_b = r.f32("confidence calibration");
  r.floats(m.residual_std_iod.data(), kShapePoints, "residual standard deviations");
  if (version >= 3) m.shape_prior = read_shape_prior(r);
  if (version >= 4) {
    m.prior_every_stage = r.count("where the shape prior applies", 0, 1) == 1;
    if (m.prior_every_stage && m.shape_prior.empty()) r.fail("a prior between stages without a shape prior");
  }
  if (version >= 5) m.lead = read_lead(r, version);
  if (!r.done()) r.fail("unexpected bytes after the last section");
  return m;
}

}  // namespace

std::string SdmModel::meta(const std::string& key) const {
  for (const auto& [k, v] : metadata)
    if (k == key) return v;
  return {};
}

void SdmModel::set_meta(const std::string& key, const std::string& value) {
  for (auto& [k, v] : metadata)
    if (k == key) {
      v = value;
      return;
    }
  metadata.emplace_back(key, value);
}

bool pack_half_weights(SdmStage& stage) {
  stage.weights_half.clear();
  if (stage.weights.size() == 0) return true;
  if (stage.weights.cwiseAbs().maxCoeff() > 65504.0f) return false;
  cv::Mat floats(static_cast<int>(stage.weights.rows()), static_cast<int>(stage.weights.cols()), CV_32F,
                 stage.weights.data());
  cv::Mat halves;
  floats.convertTo(halves, CV_16F);
  CV_Assert(halves.isContinuous());
  const uint16_t* bits = halves.ptr<uint16_t>();
  stage.weights_half.assign(bits, bits + halves.total());
  return true;
}

void set_pca_offset(SdmStage& stage) {
  stage.pca_offset.resize(stage.dims());
  mean_projection(stage.pca_mean.data(), stage.pca_basis.data(), kDescriptorSize, stage.dims(),
                  stage.pca_offset.data());
}

uint64_t fnv1a64(const char* data, size_t size) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (size_t i = 0; i < size; ++i) {
    h ^= static_cast<uint8_t>(data[i]);
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string serialize_model(const SdmModel& model, uint32_t version) {
  if (version < kOldestModelVersion || version > kModelVersion)
    throw Error(Status::kUnsupported, format("cannot write model format version %u (this build writes %u-%u)", version,
                                           kOldestModelVersion, kModelVersion));
  std::string payload = serialize_payload(model, version);
  Writer header;
  header.bytes().append(kMagic, 4);
  header.u32(version);
  header.pod(static_cast<uint64_t>(payload.size()));
  header.pod(fnv1a64(payload.data(), payload.size()));
  return header.bytes() + payload;
}

SdmModel parse_model(const std::string& bytes, const std::string& name) {
  Reader r(bytes.data(), bytes.size(), name);
  if (bytes.size() < kHeaderSize) r.fail(format("truncated: %zu bytes, shorter than the header", bytes.size()));
  if (std::memcmp(bytes.data(), kMagic, 4) != 0) r.fail("not a facetrack landmark model (wrong magic number)");
  uint32_t version;
  uint64_t size, checksum;
  std::memcpy(&version, bytes.data() + 4, 4);
  std::memcpy(&size, bytes.data() + 8, 8);
  std::memcpy(&checksum, bytes.data() + 16, 8);
  if (version < kOldestModelVersion || version > kModelVersion)
    r.fail(format("format version %u, this build reads versions %u-%u (retrain or update facetrack)", version,
                  kOldestModelVersion, kModelVersion));
  if (size != bytes.size() - kHeaderSize)
    r.fail(format("truncated or padded: header says %llu payload bytes, file has %zu",
                  static_cast<unsigned long long>(size), bytes.size() - kHeaderSize));
  const char* payload = bytes.data() + kHeaderSize;
  if (fnv1a64(payload, bytes.size() - kHeaderSize) != checksum) r.fail("checksum mismatch (corrupted file)");
  Reader body(payload, bytes.size() - kHeaderSize, name);
  return parse_payload(body, version);
}

SdmModel load_model(const std::string& path) {
  std::error_code ec;
  if (path.empty() || !std::filesystem::is_regular_file(path, ec))
    throw Error(Status::kNotFound, format("landmark model '%s' not found (set ft_config.landmark_model_path "
                                         "or $FACETRACK_MODEL_DIR)",
                                         path.c_str()));
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(Status::kIo, format("%s: cannot open", path.c_str()));
  std::stringstream buffer;
  buffer << f.rdbuf();
  return parse_model(buffer.str(), path);
}

void save_model(const SdmModel& model, const std::string& path) {
  std::string bytes = serialize_model(model);
  std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw Error(Status::kIo, format("%s: cannot write", tmp.c_str()));
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!f.flush()) throw Error(Status::kIo, format("%s: write failed", tmp.c_str()));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error(Status::kIo, format("%s: cannot rename into place: %s", path.c_str(), ec.message().c_str()));
}

}  // namespace ft

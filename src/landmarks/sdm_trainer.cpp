#include "landmarks/sdm_trainer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <numeric>
#include <optional>
#include <random>
#include <thread>

#include <unistd.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "detect/cnn_face_detector.h"
#include "landmarks/canvas_warp.h"
#include "landmarks/photometric.h"
#include "landmarks/pts_io.h"
#include "landmarks/sdm_regressor.h"
#include "landmarks/visibility.h"

namespace ft {

namespace {

using RowMatF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
constexpr int kShapeDims = 2 * kShapePoints;
constexpr float kPi = 3.14159265f;

// ------------------------------------------------------------ threading

// Runs fn(i, thread) for i in [0, n) on `threads` threads; rethrows the first error.
template <typename Fn>
void parallel_for(int n, int threads, Fn fn) {
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&](int tid) {
    try {
      for (int i = next++; i < n; i = next++) fn(i, tid);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next = n;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker, t);
  worker(0);
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

// ------------------------------------------------------------ data

struct Face {
  std::string name;
  cv::Mat gray;
  Shape truth;
  std::optional<cv::Rect> matched;  // the detection on this face, if any
  std::optional<cv::Rect> largest;  // the largest detection (what inference would use)
};

// Bytes of prepared face regions the trainer may keep (TrainOptions::region_cache_mb):
// taken when a region is kept, given back when the last copy of it goes.
// Thread safety: take() and give() may be called from any thread.
class RegionBudget {
 public:
  explicit RegionBudget(int64_t bytes) : left_(bytes) {}
  bool take(int64_t bytes) {
    int64_t left = left_.load();
    while (left >= bytes)
      if (left_.compare_exchange_weak(left, left - bytes)) return true;
    return false;
  }
  void give(int64_t bytes) { left_ += bytes; }

 private:
  std::atomic<int64_t> left_;
};

struct Sample {
  int face = 0;
  Shape start, current;
  // The face region the stages read is prepared from these (prepared_region) and
  // kept in `kept` while the trainer's RegionBudget allows: kept for every start,
  // the regions took most of a large training's memory (12.4 GB for 1149 faces at
  // 40 starts each, against the 8 GB the trainer is allowed; turned_heads.txt,
  // forty-third round), and prepared again at every read, 2.3x the time.
  cv::Mat source;          // the face's gray image (its pixels shared, not copied)
  Shape prepared_around;   // the shape the region is prepared around (reset `kept` when it moves)
  // The region as prepared, while the budget holds it; shared by copies of the sample.
  mutable std::shared_ptr<const PreparedFace> kept;
  bool shut_eye_extra = false;  // one of a shut-eye face's shut_eye_starts
  bool from_box = false;        // started from a detector box (not a tracking-mode start)
  std::optional<PhotometricJitter> jitter;  // the webcam look of this start's face region, if any
};

// The face region a sample's stages read: prepared around prepared_around, then
// given the sample's webcam look (after the reduction, so the blur and the
// noise are in the scale the canvas sees). Deterministic: the same region each time.
// The region is kept in the sample while the budget has room (a region that borrows
// the source image's pixels costs nothing); each sample is read by one thread at a
// time, so `kept` needs no lock.
PreparedFace prepared_region(const Sample& s, const FaceFrame& frame, RegionBudget& budget) {
  if (s.kept) return *s.kept;
  PreparedFace face = prepare_face(s.source, s.prepared_around, frame);
  if (s.jitter && face.image.cols >= 2 && face.image.rows >= 2) {
    cv::Mat degraded;
    apply_photometric_jitter(face.image, *s.jitter, degraded);
    face.image = degraded;
  }
  const bool borrowed = face.image.datastart >= s.source.datastart && face.image.dataend <= s.source.dataend;
  const int64_t bytes = borrowed ? 0 : static_cast<int64_t>(face.image.total() * face.image.elemSize());
  if (budget.take(bytes))
    s.kept = std::shared_ptr<const PreparedFace>(new PreparedFace(face), [&budget, bytes](const PreparedFace* p) {
      budget.give(bytes);
      delete p;
    });
  return face;
}

// Deterministic random stream per (seed, a, b): independent of thread timing.
std::mt19937 rng_for(uint32_t seed, uint32_t a, uint32_t b) {
  std::seed_seq seq{seed, a, b, 0x5eedu};
  return std::mt19937(seq);
}

// Starts that should not end on the face, one of four kinds per k (k % kProbeKinds): 0
// displaced and rescaled near the face; 1, 2 a small face somewhere on the
// background; 3 a part of the face taken for a whole one (a detector false
// positive on the chin, mouth or an eye: a face a quarter to 0.6 of its size on
// one of its own points). For the first `faces` faces, `per_face` each.
constexpr int kProbeKinds = 4;
std::vector<Sample> make_probes(const std::vector<Face>& from, int faces, int per_face, uint32_t seed,
                                const FaceFrame& frame, int threads) {
  std::vector<Sample> probes(static_cast<size_t>(faces) * per_face);
  parallel_for(faces, threads, [&](int fi, int) {
    const Face& f = from[static_cast<size_t>(fi)];
    for (int k = 0; k < per_face; ++k) {
      std::mt19937 rng = rng_for(seed, static_cast<uint32_t>(fi), static_cast<uint32_t>(k));
      std::uniform_real_distribution<float> u(0.0f, 1.0f);
      float iod = inter_ocular(f.truth);
      Similarity to_face = estimate_similarity(frame.reference, f.truth);
      Similarity move;
      const int kind = k % kProbeKinds;
      if (kind == 0) {
        float dir = 2 * kPi * u(rng), dist = (0.5f + u(rng)) * iod, sc = std::exp(u(rng) - 0.5f);
        float rot = (u(rng) - 0.5f) * 1.2f;
        move.a = sc * std::cos(rot);
        move.b = sc * std::sin(rot);
        cv::Point2f c = f.truth[30];
        cv::Point2f m = move.apply(c);
        move.tx = c.x - m.x + dist * std::cos(dir);
        move.ty = c.y - m.y + dist * std::sin(dir);
      } else {
        const bool on_face = kind == 3;
        float sc = on_face ? 0.25f + 0.35f * u(rng) : 0.3f + 0.4f * u(rng);
        move.a = sc;
        cv::Point2f target =
            on_face ? f.truth[static_cast<size_t>(std::min(kShapePoints - 1, static_cast<int>(u(rng) * kShapePoints)))]
                    : cv::Point2f(u(rng) * static_cast<float>(f.gray.cols), u(rng) * static_cast<float>(f.gray.rows));
        cv::Point2f m = move.apply(f.truth[30]);
        move.tx = target.x - m.x;
        move.ty = target.y - m.y;
      }
      Sample& s = probes[static_cast<size_t>(fi) * per_face + k];
      s.face = fi;
      s.start = s.current = transform(to_face.then(move), frame.reference);
      s.source = f.gray;
      s.prepared_around = s.start;
    }
  });
  return probes;
}

cv::Mat load_gray(const std::string& path) {
  cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (img.empty()) throw Error(Status::kIo, format("%s: unreadable image", path.c_str()));
  return img;
}

// The CNN detector's boxes as the cascade's are used here: integer rectangles,
// largest first.
std::vector<cv::Rect> cnn_boxes(CnnFaceDetector& detector, const cv::Mat& gray) {
  std::vector<cv::Rect> out;
  for (const FaceBox& b : largest_first(detector.detect(gray))) out.push_back(cv::Rect(b.box));
  return out;
}

std::optional<cv::Rect> match_detection(const std::vector<cv::Rect>& found, const Shape& truth) {
  cv::Rect2f g = bounding_box(truth);
  cv::Point2f gc(g.x + g.width / 2, g.y + g.height / 2);
  float side = std::max(g.width, g.height);
  std::optional<cv::Rect> best;
  float best_d = 0.3f * side;
  for (const auto& d : found) {
    cv::Point2f dc = (cv::Point2f(d.tl()) + cv::Point2f(d.br())) * 0.5f;
    float dist = std::hypot(dc.x - gc.x, dc.y - gc.y);
    float ratio = static_cast<float>(d.width) / side;
    if (dist < best_d && ratio > 0.6f && ratio < 2.5f) {
      best_d = dist;
      best = d;
    }
  }
  return best;
}

// ------------------------------------------------------------ geometry of the starts

// The box (x, y, width) that places box_shape closest to the truth (least squares).
cv::Rect2f ideal_box(const Shape& box_shape, const Shape& truth) {
  cv::Point2f mm(0, 0), gm(0, 0);
  for (int i = 0; i < kShapePoints; ++i) {
    mm += box_shape[i];
    gm += truth[i];
  }
  mm *= 1.0f / kShapePoints;
  gm *= 1.0f / kShapePoints;
  double num = 0, den = 0;
  for (int i = 0; i < kShapePoints; ++i) {
    cv::Point2f m = box_shape[i] - mm, g = truth[i] - gm;
    num += m.x * g.x + m.y * g.y;
    den += m.x * m.x + m.y * m.y;
  }
  float w = static_cast<float>(num / den);
  cv::Point2f tl = gm - w * mm;
  return {tl.x, tl.y, w, w};
}

struct BoxError {
  float dx, dy, log_scale;  // detection relative to the ideal box, in box widths
};

cv::Rect2f perturb_box(const cv::Rect2f& ideal, const BoxError& e) {
  float w = ideal.width * std::exp(e.log_scale);
  return {ideal.x + e.dx * ideal.width, ideal.y + e.dy * ideal.width, w, w};
}

Shape procrustes_mean_of_truths(const std::vector<Face>& faces, float iod) {
  std::vector<Shape> truths;
  truths.reserve(faces.size());
  for (const Face& f : faces) truths.push_back(f.truth);
  return generalised_procrustes_mean(truths, iod);
}

// The canvas of one stage: the mean shape at `iod` pixels between the outer eye
// corners, with a margin of a whole patch plus room to drift.
FaceFrame make_frame(const Shape& unit_mean, float iod, int cell) {
  FaceFrame frame;
  Similarity scale;
  scale.a = iod;
  Shape mean = transform(scale, unit_mean);
  cv::Rect2f box = bounding_box(mean);
  float margin = static_cast<float>(2 * cell) + 0.15f * iod;
  Similarity shift;
  shift.tx = margin - box.x;
  shift.ty = margin - box.y;
  frame.reference = transform(shift, mean);
  frame.canvas_width = static_cast<int>(std::ceil(box.width + 2 * margin));
  frame.canvas_height = static_cast<int>(std::ceil(box.height + 2 * margin));
  return frame;
}

// ------------------------------------------------------------ linear algebra

// Whitened PCA basis of descriptors (rows: principal directions / sqrt(variance)).
void fit_pca(const std::vector<float>& descriptors, int dims, SdmStage& stage) {
  const Eigen::Index n = static_cast<Eigen::Index>(descriptors.size() / kDescriptorSize);
  Eigen::Map<const RowMatF> d(descriptors.data(), n, kDescriptorSize);
  Eigen::VectorXd mean = d.cast<double>().colwise().mean().transpose();
  Eigen::MatrixXd centred = d.cast<double>().rowwise() - mean.transpose();
  Eigen::MatrixXd cov = (centred.transpose() * centred) / static_cast<double>(std::max<Eigen::Index>(n - 1, 1));
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
  const Eigen::VectorXd& values = eig.eigenvalues();  // ascending
  double floor = 1e-4 * std::max(values(kDescriptorSize - 1), 1e-12);
  stage.pca_mean = mean.cast<float>();
  stage.pca_basis.resize(kDescriptorSize, dims);
  for (int k = 0; k < dims; ++k) {
    int idx = kDescriptorSize - 1 - k;
    stage.pca_basis.col(k) = (eig.eigenvectors().col(idx) / std::sqrt(std::max(values(idx), floor))).cast<float>();
  }
  set_pca_offset(stage);
}

// The jaw outline (0-16) and the brows (17-26): the points data sets place by
// conventions of their own (TrainOptions::outline_skip).
constexpr int kOutlinePoints = 27;

// TrainOptions::confidence_skip and outline_skip: whether a face's name holds the text
// (an empty text names no face).
bool name_holds(const std::string& name, const std::string& text) {
  return !text.empty() && name.find(text) != std::string::npos;
}

bool is_lid_point(int p) {
  for (const auto& eye : kEyes)
    for (const auto& pair : eye.lids)
      if (p == pair[0] || p == pair[1]) return true;
  return false;
}

// Ridge regression of Y on [X, 1]: returns W (features x outputs) and the bias.
// X^T X is accumulated over row blocks (float products, double sums) on `threads`.
// With row_weights (one per row, > 0; empty: all 1) each row counts that many times:
// the means are weighted, the centred rows scaled by the weights' roots, and lambda
// scales with the weights' sum instead of the row count.
void ridge(const RowMatF& x, const RowMatF& y, double lambda, int threads, RowMatF& weights,
           Eigen::VectorXf& bias, const Eigen::VectorXf& row_weights = Eigen::VectorXf()) {
  const Eigen::Index n = x.rows(), f = x.cols(), o = y.cols();
  const bool weighted = row_weights.size() > 0;
  const double total = weighted ? row_weights.cast<double>().sum() : static_cast<double>(n);
  Eigen::VectorXd xm, ym;
  if (weighted) {
    xm = (x.cast<double>().transpose() * row_weights.cast<double>()) / total;
    ym = (y.cast<double>().transpose() * row_weights.cast<double>()) / total;
  } else {
    xm = x.cast<double>().colwise().mean().transpose();
    ym = y.cast<double>().colwise().mean().transpose();
  }
  Eigen::RowVectorXf xmf = xm.cast<float>().transpose(), ymf = ym.cast<float>().transpose();
  constexpr Eigen::Index kBlock = 2048;
  const int blocks = static_cast<int>((n + kBlock - 1) / kBlock);
  std::vector<Eigen::MatrixXd> xtx(static_cast<size_t>(threads), Eigen::MatrixXd::Zero(f, f));
  std::vector<Eigen::MatrixXd> xty(static_cast<size_t>(threads), Eigen::MatrixXd::Zero(f, o));
  parallel_for(blocks, threads, [&](int b, int tid) {
    Eigen::Index r0 = b * kBlock, rows = std::min(kBlock, n - r0);
    Eigen::MatrixXf xc = x.middleRows(r0, rows).rowwise() - xmf;
    Eigen::MatrixXf yc = y.middleRows(r0, rows).rowwise() - ymf;
    if (weighted) {
      const Eigen::VectorXf root = row_weights.segment(r0, rows).cwiseSqrt();
      xc = root.asDiagonal() * xc;
      yc = root.asDiagonal() * yc;
    }
    Eigen::MatrixXf g(f, f);
    g.setZero();
    g.selfadjointView<Eigen::Lower>().rankUpdate(xc.transpose());
    xtx[static_cast<size_t>(tid)].triangularView<Eigen::Lower>() += g.cast<double>();
    xty[static_cast<size_t>(tid)] += (xc.transpose() * yc).cast<double>();
  });
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(f, f), rhs = Eigen::MatrixXd::Zero(f, o);
  for (int t = 0; t < threads; ++t) {
    a += xtx[static_cast<size_t>(t)];
    rhs += xty[static_cast<size_t>(t)];
  }
  a.diagonal().array() += lambda * total;
  Eigen::MatrixXd w = a.selfadjointView<Eigen::Lower>().llt().solve(rhs);  // f x o
  weights = w.cast<float>();
  bias = (ym - w.transpose() * xm).cast<float>();
}

// Reduced-rank update: the top `rank` principal directions V of the fitted
// updates X W (uncentred second moment, each row counted row_weights times);
// W ~ (W V) V^T.
void reduce_rank(const RowMatF& x, const RowMatF& w, int rank, SdmStage& stage,
                 const Eigen::VectorXf& row_weights = Eigen::VectorXf()) {
  Eigen::MatrixXf fitted = x * w;  // n x 136
  if (row_weights.size() > 0) fitted = row_weights.cwiseSqrt().asDiagonal() * fitted;
  Eigen::MatrixXd moment = (fitted.transpose() * fitted).cast<double>();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(moment);
  const int outputs = static_cast<int>(w.cols());
  Eigen::MatrixXf v(outputs, rank);
  for (int k = 0; k < rank; ++k) v.col(k) = eig.eigenvectors().col(outputs - 1 - k).cast<float>();
  stage.weights = w * v;
  stage.out_basis = v.transpose();
}

// 1-D logistic regression p = sigmoid(a s + b) by Newton's method.
void fit_logistic(const std::vector<float>& scores, const std::vector<float>& labels, float& a, float& b) {
  double pa = 1.0, pb = 0.0;
  for (int iter = 0; iter < 50; ++iter) {
    double g0 = 0, g1 = 0, h00 = 1e-6, h01 = 0, h11 = 1e-6;
    for (size_t i = 0; i < scores.size(); ++i) {
      double z = std::clamp(pa * scores[i] + pb, -30.0, 30.0);
      double p = 1.0 / (1.0 + std::exp(-z));
      double r = p - labels[i], w = p * (1 - p);
      g0 += r * scores[i];
      g1 += r;
      h00 += w * scores[i] * scores[i];
      h01 += w * scores[i];
      h11 += w;
    }
    double det = h00 * h11 - h01 * h01;
    if (std::fabs(det) < 1e-18) break;
    double da = (h11 * g0 - h01 * g1) / det, db = (h00 * g1 - h01 * g0) / det;
    pa -= da;
    pb -= db;
    if (std::fabs(da) + std::fabs(db) < 1e-9) break;
  }
  a = static_cast<float>(pa);
  b = static_cast<float>(pb);
}

std::string utc_now() {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string join_ints(const std::vector<int>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + std::to_string(v[i]);
  return s;
}

// ------------------------------------------------------------ the trainer

class Trainer {
 public:
  explicit Trainer(const TrainOptions& o)
      : opt_(o), region_budget_(static_cast<int64_t>(std::max(0, o.region_cache_mb)) << 20) {}

  SdmModel run(TrainReport& report);

 private:
  void log(const std::string& line) const {
    if (opt_.log) opt_.log(line);
  }
  void progress(int done, int total) const {
    if (opt_.progress) opt_.progress(done, total);
  }
  void load_faces();
  void detect_faces();
  bool load_detection_cache(const std::string& key, const std::vector<Face*>& faces,
                            std::vector<std::vector<cv::Rect>>& found) const;
  void save_detection_cache(const std::string& key, const std::vector<Face*>& faces,
                            const std::vector<std::vector<cv::Rect>>& found) const;
  void fit_box_mapping();
  void add_small_faces();
  void make_samples();
  std::optional<PhotometricJitter> draw_jitter(int face, int start) const;
  void prepare_at_current(Sample& s) const;
  float mean_nme(const std::vector<Sample>& samples) const;
  SdmStage fit_stage(SdmStage stage, const std::vector<Sample>& samples, bool lids_only, RowMatF& x,
                     std::vector<StageInput>& inputs) const;
  void train_stage(int t, std::vector<Sample>& samples, RowMatF* keep_features);
  void train_lead(const std::vector<Sample>& samples);
  void run_stages(const std::vector<SdmStage>& stages, std::vector<Sample>& samples, RowMatF* last_features) const;
  void restart_box_starts(std::vector<Sample>& samples) const;
  void train_confidence(const RowMatF& last_features);
  std::vector<int> confidence_columns() const;
  void measure_holdout(TrainReport& report);
  void check_confidence_on_holdout(const std::vector<std::optional<FitResult>>& fitted) const;
  void log_lead_on_holdout(const std::shared_ptr<const SdmModel>& shared) const;
  void fit_shape_prior();
  void refit_points(const std::vector<Sample>& samples, const RowMatF& x, const RowMatF& y,
                    const Eigen::VectorXf& row_weights, const std::function<bool(const Sample&)>& counted,
                    const std::function<bool(int)>& refitted, RowMatF& weights, Eigen::VectorXf& bias) const;
  bool skips_outline(const Sample& s) const;
  Eigen::VectorXf sample_weights(const std::vector<Sample>& samples) const;

  TrainOptions opt_;
  // Before the samples: their kept regions give their bytes back to it when they go.
  mutable RegionBudget region_budget_;
  std::vector<Face> train_, holdout_;  // train_ holds each face and then its mirror image
  std::vector<BoxError> box_errors_;
  std::vector<Sample> samples_;
  Shape unit_mean_;  // Procrustes mean shape, inter-ocular distance 1, centred at 0
  // train_ holds originals_ faces, then their mirrors, then (optionally) reduced copies.
  int originals_ = 0;
  bool is_full_size(int face) const { return face < 2 * originals_; }
  int regular_starts(int face) const { return is_full_size(face) ? opt_.augment : opt_.small_starts; }
  SdmModel model_;
};

void Trainer::load_faces() {
  auto list = list_annotated_faces(opt_.data_dir);
  std::vector<Face> all(list.size());
  parallel_for(static_cast<int>(list.size()), opt_.threads, [&](int i, int) {
    all[i].name = list[i].name;
    all[i].gray = load_gray(list[i].image_path);
    all[i].truth = read_pts(list[i].pts_path);
  });
  for (size_t i = 0; i < all.size(); ++i) {
    bool held = opt_.holdout_every > 0 &&
                i % static_cast<size_t>(opt_.holdout_every) == static_cast<size_t>(opt_.holdout_offset);
    (held ? holdout_ : train_).push_back(std::move(all[i]));
  }
  size_t originals = train_.size();
  originals_ = static_cast<int>(originals);
  for (size_t i = 0; i < originals; ++i) {
    Face m;
    if (opt_.one_view) {
      // A second copy with its own starts, so the layout (each face, then its
      // partner) stays the one every later step indexes by.
      m.name = train_[i].name + "#copy";
      m.gray = train_[i].gray;
      m.truth = train_[i].truth;
    } else {
      m.name = train_[i].name + "#mirror";
      cv::flip(train_[i].gray, m.gray, 1);
      m.truth = mirror_shape(train_[i].truth, m.gray.cols);
    }
    train_.push_back(std::move(m));
  }
  log(format("faces: %zu training (+ %zu %s), %zu held out", originals, originals,
             opt_.one_view ? "copies, one view: no mirror images" : "mirrored", holdout_.size()));
}

void Trainer::detect_faces() {
  // The detector runs on the original images only: a mirrored face gets the
  // mirrored boxes (the cascade is nearly symmetric; half the cost).
  size_t originals = train_.size() / 2;
  std::vector<Face*> all;
  for (size_t i = 0; i < originals; ++i) all.push_back(&train_[i]);
  for (auto& f : holdout_) all.push_back(&f);
  std::vector<std::vector<cv::Rect>> found(all.size());
  const bool cnn = !opt_.cnn_detector.empty();
  const std::string detector_name = cnn ? std::filesystem::path(opt_.cnn_detector).filename().string()
                                        : FaceDetector(opt_.detector).cascade_file_name();
  std::string key = format("facetrack-detections v1 %s %d %g %g", detector_name.c_str(),
                           opt_.detector.min_face_px, opt_.detector.scale_step, opt_.detector.coarse_step);
  if (!load_detection_cache(key, all, found)) {
    // One detector per thread (neither kind is reentrant).
    std::vector<std::function<std::vector<cv::Rect>(const cv::Mat&)>> detect;
    for (int t = 0; t < opt_.threads; ++t) {
      if (cnn) {
        CnnDetectorOptions o;
        o.model_path = opt_.cnn_detector;
        auto d = std::make_shared<CnnFaceDetector>(o);
        detect.push_back([d](const cv::Mat& gray) { return cnn_boxes(*d, gray); });
      } else {
        auto d = std::make_shared<FaceDetector>(opt_.detector);
        detect.push_back([d](const cv::Mat& gray) { return d->detect(gray); });
      }
    }
    std::atomic<int> done{0};
    parallel_for(static_cast<int>(all.size()), opt_.threads, [&](int i, int tid) {
      found[static_cast<size_t>(i)] = detect[static_cast<size_t>(tid)](all[static_cast<size_t>(i)]->gray);
      int d = ++done;
      if (tid == 0) progress(d, static_cast<int>(all.size()));
    });
    progress(static_cast<int>(all.size()), static_cast<int>(all.size()));
    save_detection_cache(key, all, found);
  }
  for (size_t i = 0; i < all.size(); ++i) {
    Face& f = *all[i];
    if (!found[i].empty()) f.largest = found[i].front();
    f.matched = match_detection(found[i], f.truth);
    if (i < originals) {
      Face& m = train_[originals + i];
      std::vector<cv::Rect> mirrored;
      for (const auto& r : found[i])
        mirrored.push_back(opt_.one_view ? r : cv::Rect(f.gray.cols - r.x - r.width, r.y, r.width, r.height));
      if (!mirrored.empty()) m.largest = mirrored.front();
      m.matched = match_detection(mirrored, m.truth);
    }
  }
  int matched = 0;
  for (const auto& f : train_) matched += f.matched ? 1 : 0;
  log(format("detector %s: found the face on %d of %zu training images (mirrors included)", detector_name.c_str(),
             matched, train_.size()));
  model_.detector_cascade = detector_name;
  model_.detector_min_face_px = opt_.detector.min_face_px;
}

// Optional cache of the detector's boxes (TrainOptions::detection_cache), valid
// only for the same detector settings and the same face names.
bool Trainer::load_detection_cache(const std::string& key, const std::vector<Face*>& faces,
                                   std::vector<std::vector<cv::Rect>>& found) const {
  if (opt_.detection_cache.empty()) return false;
  std::ifstream in(opt_.detection_cache);
  std::string header;
  if (!in || !std::getline(in, header) || header != key) return false;
  for (size_t i = 0; i < faces.size(); ++i) {
    std::string name;
    size_t n = 0;
    if (!(in >> name >> n) || name != faces[i]->name || n > 1000) return false;
    found[i].resize(n);
    for (auto& r : found[i])
      if (!(in >> r.x >> r.y >> r.width >> r.height)) return false;
  }
  log("detections read from " + opt_.detection_cache);
  return true;
}

void Trainer::save_detection_cache(const std::string& key, const std::vector<Face*>& faces,
                                   const std::vector<std::vector<cv::Rect>>& found) const {
  if (opt_.detection_cache.empty()) return;
  // Written aside and renamed into place: trainings running side by side may
  // share one cache, and a reader must never see half a file.
  std::string tmp = opt_.detection_cache + format(".%d.tmp", static_cast<int>(::getpid()));
  {
    std::ofstream out(tmp);
    out << key << "\n";
    for (size_t i = 0; i < faces.size(); ++i) {
      out << faces[i]->name << " " << found[i].size();
      for (const auto& r : found[i]) out << " " << r.x << " " << r.y << " " << r.width << " " << r.height;
      out << "\n";
    }
    if (!out.flush()) {
      log("cannot write the detection cache " + opt_.detection_cache);
      return;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, opt_.detection_cache, ec);
  if (ec) log("cannot write the detection cache " + opt_.detection_cache + ": " + ec.message());
}

void Trainer::fit_box_mapping() {
  Eigen::VectorXd acc = Eigen::VectorXd::Zero(kShapeDims);
  int n = 0;
  for (const auto& f : train_) {
    if (!f.matched) continue;
    const cv::Rect& d = *f.matched;
    Shape s;
    for (int i = 0; i < kShapePoints; ++i)
      s[i] = {(f.truth[i].x - static_cast<float>(d.x)) / static_cast<float>(d.width),
              (f.truth[i].y - static_cast<float>(d.y)) / static_cast<float>(d.width)};
    acc += as_vector(s).cast<double>();
    ++n;
  }
  if (n < 10) throw Error(Status::kInvalidArgument, format("the detector found only %d training faces", n));
  as_vector(model_.box_shape) = (acc / n).cast<float>();
  for (const auto& f : train_) {
    if (!f.matched) continue;
    cv::Rect2f ideal = ideal_box(model_.box_shape, f.truth);
    const cv::Rect& d = *f.matched;
    box_errors_.push_back({(static_cast<float>(d.x) - ideal.x) / ideal.width,
                           (static_cast<float>(d.y) - ideal.y) / ideal.width,
                           std::log(static_cast<float>(d.width) / ideal.width)});
  }
  double sx = 0, sy = 0, ss = 0;
  for (const auto& e : box_errors_) {
    sx += e.dx * e.dx;
    sy += e.dy * e.dy;
    ss += e.log_scale * e.log_scale;
  }
  double m = static_cast<double>(box_errors_.size());
  log(format("box -> shape mapping fitted on %d detections; detector error rms: x %.3f, y %.3f, log-scale %.3f", n,
             std::sqrt(sx / m), std::sqrt(sy / m), std::sqrt(ss / m)));
}

bool shows_a_shut_eye(const Shape& truth) {
  return std::min(eye_aspect(truth, kEyes[0]), eye_aspect(truth, kEyes[1])) < kShutEyeAspect;
}

void Trainer::make_samples() {
  const int faces = static_cast<int>(train_.size());
  // Full-size faces (and mirrors) get `augment` starts each, their reduced copies `small_starts`.
  // Full-size faces with a shut eye get `shut_eye_starts` more: the last ones of
  // their schedule, whose kinds below are shared out over all of its starts (so
  // such a face's first `augment` starts hold more box starts than another's).
  std::vector<size_t> first(static_cast<size_t>(faces) + 1, 0);
  int shut_eye_faces = 0;
  for (int fi = 0; fi < faces; ++fi) {
    int starts = regular_starts(fi);
    if (is_full_size(fi) && opt_.shut_eye_starts > 0 && shows_a_shut_eye(train_[static_cast<size_t>(fi)].truth)) {
      starts += opt_.shut_eye_starts;
      ++shut_eye_faces;
    }
    first[static_cast<size_t>(fi) + 1] = first[static_cast<size_t>(fi)] + static_cast<size_t>(starts);
  }
  if (opt_.shut_eye_starts > 0)
    log(format("%d faces with a shut eye (mirrors included): %d more starts each", shut_eye_faces, opt_.shut_eye_starts));
  samples_.resize(first.back());
  parallel_for(faces, opt_.threads, [&](int fi, int) {
    const Face& f = train_[static_cast<size_t>(fi)];
    cv::Rect2f ideal = ideal_box(model_.box_shape, f.truth);
    const int L = static_cast<int>(first[static_cast<size_t>(fi) + 1] - first[static_cast<size_t>(fi)]);
    const int regular = regular_starts(fi);
    for (int l = 0; l < L; ++l) {
      std::mt19937 rng = rng_for(opt_.seed, static_cast<uint32_t>(fi), static_cast<uint32_t>(l));
      std::normal_distribution<float> gauss(0.0f, 1.0f);
      std::uniform_int_distribution<size_t> pick_error(0, box_errors_.size() - 1);
      std::uniform_int_distribution<int> pick_face(0, faces - 1);
      BoxError e = box_errors_[pick_error(rng)];
      e.dx += 0.02f * gauss(rng);
      e.dy += 0.02f * gauss(rng);
      e.log_scale += 0.03f * gauss(rng);
      cv::Rect2f box = perturb_box(ideal, e);
      Shape start;
      bool from_box = true;
      if (l == 0 && f.matched) {
        start = shape_in_box(model_.box_shape, cv::Rect2f(*f.matched));  // exactly what inference sees
      } else if (l < (6 * L + 9) / 10) {
        start = shape_in_box(model_.box_shape, box);
      } else if (l < (8 * L + 9) / 10) {
        // Another face's shape, expressed in its own ideal box, placed in this box.
        const Face& other = train_[static_cast<size_t>(pick_face(rng))];
        cv::Rect2f ob = ideal_box(model_.box_shape, other.truth);
        Shape in_box;
        for (int i = 0; i < kShapePoints; ++i)
          in_box[i] = {(other.truth[i].x - ob.x) / ob.width, (other.truth[i].y - ob.y) / ob.width};
        start = shape_in_box(in_box, box);
      } else {
        // Tracking mode: the reference aligned to the face, moved as between two frames.
        Similarity to_face = estimate_similarity(model_.frame.reference, f.truth);
        float iod = inter_ocular(f.truth);
        float rot = 0.08f * gauss(rng), sc = std::exp(0.05f * gauss(rng));
        Similarity motion;
        motion.a = sc * std::cos(rot);
        motion.b = sc * std::sin(rot);
        cv::Point2f c = bounding_box(f.truth).tl() + cv::Point2f(bounding_box(f.truth).size()) * 0.5f;
        cv::Point2f moved = motion.apply(c);
        motion.tx = c.x - moved.x + 0.05f * iod * gauss(rng);
        motion.ty = c.y - moved.y + 0.05f * iod * gauss(rng);
        start = transform(to_face.then(motion), model_.frame.reference);
        from_box = false;
      }
      Sample& s = samples_[first[static_cast<size_t>(fi)] + static_cast<size_t>(l)];
      s.face = fi;
      s.shut_eye_extra = l >= regular;
      s.from_box = from_box;
      s.start = s.current = start;
      s.jitter = draw_jitter(fi, l);
      prepare_at_current(s);
    }
  });
}

// The jitter of start `start` of face `face`, on photometric_share of the
// starts: a random stream of its own, so the starts themselves do not depend on
// whether there is any.
std::optional<PhotometricJitter> Trainer::draw_jitter(int face, int start) const {
  if (!(opt_.photometric_share > 0.0f)) return std::nullopt;
  std::mt19937 rng = rng_for(opt_.seed ^ 0x9407u, static_cast<uint32_t>(face), static_cast<uint32_t>(start));
  if (!(std::uniform_real_distribution<float>(0.0f, 1.0f)(rng) < opt_.photometric_share)) return std::nullopt;
  return draw_photometric_jitter(rng);
}

// The sample's stages read its face region as prepared around its current shape.
void Trainer::prepare_at_current(Sample& s) const {
  s.source = train_[static_cast<size_t>(s.face)].gray;
  s.prepared_around = s.current;
  s.kept.reset();
}

// Webcam-size copies: training faces are large (median 123 px between the outer
// eye corners) while a face before a 640x480 webcam spans about 40-90 px, and a
// canvas at 64 px then holds less detail than the training faces show it. Each
// face (and mirror) larger than a target drawn from [small_iod_lo, small_iod_hi]
// gets a copy reduced by area averaging to that size, with its truth and boxes.
void Trainer::add_small_faces() {
  if (opt_.small_starts <= 0) return;
  const int n = static_cast<int>(train_.size());
  std::vector<std::optional<Face>> small(static_cast<size_t>(n));
  parallel_for(n, opt_.threads, [&](int fi, int) {
    const Face& f = train_[static_cast<size_t>(fi)];
    std::mt19937 rng = rng_for(opt_.seed ^ 0x5a11u, static_cast<uint32_t>(fi), 0);
    float target = std::uniform_real_distribution<float>(opt_.small_iod_lo, opt_.small_iod_hi)(rng);
    float k = target / inter_ocular(f.truth);
    if (!(k < 0.95f)) return;
    Face c;
    c.name = f.name + "#small";
    cv::Size size(std::max(1, static_cast<int>(std::lround(static_cast<float>(f.gray.cols) * k))),
                  std::max(1, static_cast<int>(std::lround(static_cast<float>(f.gray.rows) * k))));
    cv::resize(f.gray, c.gray, size, 0, 0, cv::INTER_AREA);
    const float kx = static_cast<float>(size.width) / static_cast<float>(f.gray.cols);
    const float ky = static_cast<float>(size.height) / static_cast<float>(f.gray.rows);
    // Area averaging maps pixel centres as x' = (x + 0.5) k - 0.5.
    for (int i = 0; i < kShapePoints; ++i)
      c.truth[i] = {(f.truth[i].x + 0.5f) * kx - 0.5f, (f.truth[i].y + 0.5f) * ky - 0.5f};
    auto scaled = [&](const std::optional<cv::Rect>& r) -> std::optional<cv::Rect> {
      if (!r) return std::nullopt;
      auto times = [](int v, float by) { return static_cast<int>(std::lround(static_cast<float>(v) * by)); };
      return cv::Rect(times(r->x, kx), times(r->y, ky), std::max(1, times(r->width, kx)),
                      std::max(1, times(r->height, ky)));
    };
    c.matched = scaled(f.matched);
    c.largest = scaled(f.largest);
    small[static_cast<size_t>(fi)] = std::move(c);
  });
  int added = 0;
  for (auto& c : small)
    if (c) {
      train_.push_back(std::move(*c));
      ++added;
    }
  log(format("%d webcam-size copies (%g-%g px between the outer eye corners), %d starts each", added,
             opt_.small_iod_lo, opt_.small_iod_hi, opt_.small_starts));
}

float Trainer::mean_nme(const std::vector<Sample>& samples) const {
  double sum = 0;
  for (const auto& s : samples) sum += nme(s.current, train_[static_cast<size_t>(s.face)].truth);
  return static_cast<float>(sum / static_cast<double>(samples.size()));
}

// A stage's regression on the samples where they are now (the samples do not
// move): the PCA basis of the described points' descriptors, the features x
// and normalised residual targets of every sample, the ridge regression (eq. 3),
// reduced to the stage's rank. `inputs` receives each sample's StageInput.
SdmStage Trainer::fit_stage(SdmStage stage, const std::vector<Sample>& samples, bool lids_only, RowMatF& x,
                            std::vector<StageInput>& inputs) const {
  const int n = static_cast<int>(samples.size());
  const size_t values = static_cast<size_t>(stage.point_count()) * kDescriptorSize;
  std::vector<FeatureScratch> scratch(static_cast<size_t>(opt_.threads));
  std::vector<std::vector<float>> desc(static_cast<size_t>(opt_.threads), std::vector<float>(values));
  // PCA basis from an evenly spaced subset of the starts.
  const int pca_samples = std::min(n, 1500);
  std::vector<float> pca_data(static_cast<size_t>(pca_samples) * values);
  parallel_for(pca_samples, opt_.threads, [&](int i, int tid) {
    const Sample& s = samples[static_cast<size_t>(static_cast<int64_t>(i) * n / pca_samples)];
    describe_shape(prepared_region(s, model_.frame, region_budget_), s.current, stage.frame, stage.cell, stage.norm, scratch[static_cast<size_t>(tid)],
                   &pca_data[static_cast<size_t>(i) * values], stage.points);
  });
  fit_pca(pca_data, opt_.pca_dims, stage);
  pca_data = {};
  // Features and normalised residual targets of every start.
  x.resize(n, stage.feature_size());
  RowMatF y(n, kShapeDims);
  inputs.assign(static_cast<size_t>(n), StageInput{});
  std::atomic<int> done{0};
  parallel_for(n, opt_.threads, [&](int i, int tid) {
    const Sample& s = samples[static_cast<size_t>(i)];
    float* d = desc[static_cast<size_t>(tid)].data();
    StageInput in = describe_shape(prepared_region(s, model_.frame, region_budget_), s.current, stage.frame, stage.cell, stage.norm,
                                   scratch[static_cast<size_t>(tid)], d, stage.points);
    project_descriptors(stage, d, x.row(i).data());
    Shape target = transform(in.to_canvas, train_[static_cast<size_t>(s.face)].truth);
    y.row(i) = (as_vector(target) - as_vector(in.corners)).transpose();
    inputs[static_cast<size_t>(i)] = in;
    int k = ++done;
    if (tid == 0 && k % 512 < opt_.threads) progress(k, n);
  });
  progress(n, n);
  RowMatF full;
  const Eigen::VectorXf row_weights = sample_weights(samples);
  ridge(x, y, opt_.lambda, opt_.threads, full, stage.bias, row_weights);
  if (lids_only) refit_points(samples, x, y, row_weights, [](const Sample& s) { return !s.shut_eye_extra; },
                              [](int p) { return !is_lid_point(p); }, full, stage.bias);
  if (!opt_.outline_skip.empty())
    refit_points(samples, x, y, row_weights,
                 [&](const Sample& s) { return !skips_outline(s) && !(lids_only && s.shut_eye_extra); },
                 [](int p) { return p < kOutlinePoints; }, full, stage.bias);
  reduce_rank(x, full, opt_.rank, stage, row_weights);
  // The training error and the held-out figures are then those of the loaded model.
  if (!pack_half_weights(stage)) throw Error(Status::kInternal, "stage weights beyond the half-float range");
  return stage;
}

void Trainer::train_stage(int t, std::vector<Sample>& samples, RowMatF* keep_features) {
  SdmStage spec;
  spec.cell = opt_.cells[static_cast<size_t>(t)];
  spec.norm = opt_.descriptor_norm;
  spec.frame = make_frame(unit_mean_, opt_.iods[static_cast<size_t>(t)], spec.cell);
  RowMatF x;
  std::vector<StageInput> inputs;
  SdmStage stage = fit_stage(std::move(spec), samples, opt_.shut_eye_lids_only, x, inputs);
  const int n = static_cast<int>(samples.size());
  parallel_for(n, opt_.threads, [&](int i, int) {
    Shape moved = apply_stage(stage, inputs[static_cast<size_t>(i)], x.row(i).data());
    samples[static_cast<size_t>(i)].current = between_stages(model_, t + 1 < opt_.stages, moved);
  });
  if (keep_features != nullptr) *keep_features = std::move(x);
  model_.stages.push_back(std::move(stage));
}

// The detection lead, from the starts of the first stage (where a detector box
// or the other starts put the mean shape), which it leaves where they are: its
// only use is to place a box's start before the cascade restarts.
void Trainer::train_lead(const std::vector<Sample>& samples) {
  SdmStage spec;
  spec.cell = opt_.lead_cell;
  spec.norm = opt_.descriptor_norm;
  spec.frame = make_frame(unit_mean_, opt_.lead_iod, spec.cell);
  spec.points = opt_.lead_points;
  RowMatF x;
  std::vector<StageInput> inputs;
  model_.lead = fit_stage(std::move(spec), samples, false, x, inputs);
  double sum = 0;
  for (size_t i = 0; i < samples.size(); ++i) {
    const Shape placed = apply_stage(*model_.lead, inputs[i], x.row(static_cast<Eigen::Index>(i)).data());
    sum += nme(placed, train_[static_cast<size_t>(samples[i].face)].truth);
  }
  log(format("detection lead (%zu points, canvas %g px, cell %d): training NME %.2f%%", opt_.lead_points.size(),
             opt_.lead_iod, opt_.lead_cell, 100.0 * sum / static_cast<double>(samples.size())));
}

// The outputs of the points `refitted` names fitted again on the samples `counted`
// keeps, in place of the fit on all samples, so that the other samples teach the
// other points only. With shut_eye_lids_only: every point but the lids without the
// shut-eye faces' extra starts. With outline_skip: the jaw and brows without the
// named faces' starts (and without the extra starts, if those teach the lids only).
// row_weights are the joint fit's (sample_weights), each kept sample's weight kept.
void Trainer::refit_points(const std::vector<Sample>& samples, const RowMatF& x, const RowMatF& y,
                           const Eigen::VectorXf& row_weights, const std::function<bool(const Sample&)>& counted,
                           const std::function<bool(int)>& refitted, RowMatF& weights, Eigen::VectorXf& bias) const {
  std::vector<Eigen::Index> kept;
  for (size_t i = 0; i < samples.size(); ++i)
    if (counted(samples[i])) kept.push_back(static_cast<Eigen::Index>(i));
  if (kept.size() == samples.size()) return;
  if (kept.empty()) throw Error(Status::kInvalidArgument, "no training start is left to fit the refitted points");
  RowMatF xr(static_cast<Eigen::Index>(kept.size()), x.cols()), yr(static_cast<Eigen::Index>(kept.size()), y.cols());
  Eigen::VectorXf kept_weights(row_weights.size() > 0 ? static_cast<Eigen::Index>(kept.size()) : 0);
  for (size_t r = 0; r < kept.size(); ++r) {
    xr.row(static_cast<Eigen::Index>(r)) = x.row(kept[r]);
    yr.row(static_cast<Eigen::Index>(r)) = y.row(kept[r]);
    if (kept_weights.size() > 0) kept_weights[static_cast<Eigen::Index>(r)] = row_weights[kept[r]];
  }
  RowMatF part_weights;
  Eigen::VectorXf part_bias;
  ridge(xr, yr, opt_.lambda, opt_.threads, part_weights, part_bias, kept_weights);
  for (int p = 0; p < kShapePoints; ++p) {
    if (!refitted(p)) continue;
    for (int c = 2 * p; c < 2 * p + 2; ++c) {
      weights.col(c) = part_weights.col(c);
      bias[c] = part_bias[c];
    }
  }
}

bool Trainer::skips_outline(const Sample& s) const {
  return name_holds(train_[static_cast<size_t>(s.face)].name, opt_.outline_skip);
}

// Each sample's weight in the stages' regressions (TrainOptions::weighted_faces), or an
// empty vector when every weight is 1 (the unweighted fit, unchanged to the bit).
Eigen::VectorXf Trainer::sample_weights(const std::vector<Sample>& samples) const {
  if (opt_.weighted_faces.empty() || opt_.weighted_faces_weight == 1.0f) return {};
  Eigen::VectorXf w = Eigen::VectorXf::Ones(static_cast<Eigen::Index>(samples.size()));
  bool any = false;
  for (size_t i = 0; i < samples.size(); ++i) {
    if (!name_holds(train_[static_cast<size_t>(samples[i].face)].name, opt_.weighted_faces)) continue;
    w[static_cast<Eigen::Index>(i)] = opt_.weighted_faces_weight;
    any = true;
  }
  return any ? w : Eigen::VectorXf();
}

// Detection mode's restart (SdmRegressor::fit_restarted) of the starts from a
// box, once the lead stages are trained: each starts again from the reference
// aligned to where the lead stages took it, prepared around that start, and
// runs the lead stages again, so the next stage trains on the shapes detection
// mode gives it. Tracking-mode starts go on as they are.
void Trainer::restart_box_starts(std::vector<Sample>& samples) const {
  std::vector<Sample*> restarted;
  for (auto& s : samples)
    if (s.from_box) restarted.push_back(&s);
  std::vector<Sample> moved(restarted.size());
  parallel_for(static_cast<int>(restarted.size()), opt_.threads, [&](int i, int) {
    Sample& s = moved[static_cast<size_t>(i)];
    s = *restarted[static_cast<size_t>(i)];
    s.current = aligned_reference(model_.frame, s.current);
    prepare_at_current(s);
  });
  RowMatF unused;
  run_stages(model_.stages, moved, &unused);
  for (size_t i = 0; i < restarted.size(); ++i) *restarted[i] = std::move(moved[i]);
  log(format("%zu starts from a box restarted after stage %zu, as detection mode does: mean NME %.2f%%",
             restarted.size(), model_.stages.size(), 100.0 * mean_nme(samples)));
}

// Runs trained stages on samples (no training), keeping the last stage's features.
void Trainer::run_stages(const std::vector<SdmStage>& stages, std::vector<Sample>& samples, RowMatF* last) const {
  std::vector<FeatureScratch> scratch(static_cast<size_t>(opt_.threads));
  std::vector<std::vector<float>> desc(static_cast<size_t>(opt_.threads),
                                       std::vector<float>(kShapePoints * kDescriptorSize));
  const int n = static_cast<int>(samples.size());
  last->resize(n, stages.back().feature_size());
  parallel_for(n, opt_.threads, [&](int i, int tid) {
    Sample& s = samples[static_cast<size_t>(i)];
    std::vector<float> phi(static_cast<size_t>(stages.back().feature_size()));
    const PreparedFace region = prepared_region(s, model_.frame, region_budget_);
    for (size_t t = 0; t < stages.size(); ++t) {
      float* d = desc[static_cast<size_t>(tid)].data();
      StageInput in = describe_shape(region, s.current, stages[t].frame, stages[t].cell, stages[t].norm,
                                     scratch[static_cast<size_t>(tid)], d);
      phi.resize(static_cast<size_t>(stages[t].feature_size()));
      project_descriptors(stages[t], d, phi.data());
      if (t + 1 == stages.size()) last->row(i) = Eigen::Map<Eigen::RowVectorXf>(phi.data(), static_cast<Eigen::Index>(phi.size()));
      s.current = between_stages(model_, t + 1 < static_cast<size_t>(opt_.stages), apply_stage(stages[t], in, phi.data()));
    }
  });
}

void Trainer::train_confidence(const RowMatF& positives_features) {
  // Probes: starts far from the face, on the background or on a part of the face,
  // run through the cascade like real inputs; labelled by where their last-stage
  // input actually sits.
  const int faces = originals_;  // originals only
  const int per_face = kProbeKinds;  // one of each kind per face
  std::vector<Sample> probes = make_probes(train_, faces, per_face, opt_.seed ^ 0xc0ffeeu, model_.frame, opt_.threads);
  RowMatF probe_features;
  run_stages(model_.stages, probes, &probe_features);
  // Class 1: the training starts (their last-stage inputs) that sit on the face.
  std::vector<std::pair<const float*, float>> rows;
  const int fsize = static_cast<int>(positives_features.cols());
  // Labels follow where the final shape ends: on the face (< 0.08) or far off (> 0.25).
  int positives = 0, negatives = 0;
  int skipped = 0;
  auto add = [&](const Sample& s, const float* features) {
    const Face& face = train_[static_cast<size_t>(s.face)];
    if (name_holds(face.name, opt_.confidence_skip)) {
      ++skipped;
      return;
    }
    float e = nme(s.current, face.truth);
    if (e > 0.25f) {
      rows.emplace_back(features, 0.0f);
      ++negatives;
    } else if (e < 0.08f) {
      rows.emplace_back(features, 1.0f);
      ++positives;
    }
  };
  for (int i = 0; i < static_cast<int>(samples_.size()); i += 3)
    add(samples_[static_cast<size_t>(i)], positives_features.row(i).data());
  for (int i = 0; i < static_cast<int>(probes.size()); ++i) add(probes[static_cast<size_t>(i)], probe_features.row(i).data());
  const std::vector<int> columns = confidence_columns();
  const auto used = static_cast<Eigen::Index>(columns.size());
  RowMatF x(static_cast<Eigen::Index>(rows.size()), used), y(static_cast<Eigen::Index>(rows.size()), 1);
  for (size_t i = 0; i < rows.size(); ++i) {
    for (Eigen::Index c = 0; c < used; ++c) x(static_cast<Eigen::Index>(i), c) = rows[i].first[columns[static_cast<size_t>(c)]];
    y(static_cast<Eigen::Index>(i), 0) = rows[i].second;
  }
  RowMatF w;
  Eigen::VectorXf b;
  ridge(x, y, opt_.confidence_ridge, opt_.threads, w, b);
  model_.confidence.weights = Eigen::VectorXf::Zero(fsize);
  for (Eigen::Index c = 0; c < used; ++c) model_.confidence.weights(columns[static_cast<size_t>(c)]) = w(c, 0);
  model_.confidence.bias = b(0);
  std::vector<float> scores(rows.size()), labels(rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    scores[i] = w.col(0).dot(x.row(static_cast<Eigen::Index>(i)).transpose()) + model_.confidence.bias;
    labels[i] = rows[i].second;
  }
  fit_logistic(scores, labels, model_.confidence.logistic_a, model_.confidence.logistic_b);
  int right = 0;
  for (size_t i = 0; i < rows.size(); ++i)
    right += ((confidence_of(model_.confidence, rows[i].first) >= 0.5f) == (labels[i] > 0.5f)) ? 1 : 0;
  log(format("confidence classifier: %d aligned, %d misaligned samples, %d of %d features; %.1f%% classified right",
             positives, negatives, static_cast<int>(used), fsize, 100.0 * right / static_cast<double>(rows.size())));
  if (skipped > 0) log(format("confidence classifier: %d rows of faces named *%s* left out", skipped, opt_.confidence_skip.c_str()));
}

// The last stage's feature columns the confidence classifier reads: all, or
// with confidence_yaw_deg those of the points visible at that yaw.
std::vector<int> Trainer::confidence_columns() const {
  const SdmStage& last = model_.stages.back();
  std::vector<int> columns;
  std::array<uint8_t, kShapePoints> visible;
  visible.fill(1);
  if (opt_.confidence_yaw_deg) visible = visible_landmarks_at_yaw(*opt_.confidence_yaw_deg);
  for (int k = 0; k < last.point_count(); ++k) {
    const int point = last.points.empty() ? k : last.points[static_cast<size_t>(k)];
    if (!visible[static_cast<size_t>(point)]) continue;
    for (int d = 0; d < last.dims(); ++d) columns.push_back(k * last.dims() + d);
  }
  return columns;
}

void Trainer::fit_shape_prior() {
  if (opt_.shape_prior_noise <= 0.0f) return;
  std::vector<Shape> shapes;
  for (int i = 0; i < originals_; ++i) shapes.push_back(train_[static_cast<size_t>(i)].truth);
  model_.shape_prior = ShapePrior::fit(with_shut_eye_copies(shapes), opt_.shape_prior_noise);
  model_.prior_every_stage = opt_.prior_every_stage;
  log(format("shape prior: %zu faces and their shut-eye copies, landmark noise %g inter-ocular distances",
             shapes.size(), opt_.shape_prior_noise));
}

void Trainer::measure_holdout(TrainReport& report) {
  model_.residual_std_iod.fill(0.0f);
  if (holdout_.empty()) return;
  auto shared = std::make_shared<const SdmModel>(model_);
  std::vector<std::optional<FitResult>> fitted(holdout_.size());
  parallel_for(static_cast<int>(holdout_.size()), opt_.threads, [&](int i, int) {
    const Face& f = holdout_[static_cast<size_t>(i)];
    if (!f.largest) return;
    SdmRegressor regressor(shared);
    fitted[static_cast<size_t>(i)] = regressor.fit_restarted(
        f.gray, shape_in_box(model_.box_shape, cv::Rect2f(*f.largest)), opt_.train_restart ? kDetectionLeadStages : 0);
  });
  std::array<double, kShapePoints> sq{};
  double nme_sum = 0;
  int n = 0;
  for (size_t i = 0; i < holdout_.size(); ++i) {
    if (!fitted[i]) continue;
    const Shape& truth = holdout_[i].truth;
    float iod = inter_ocular(truth);
    for (int p = 0; p < kShapePoints; ++p) {
      cv::Point2f d = (fitted[i]->shape[p] - truth[p]) * (1.0f / iod);
      sq[static_cast<size_t>(p)] += 0.5 * (d.x * d.x + d.y * d.y);
    }
    nme_sum += nme(fitted[i]->shape, truth);
    ++n;
  }
  report.holdout_faces = static_cast<int>(holdout_.size());
  report.holdout_missed = static_cast<int>(holdout_.size()) - n;
  if (n == 0) return;
  for (int p = 0; p < kShapePoints; ++p)
    model_.residual_std_iod[static_cast<size_t>(p)] = static_cast<float>(std::sqrt(sq[static_cast<size_t>(p)] / n));
  report.holdout_nme = static_cast<float>(nme_sum / n);
  log(format("held-out faces: %d fitted (%d without a detection), mean NME %.2f%%", n, report.holdout_missed,
             100.0 * report.holdout_nme));
  if (model_.lead) log_lead_on_holdout(shared);
  check_confidence_on_holdout(fitted);
}

// Detection mode on the held-out faces' largest boxes, placed by the detection
// lead and by the cascade's first stage: the two mean NMEs, for the log.
void Trainer::log_lead_on_holdout(const std::shared_ptr<const SdmModel>& shared) const {
  std::vector<double> by_lead(holdout_.size(), -1.0), by_stage(holdout_.size(), -1.0);
  parallel_for(static_cast<int>(holdout_.size()), opt_.threads, [&](int i, int) {
    const Face& f = holdout_[static_cast<size_t>(i)];
    if (!f.largest) return;
    SdmRegressor regressor(shared);
    const Shape start = shape_in_box(model_.box_shape, cv::Rect2f(*f.largest));
    by_lead[static_cast<size_t>(i)] = nme(regressor.fit_restarted(f.gray, start, kDetectionLeadStages, true).shape, f.truth);
    by_stage[static_cast<size_t>(i)] =
        nme(regressor.fit_restarted(f.gray, start, kDetectionLeadStages, false).shape, f.truth);
  });
  double lead_sum = 0, stage_sum = 0;
  int n = 0;
  for (size_t i = 0; i < holdout_.size(); ++i) {
    if (by_lead[i] < 0) continue;
    lead_sum += by_lead[i];
    stage_sum += by_stage[i];
    ++n;
  }
  if (n == 0) return;
  log(format("held-out faces, detection mode: mean NME %.2f%% placed by the detection lead, %.2f%% by stage 1",
             100.0 * lead_sum / n, 100.0 * stage_sum / n));
}

// The confidence classifier on faces it never saw: how many good held-out fits
// it would reject, and how many probes that end off the face (each kind of
// make_probes) it would accept at the default threshold 0.5.
void Trainer::check_confidence_on_holdout(const std::vector<std::optional<FitResult>>& fitted) const {
  int good = 0, good_rejected = 0;
  for (size_t i = 0; i < holdout_.size(); ++i) {
    if (!fitted[i] || nme(fitted[i]->shape, holdout_[i].truth) >= 0.08f) continue;
    ++good;
    if (fitted[i]->confidence < 0.5f) ++good_rejected;
  }
  std::vector<Sample> probes = make_probes(holdout_, static_cast<int>(holdout_.size()), kProbeKinds, opt_.seed ^ 0xbadfaceu,
                                           model_.frame, opt_.threads);
  RowMatF features;
  run_stages(model_.stages, probes, &features);
  std::array<int, kProbeKinds> off{}, accepted{};
  for (size_t i = 0; i < probes.size(); ++i) {
    if (nme(probes[i].current, holdout_[static_cast<size_t>(probes[i].face)].truth) <= 0.25f) continue;
    const size_t kind = i % kProbeKinds;
    ++off[kind];
    if (confidence_of(model_.confidence, features.row(static_cast<Eigen::Index>(i)).data()) >= 0.5f) ++accepted[kind];
  }
  log(format("confidence on held-out faces: %d of %d good fits rejected; probes ending off the face accepted: "
             "near %d/%d, background %d/%d, part of the face %d/%d",
             good_rejected, good, accepted[0], off[0], accepted[1] + accepted[2], off[1] + off[2], accepted[3], off[3]));
}

SdmModel Trainer::run(TrainReport& report) {
  auto t0 = std::chrono::steady_clock::now();
  if (opt_.stages < 1 || opt_.stages > 16) throw Error(Status::kInvalidArgument, "stages must be in 1..16");
  if (opt_.augment < 1 || opt_.augment > 100) throw Error(Status::kInvalidArgument, "augment must be in 1..100");
  if (!(opt_.lambda >= 0.0f)) throw Error(Status::kInvalidArgument, "lambda must be >= 0");
  if (!(opt_.weighted_faces_weight > 0.0f && std::isfinite(opt_.weighted_faces_weight)))
    throw Error(Status::kInvalidArgument, "weighted_faces_weight must be a finite number > 0");
  if (!(opt_.photometric_share >= 0.0f && opt_.photometric_share <= 1.0f))
    throw Error(Status::kInvalidArgument, "photometric_share must be in 0..1");
  if (opt_.threads < 1 || opt_.threads > 64) throw Error(Status::kInvalidArgument, "threads must be in 1..64");
  if (opt_.holdout_every < 0 || opt_.holdout_offset < 0 ||
      (opt_.holdout_every > 0 && opt_.holdout_offset >= opt_.holdout_every) ||
      (opt_.holdout_every == 0 && opt_.holdout_offset != 0))
    throw Error(Status::kInvalidArgument, "the held-out offset must be in 0..holdout_every-1");
  if (opt_.small_starts < 0 || opt_.small_starts > 100)
    throw Error(Status::kInvalidArgument, "starts on the webcam-size copies must be in 0..100");
  if (opt_.shut_eye_starts < 0 || opt_.shut_eye_starts > 200)
    throw Error(Status::kInvalidArgument, "more starts on faces with a shut eye must be in 0..200");
  if (opt_.shut_eye_lids_only && opt_.shut_eye_starts <= 0)
    throw Error(Status::kInvalidArgument, "the shut-eye starts for the lids only need shut-eye starts (K > 0)");
  if (!(opt_.small_iod_lo >= 8.0f && opt_.small_iod_hi >= opt_.small_iod_lo))
    throw Error(Status::kInvalidArgument, "the webcam-size copies' eye distances must satisfy 8 <= lo <= hi");
  if (opt_.rank < 1 || opt_.rank > 2 * kShapePoints) throw Error(Status::kInvalidArgument, "rank must be in 1..136");
  if (opt_.pca_dims < 1 || opt_.pca_dims > kDescriptorSize)
    throw Error(Status::kInvalidArgument, "pca dimensions must be in 1..128");
  if (!(opt_.shape_prior_noise >= 0.0f && opt_.shape_prior_noise <= 1.0f))
    throw Error(Status::kInvalidArgument, "the shape prior's noise must be in 0..1 inter-ocular distances");
  if (opt_.prior_every_stage && !(opt_.shape_prior_noise > 0.0f))
    throw Error(Status::kInvalidArgument, "a prior between stages needs a shape prior (a noise > 0)");
  if (opt_.cells.empty()) opt_.cells = default_cells(opt_.stages);
  if (opt_.iods.empty()) opt_.iods = default_iods(opt_.stages);
  if (static_cast<int>(opt_.cells.size()) != opt_.stages || static_cast<int>(opt_.iods.size()) != opt_.stages)
    throw Error(Status::kInvalidArgument, "one cell size and one canvas scale per stage are needed");
  for (float iod : opt_.iods)
    if (!(iod >= 8.0f && iod <= 200.0f)) throw Error(Status::kInvalidArgument, "canvas inter-ocular distances must be in 8..200 px");
  for (int c : opt_.cells)
    if (c < 1 || c > kMaxCell) throw Error(Status::kInvalidArgument, "cell sizes must be in 1..16");
  if (!valid_lead_points(opt_.lead_points))
    throw Error(Status::kInvalidArgument, "the detection lead's points must be ascending landmark indices in 0..67");
  if (!(opt_.lead_iod >= 8.0f && opt_.lead_iod <= 200.0f))
    throw Error(Status::kInvalidArgument, "the detection lead's canvas inter-ocular distance must be in 8..200 px");
  if (opt_.lead_cell < 1 || opt_.lead_cell > kMaxCell)
    throw Error(Status::kInvalidArgument, "the detection lead's cell size must be in 1..16");

  load_faces();
  unit_mean_ = procrustes_mean_of_truths(train_, 1.0f);
  size_t finest = static_cast<size_t>(std::max_element(opt_.iods.begin(), opt_.iods.end()) - opt_.iods.begin());
  model_.frame = make_frame(unit_mean_, opt_.iods[finest], opt_.cells[finest]);
  log("detecting faces");
  detect_faces();
  fit_box_mapping();
  add_small_faces();
  make_samples();
  if (opt_.photometric_share > 0.0f) {
    size_t jittered = 0;
    for (const auto& s : samples_) jittered += s.jitter ? 1 : 0;
    log(format("%zu of %zu starts with a webcam look (blur, contrast, tone, noise, JPEG)", jittered, samples_.size()));
  }
  report.start_train_nme = mean_nme(samples_);
  log(format("%zu training starts, mean NME %.2f%%", samples_.size(), 100.0 * report.start_train_nme));
  RowMatF last_features;
  fit_shape_prior();  // from the annotations alone; with prior_every_stage the stages train on its output
  if (!opt_.lead_points.empty()) {
    log(format("detection lead (%zu points)", opt_.lead_points.size()));
    train_lead(samples_);
  }
  for (int t = 0; t < opt_.stages; ++t) {
    log(format("stage %d/%d (cell %d px)", t + 1, opt_.stages, opt_.cells[static_cast<size_t>(t)]));
    // The last stage's inputs are kept for the confidence classifier.
    for (auto& s : samples_) s.start = s.current;
    train_stage(t, samples_, t + 1 == opt_.stages ? &last_features : nullptr);
    report.stage_train_nme.push_back(mean_nme(samples_));
    log(format("stage %d/%d: training NME %.2f%%", t + 1, opt_.stages, 100.0 * report.stage_train_nme.back()));
    if (opt_.train_restart && t + 1 == kDetectionLeadStages && t + 1 < opt_.stages) restart_box_starts(samples_);
  }
  train_confidence(last_features);
  measure_holdout(report);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  model_.set_meta("format", "facetrack SDM 68-point landmark model");
  model_.set_meta("train_data", opt_.data_dir);
  model_.set_meta("train_faces", std::to_string(originals_) + (opt_.one_view ? " (one view, not mirrored)" : " (+ mirrored)"));
  if (opt_.small_starts > 0)
    model_.set_meta("small_faces", format("every face also reduced to %g-%g px between the outer eye corners, %d starts each",
                                          opt_.small_iod_lo, opt_.small_iod_hi, opt_.small_starts));
  if (opt_.shut_eye_starts > 0)
    model_.set_meta("shut_eye_starts", format("%d more starts on each face with an eye's lid gap under %g of its width%s",
                                              opt_.shut_eye_starts, kShutEyeAspect,
                                              opt_.shut_eye_lids_only ? ", for the lid points' updates only" : ""));
  if (!opt_.weighted_faces.empty() && opt_.weighted_faces_weight != 1.0f) {
    int named = 0;
    for (int f = 0; f < originals_; ++f) named += name_holds(train_[static_cast<size_t>(f)].name, opt_.weighted_faces);
    if (named > 0)
      model_.set_meta("weighted_faces", format("%d faces named *%s* weigh %g in the stages' regressions", named,
                                               opt_.weighted_faces.c_str(), opt_.weighted_faces_weight));
  }
  if (!opt_.outline_skip.empty()) {
    int named = 0;
    for (int f = 0; f < originals_; ++f) named += name_holds(train_[static_cast<size_t>(f)].name, opt_.outline_skip);
    if (named > 0)
      model_.set_meta("outline_skip", format("%d faces named *%s* train the inner points only (not 0-26)", named,
                                             opt_.outline_skip.c_str()));
  }
  model_.set_meta("holdout_faces", std::to_string(holdout_.size()));
  if (opt_.holdout_offset != 0)
    model_.set_meta("holdout", format("faces %d, %d + K, ... by name, K = %d", opt_.holdout_offset,
                                      opt_.holdout_offset, opt_.holdout_every));
  model_.set_meta("holdout_nme", format("%.4f", report.holdout_nme));
  model_.set_meta("date", utc_now());
  model_.set_meta("stages", std::to_string(opt_.stages));
  model_.set_meta("augment", std::to_string(opt_.augment));
  model_.set_meta("lambda", format("%g", opt_.lambda));
  model_.set_meta("pca_dims", std::to_string(opt_.pca_dims));
  model_.set_meta("rank", std::to_string(opt_.rank));
  model_.set_meta("cells", join_ints(opt_.cells));
  if (!model_.shape_prior.empty())
    model_.set_meta("shape_prior", format("%d modes of the %d training faces and their shut-eye copies, landmark noise %g "
                                          "inter-ocular distances",
                                          static_cast<int>(model_.shape_prior.shrink().size()), originals_,
                                          opt_.shape_prior_noise));
  if (model_.prior_every_stage) model_.set_meta("shape_prior_use", "after every stage, and on the final shape");
  if (opt_.train_restart)
    model_.set_meta("train_restart", format("starts from a box restarted after stage %d, as detection mode does (held-out figures likewise)",
                                            kDetectionLeadStages));
  if (model_.lead)
    model_.set_meta("detection_lead", format("points %s (0-based), canvas %g px between the outer eye corners, cell %d px",
                                             join_ints(opt_.lead_points).c_str(), opt_.lead_iod, opt_.lead_cell));
  if (opt_.photometric_share > 0.0f)
    model_.set_meta("photometric", format("%g of the starts with a webcam look (%s)", opt_.photometric_share,
                                          photometric_ranges().c_str()));
  std::vector<int> iods(opt_.iods.begin(), opt_.iods.end());
  model_.set_meta("canvas_iods", join_ints(iods));
  model_.set_meta("seed", std::to_string(opt_.seed));
  model_.set_meta("threads", std::to_string(opt_.threads));
  model_.set_meta("detector", model_.detector_cascade);
  model_.set_meta("train_seconds", format("%.0f", report.seconds));
  model_.set_meta("command", opt_.command_line);
  model_.set_meta("terms", "trained on iBUG 300-W annotations: research use only, no commercial products");
  return std::move(model_);
}

}  // namespace

std::vector<int> default_cells(int stages) {
  static const int schedule[] = {4, 4, 4, 3, 3, 3, 3, 3};
  std::vector<int> cells;
  for (int t = 0; t < stages; ++t) cells.push_back(schedule[std::min(t, 7)]);
  return cells;
}

std::vector<float> default_iods(int stages) {
  static const float schedule[] = {24, 28, 32, 32, 32, 32, 32, 32};
  std::vector<float> iods;
  for (int t = 0; t < stages; ++t) iods.push_back(schedule[std::min(t, 7)]);
  return iods;
}

bool valid_lead_points(const std::vector<int>& points) {
  for (size_t i = 0; i < points.size(); ++i)
    if (points[i] < 0 || points[i] >= kShapePoints || (i > 0 && points[i] <= points[i - 1])) return false;
  return true;
}

SdmModel train_sdm(const TrainOptions& options, TrainReport* report) {
  TrainReport local;
  Trainer trainer(options);
  return trainer.run(report != nullptr ? *report : local);
}

}  // namespace ft

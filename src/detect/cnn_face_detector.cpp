#include "detect/cnn_face_detector.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <system_error>

#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "common/model_locator.h"

namespace ft {

namespace {

// The network's input normalisation (ImageNet's per-channel mean and spread on
// 0..1 values, in R, G, B order; gray feeds the same value to all three).
constexpr float kMean[3] = {0.485f, 0.456f, 0.406f};
constexpr float kStd[3] = {0.229f, 0.224f, 0.225f};
// The output maps are a quarter of the input's size; radii are in half inputs.
constexpr int kMapSize = CnnFaceDetector::kInputSize / 4;
constexpr float kRadiusScale = 0.5f * CnnFaceDetector::kInputSize;

// The configured path as it is; a bare file name that is not there is looked
// up in the model search path too (so `--cnn-detector face_detector_mnv3.onnx` works).
std::string model_file(const std::string& configured) {
  if (configured.empty()) return locate_model(nullptr, kDefaultCnnDetectorModel);
  std::error_code ec;
  const std::filesystem::path given(configured);
  if (std::filesystem::exists(given, ec) || given.has_parent_path()) return configured;
  const std::string found = locate_model(nullptr, configured.c_str());
  return found.empty() ? configured : found;
}

cv::dnn::Net load_net(const std::string& configured) {
  const std::string path = model_file(configured);
  if (path.empty()) throw Error(Status::kNotFound, format("face detector model %s not found", kDefaultCnnDetectorModel));
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Error(Status::kNotFound, format("face detector model %s not found", path.c_str()));
  cv::dnn::Net net;
  try {
    net = cv::dnn::readNetFromONNX(path);
  } catch (const cv::Exception& e) {
    throw Error(Status::kBadModel, format("face detector model %s: %s", path.c_str(), e.what()));
  }
  if (net.empty()) throw Error(Status::kBadModel, format("face detector model %s holds no network", path.c_str()));
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  return net;
}

struct Peak {
  int cell;
  float score;
};

// Cells whose score is the maximum of its 3x3 neighbourhood (the network's own
// max-pooled map), at least min_score, best first, at most max_count.
std::vector<Peak> peaks(const float* score, const float* pooled, float min_score, int max_count) {
  std::vector<Peak> out;
  for (int i = 0; i < kMapSize * kMapSize; ++i)
    if (score[i] >= min_score && score[i] == pooled[i]) out.push_back({i, score[i]});
  std::sort(out.begin(), out.end(), [](const Peak& a, const Peak& b) { return a.score > b.score; });
  if (static_cast<int>(out.size()) > max_count) out.resize(static_cast<size_t>(max_count));
  return out;
}

}  // namespace

std::vector<FaceBox> largest_first(const std::vector<CnnFace>& faces) {
  std::vector<FaceBox> boxes;
  boxes.reserve(faces.size());
  for (const CnnFace& f : faces) boxes.push_back(f.face);
  std::stable_sort(boxes.begin(), boxes.end(), [](const FaceBox& a, const FaceBox& b) { return a.box.width > b.box.width; });
  return boxes;
}

CnnFaceDetector::CnnFaceDetector(const CnnDetectorOptions& options) : options_(options), net_(load_net(options.model_path)) {
  if (!(options_.min_score >= 0.0f && options_.min_score <= 1.0f))
    throw Error(Status::kInvalidArgument, format("detector min_score %g is not in [0, 1]", options_.min_score));
  if (options_.max_faces < 1) throw Error(Status::kInvalidArgument, "detector max_faces must be at least 1");
  // One pass on a blank input: the network allocates its buffers now (about
  // 12 MB) rather than on the first turned-head search, which would stall that
  // frame and grow the process's memory while it runs; a file whose layers
  // cannot run is refused here, not on a later frame.
  try {
    run_network(cv::Mat(kInputSize, kInputSize, CV_8UC1, cv::Scalar(0)));
  } catch (const cv::Exception& e) {
    throw Error(Status::kBadModel, format("face detector model %s does not run: %s", options_.model_path.c_str(), e.what()));
  }
}

// The padded, reduced frame through the network: outputs_ holds its maps.
// Gray feeds every channel; BGR feeds the network's R, G, B channels from
// planes 2, 1, 0.
void CnnFaceDetector::run_network(const cv::Mat& image) {
  const int side = std::max(image.cols, image.rows);
  cv::Mat square;
  cv::copyMakeBorder(image, square, 0, side - image.rows, 0, side - image.cols, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  cv::resize(square, small_, cv::Size(kInputSize, kInputSize), 0, 0, cv::INTER_LINEAR);  // as upstream feeds it
  const int dims[4] = {1, 3, kInputSize, kInputSize};
  blob_.create(4, dims, CV_32F);
  if (small_.channels() == 3) cv::split(small_, planes_);
  for (int c = 0; c < 3; ++c) {
    cv::Mat plane(kInputSize, kInputSize, CV_32F, blob_.ptr<float>(0, c));
    const cv::Mat& source = small_.channels() == 3 ? planes_[static_cast<size_t>(2 - c)] : small_;
    source.convertTo(plane, CV_32F, 1.0 / (255.0 * kStd[c]), -kMean[c] / kStd[c]);
  }
  net_.setInput(blob_);
  net_.forward(outputs_, std::vector<cv::String>{"output", "maxpool"});
}

// The frame is padded to a square (bottom or right) before it is reduced, so a
// face keeps its shape as on the square images the box was calibrated on.
std::vector<CnnFace> CnnFaceDetector::detect(const cv::Mat& image) {
  if (image.type() != CV_8UC1 && image.type() != CV_8UC3)
    throw Error(Status::kInvalidArgument, "the face detector takes 8-bit gray or BGR images");
  std::vector<CnnFace> faces;
  if (image.empty()) return faces;
  // A frame without contrast (a covered lens, a camera's first black frames)
  // holds no face: the network is not run on it.
  double lo = 0, hi = 0;
  cv::minMaxLoc(image.reshape(1), &lo, &hi);
  if (hi - lo < kFlatRange) return faces;
  run_network(image);
  const int side = std::max(image.cols, image.rows);
  const float* score = outputs_[0].ptr<float>(0, 0);
  const float* radius = outputs_[0].ptr<float>(0, 1);
  const float* pooled = outputs_[1].ptr<float>(0, 0);
  const float to_image = static_cast<float>(side) / kInputSize;
  for (const Peak& p : peaks(score, pooled, options_.min_score, options_.max_faces)) {
    const float s = 2.0f * radius[p.cell] * kRadiusScale * to_image;
    if (!(s > 1.0f)) continue;
    const float cx = static_cast<float>(4 * (p.cell % kMapSize)) * to_image;
    const float cy = static_cast<float>(4 * (p.cell / kMapSize)) * to_image + options_.calibration.dy * s;
    const float w = options_.calibration.width * s;
    CnnFace f;
    f.face.box = cv::Rect2f(cx - 0.5f * w, cy - 0.5f * w, w, w);
    f.score = p.score;
    faces.push_back(f);
  }
  return faces;
}

}  // namespace ft

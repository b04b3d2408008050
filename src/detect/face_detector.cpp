#include "detect/face_detector.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace ft {

namespace {

constexpr const char* kDefaultCascade = "haarcascade_frontalface_alt2.xml";

bool exists(const std::string& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec);
}

}  // namespace

std::string cascade_path_for(const std::string& file_name) {
  for (const char* dir : {"/usr/share/opencv4/haarcascades/", "/usr/share/opencv4/lbpcascades/",
                          "/usr/local/share/opencv4/haarcascades/", "/usr/local/share/opencv4/lbpcascades/"}) {
    std::string p = std::string(dir) + file_name;
    if (exists(p)) return p;
  }
  return {};
}

std::string default_cascade_path() { return cascade_path_for(kDefaultCascade); }

FaceDetector::FaceDetector(const DetectorOptions& options) : options_(options) {
  if (options_.cascade_path.empty()) options_.cascade_path = default_cascade_path();
  if (options_.cascade_path.empty() || !exists(options_.cascade_path))
    throw Error(FT_ERR_NOT_FOUND,
                format("face detector cascade '%s' not found (install opencv-data or set ft_config.detector_path)",
                       options_.cascade_path.empty() ? kDefaultCascade : options_.cascade_path.c_str()));
  if (options_.min_face_px < 16) throw Error(FT_ERR_INVALID_ARGUMENT, "detector min_face_px must be >= 16");
  if (!(options_.scale_step > 1.0 && options_.scale_step < 2.0) || !(options_.coarse_step < 2.0))
    throw Error(FT_ERR_INVALID_ARGUMENT, "detector scale steps must be in (1, 2)");
  bool loaded = false;
  try {
    loaded = cascade_.load(options_.cascade_path);
  } catch (const cv::Exception&) {
    loaded = false;
  }
  if (!loaded || cascade_.empty())
    throw Error(FT_ERR_BAD_MODEL, format("%s: not a readable OpenCV cascade", options_.cascade_path.c_str()));
  window_ = cascade_.getOriginalWindowSize();
  if (window_.width <= 0) window_ = {24, 24};
  cascade_name_ = std::filesystem::path(options_.cascade_path).filename().string();
}

std::vector<cv::Rect> FaceDetector::search(const cv::Mat& gray, const cv::Rect& region, int min_face_px) {
  // Reduce the image so the smallest face searched is just the cascade window:
  // the cascade then does the fewest window evaluations for the same result.
  double reduce = std::min(1.0, static_cast<double>(window_.width) / min_face_px);
  cv::Mat roi = gray(region);
  if (reduce < 1.0) {
    cv::resize(roi, small_, cv::Size(), reduce, reduce, cv::INTER_AREA);
  } else {
    roi.copyTo(small_);
  }
  cv::equalizeHist(small_, small_);
  std::vector<cv::Rect> found;
  if (options_.coarse_step > options_.scale_step) found = search_at(region, reduce, options_.coarse_step);
  if (found.empty()) found = search_at(region, reduce, options_.scale_step);
  std::sort(found.begin(), found.end(), [](const cv::Rect& a, const cv::Rect& b) { return a.area() > b.area(); });
  return found;
}

// One cascade pass over small_ (the reduced region), boxes mapped back to the image.
std::vector<cv::Rect> FaceDetector::search_at(const cv::Rect& region, double reduce, double step) {
  std::vector<cv::Rect> found;
  cascade_.detectMultiScale(small_, found, step, options_.min_neighbors, cv::CASCADE_SCALE_IMAGE, window_);
  for (auto& r : found) {
    double inv = 1.0 / reduce;
    r = cv::Rect(static_cast<int>(std::lround(r.x * inv)) + region.x, static_cast<int>(std::lround(r.y * inv)) + region.y,
                 static_cast<int>(std::lround(r.width * inv)), static_cast<int>(std::lround(r.height * inv)));
  }
  return found;
}

std::vector<cv::Rect> FaceDetector::detect(const cv::Mat& gray) {
  CV_Assert(gray.type() == CV_8UC1);
  if (gray.cols < options_.min_face_px || gray.rows < options_.min_face_px) return {};
  return search(gray, cv::Rect(0, 0, gray.cols, gray.rows), options_.min_face_px);
}

std::vector<cv::Rect> FaceDetector::detect_near(const cv::Mat& gray, const cv::Rect& hint, float grow) {
  CV_Assert(gray.type() == CV_8UC1);
  int gx = static_cast<int>(grow * static_cast<float>(hint.width));
  int gy = static_cast<int>(grow * static_cast<float>(hint.height));
  cv::Rect region = cv::Rect(hint.x - gx, hint.y - gy, hint.width + 2 * gx, hint.height + 2 * gy) &
                    cv::Rect(0, 0, gray.cols, gray.rows);
  // Around a known face, search from half its size: far fewer windows than the whole frame.
  int min_face = std::max(options_.min_face_px, hint.width / 2);
  if (region.width >= min_face && region.height >= min_face) {
    auto found = search(gray, region, min_face);
    if (!found.empty()) return found;
  }
  return detect(gray);
}

}  // namespace ft

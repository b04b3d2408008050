#include "detect/face_detector.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace ft {

namespace {

constexpr const char* kDefaultCascade = "haarcascade_frontalface_alt2.xml";
constexpr const char* kDefaultProfileCascade = "haarcascade_profileface.xml";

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
std::string default_profile_cascade_path() { return cascade_path_for(kDefaultProfileCascade); }

namespace {

// Loads a cascade file, or throws Status::kNotFound / Status::kBadModel naming it.
cv::Size load_cascade(cv::CascadeClassifier& cascade, std::string path) {
  // A bare file name (the one a model records) is looked up in opencv-data's folders.
  if (!path.empty() && !exists(path) && path.find('/') == std::string::npos && !cascade_path_for(path).empty())
    path = cascade_path_for(path);
  if (path.empty() || !exists(path))
    throw Error(Status::kNotFound,
                format("face detector cascade '%s' not found (install opencv-data or set ft_config.detector_path)",
                       path.empty() ? kDefaultCascade : path.c_str()));
  bool loaded = false;
  try {
    loaded = cascade.load(path);
  } catch (const cv::Exception&) {
    loaded = false;
  }
  if (!loaded || cascade.empty()) throw Error(Status::kBadModel, format("%s: not a readable OpenCV cascade", path.c_str()));
  cv::Size window = cascade.getOriginalWindowSize();
  return window.width > 0 ? window : cv::Size(24, 24);
}

}  // namespace

FaceDetector::FaceDetector(const DetectorOptions& options) : options_(options) {
  if (options_.cascade_path.empty()) options_.cascade_path = default_cascade_path();
  if (options_.min_face_px < 16) throw Error(Status::kInvalidArgument, "detector min_face_px must be >= 16");
  if (!(options_.scale_step > 1.0 && options_.scale_step < 2.0) || !(options_.coarse_step < 2.0) ||
      !(options_.profile_step == 0.0 || (options_.profile_step > 1.0 && options_.profile_step < 2.0)))
    throw Error(Status::kInvalidArgument, "detector scale steps must be in (1, 2)");
  if (options_.profile_min_face_px < 0) throw Error(Status::kInvalidArgument, "detector profile_min_face_px must be >= 0");
  window_ = load_cascade(cascade_, options_.cascade_path);
  if (!options_.profile_cascade_path.empty()) profile_window_ = load_cascade(profile_, options_.profile_cascade_path);
  cascade_name_ = std::filesystem::path(options_.cascade_path).filename().string();
}

// Reduces the region so the smallest face searched is just the cascade window
// (the cascade then does the fewest window evaluations for the same result),
// into small_, equalised. Returns the factor.
double FaceDetector::reduce_region(const cv::Mat& gray, const cv::Rect& region, int min_face_px) {
  double reduce = std::min(1.0, static_cast<double>(window_.width) / min_face_px);
  cv::Mat roi = gray(region);
  if (reduce < 1.0) {
    cv::resize(roi, small_, cv::Size(), reduce, reduce, cv::INTER_AREA);
  } else {
    roi.copyTo(small_);
  }
  cv::equalizeHist(small_, small_);
  return reduce;
}

// The coarse pass over `image`, and the fine one only if it found nothing; boxes in its pixels.
std::vector<cv::Rect> FaceDetector::passes(cv::CascadeClassifier& cascade, const cv::Mat& image) {
  std::vector<cv::Rect> found;
  if (options_.coarse_step > options_.scale_step) found = search_at(cascade, image, options_.coarse_step);
  if (found.empty()) found = search_at(cascade, image, options_.scale_step);
  return found;
}

std::vector<cv::Rect> FaceDetector::search_at(cv::CascadeClassifier& cascade, const cv::Mat& image, double step) {
  std::vector<cv::Rect> found;
  // The reduction maps min_face_px to the frontal cascade's window; the
  // profile cascade's window (20x20 for opencv-data's, like the frontal one) is kept.
  const bool profile = &cascade == &profile_;
  cascade.detectMultiScale(image, found, step, profile ? options_.profile_min_neighbors : options_.min_neighbors,
                           cv::CASCADE_SCALE_IMAGE, profile ? profile_window_ : window_);
  return found;
}

std::vector<cv::Rect> FaceDetector::search(const cv::Mat& gray, const cv::Rect& region, int min_face_px) {
  const double inv = 1.0 / reduce_region(gray, region, min_face_px);
  std::vector<cv::Rect> found = passes(cascade_, small_);
  for (auto& r : found)
    r = cv::Rect(static_cast<int>(std::lround(r.x * inv)) + region.x, static_cast<int>(std::lround(r.y * inv)) + region.y,
                 static_cast<int>(std::lround(r.width * inv)), static_cast<int>(std::lround(r.height * inv)));
  std::sort(found.begin(), found.end(), [](const cv::Rect& a, const cv::Rect& b) { return a.area() > b.area(); });
  return found;
}

// The reduced region turned by -roll about its centre (so a face tilted by roll
// stands upright), searched, and each box's centre turned back. Turning the
// reduced image, not the frame, keeps the extra cost to one small warp.
std::vector<FaceBox> FaceDetector::search_tilted(const cv::Mat& gray, const cv::Rect& region, int min_face_px,
                                                 float roll_rad) {
  const double reduce = reduce_region(gray, region, min_face_px);
  const cv::Point2d centre(0.5 * (small_.cols - 1), 0.5 * (small_.rows - 1));
  const double c = std::cos(roll_rad), s = std::sin(roll_rad);
  // small_ -> turned_: p' = R(-roll) (p - centre) + centre.
  cv::Matx23d to_turned(c, s, centre.x - c * centre.x - s * centre.y, -s, c, centre.y + s * centre.x - c * centre.y);
  // small_ is already equalised; the replicated border adds no new gray levels.
  cv::warpAffine(small_, turned_, to_turned, small_.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  std::vector<cv::Rect> found = passes(cascade_, turned_);
  std::vector<FaceBox> boxes;
  const double inv = 1.0 / reduce;
  for (const cv::Rect& r : found) {
    // The box's centre in pixel-centre coordinates (what the warp turns), turned back: R(roll) q + centre.
    const cv::Point2d q(r.x + 0.5 * r.width - 0.5 - centre.x, r.y + 0.5 * r.height - 0.5 - centre.y);
    const cv::Point2d p(centre.x + c * q.x - s * q.y + 0.5, centre.y + s * q.x + c * q.y + 0.5);
    // Scaled up as search() scales the upright boxes (corner coordinates times 1 / reduce).
    const double w = r.width * inv, h = r.height * inv;
    boxes.push_back({cv::Rect2f(static_cast<float>(p.x * inv - 0.5 * w + region.x),
                                static_cast<float>(p.y * inv - 0.5 * h + region.y), static_cast<float>(w),
                                static_cast<float>(h)),
                     roll_rad});
  }
  std::sort(boxes.begin(), boxes.end(), [](const FaceBox& a, const FaceBox& b) { return a.box.area() > b.box.area(); });
  return boxes;
}

// The profile cascade on the reduced region and on its mirror image: one
// reduction, two searches; a box found on the mirror image is mirrored back.
std::vector<FaceBox> FaceDetector::search_profile(const cv::Mat& gray, const cv::Rect& region, int min_face_px) {
  const double inv = 1.0 / reduce_region(gray, region, min_face_px);
  cv::flip(small_, flipped_, 1);
  std::vector<FaceBox> boxes;
  auto add = [&](const cv::Rect& r, FaceView view) {
    boxes.push_back({cv::Rect2f(static_cast<float>(r.x * inv + region.x), static_cast<float>(r.y * inv + region.y),
                                static_cast<float>(r.width * inv), static_cast<float>(r.height * inv)),
                     0.0f, view});
  };
  for (const cv::Rect& r : profile_passes(small_)) add(r, kProfileCascadeView);
  for (const cv::Rect& r : profile_passes(flipped_))
    add(cv::Rect(flipped_.cols - r.x - r.width, r.y, r.width, r.height), mirrored(kProfileCascadeView));
  std::sort(boxes.begin(), boxes.end(), [](const FaceBox& a, const FaceBox& b) { return a.box.area() > b.box.area(); });
  return boxes;
}

// One pass at profile_step, or the frontal search's passes when it is 0.
std::vector<cv::Rect> FaceDetector::profile_passes(const cv::Mat& image) {
  if (options_.profile_step > 0.0) return search_at(profile_, image, options_.profile_step);
  return passes(profile_, image);
}

cv::Rect FaceDetector::near_region(const cv::Mat& gray, const cv::Rect& hint, float grow) const {
  int gx = static_cast<int>(grow * static_cast<float>(hint.width));
  int gy = static_cast<int>(grow * static_cast<float>(hint.height));
  return cv::Rect(hint.x - gx, hint.y - gy, hint.width + 2 * gx, hint.height + 2 * gy) &
         cv::Rect(0, 0, gray.cols, gray.rows);
}

// The search order of detect(), detect_near() and detect_tilted():
// search(region, min_face_px) around the hint first (from half its size: far
// fewer windows than the whole frame), then over the whole frame.
template <typename Search>
auto FaceDetector::near_then_whole(const cv::Mat& gray, const cv::Rect* hint, float grow, Search search)
    -> decltype(search(cv::Rect(), 0)) {
  CV_Assert(gray.type() == CV_8UC1);
  if (hint != nullptr) {
    const cv::Rect region = near_region(gray, *hint, grow);
    const int min_face = std::max(options_.min_face_px, hint->width / 2);
    if (region.width >= min_face && region.height >= min_face) {
      auto found = search(region, min_face);
      if (!found.empty()) return found;
    }
  }
  if (gray.cols < options_.min_face_px || gray.rows < options_.min_face_px) return {};
  return search(cv::Rect(0, 0, gray.cols, gray.rows), options_.min_face_px);
}

std::vector<cv::Rect> FaceDetector::detect(const cv::Mat& gray) {
  return near_then_whole(gray, nullptr, 0.0f, [&](const cv::Rect& r, int m) { return search(gray, r, m); });
}

std::vector<cv::Rect> FaceDetector::detect_near(const cv::Mat& gray, const cv::Rect& hint, float grow) {
  return near_then_whole(gray, &hint, grow, [&](const cv::Rect& r, int m) { return search(gray, r, m); });
}

std::vector<FaceBox> FaceDetector::detect_tilted(const cv::Mat& gray, float roll_rad, const cv::Rect* hint,
                                                 float grow) {
  return near_then_whole(gray, hint, grow,
                         [&](const cv::Rect& r, int m) { return search_tilted(gray, r, m, roll_rad); });
}

std::vector<FaceBox> FaceDetector::detect_profile(const cv::Mat& gray, const cv::Rect* hint, float grow) {
  if (profile_.empty()) return {};
  // Around a hint the region is small and the hint's size sets the smallest face;
  // over the whole frame the profile search's own smallest face does.
  const cv::Rect whole(0, 0, gray.cols, gray.rows);
  return near_then_whole(gray, hint, grow, [&](const cv::Rect& r, int m) {
    return search_profile(gray, r, r == whole ? std::max(m, options_.profile_min_face_px) : m);
  });
}

}  // namespace ft

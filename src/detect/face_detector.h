// FaceDetector - finds faces for (re)initialising the landmark stage.
//
// Represents: an OpenCV cascade (Debian's opencv-data under /usr/share/opencv4
// by default) run for speed: the image is first reduced so that the smallest
// face searched (min_face_px) maps to the cascade's window, then searched at
// scale steps of `coarse_step`, and only when that finds nothing again at the
// finer `scale_step`; with a hint (the last face box) only the region around it
// is searched first, and the whole frame only when that fails. detect_tilted()
// runs the same search on the reduced image turned by -roll, where a head
// tilted by roll stands upright: the frontal cascade misses heads tilted by
// more than about 15 degrees (docs/landmarks.md, "Tilted heads").
// detect_profile() runs the optional profile cascade (options.profile_cascade_path)
// on a reduced image (its own min face, profile_min_face_px) and on its mirror image: the cascade finds faces
// turned one way, the mirror image the other way; each box says which way the
// face is turned (FaceBox::view), so the landmark stage can pick the model
// trained for that view (docs/landmarks.md, "Turned heads").
// Requires: a CV_8UC1 image. Options checked at construction: a missing or
// unreadable cascade throws ft::Error (Status::kNotFound / Status::kBadModel).
// Promises: boxes in the input image's pixels, largest first; a FaceBox's box
// is upright in the frame turned by its roll about the box's centre.
// Thread safety: detect() is not reentrant (the cascade keeps scratch state);
// use one detector per thread.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/objdetect.hpp>

namespace ft {

struct DetectorOptions {
  std::string cascade_path;  // empty = default_cascade_path()
  int min_face_px = 60;
  double scale_step = 1.1;   // the fallback search
  double coarse_step = 1.3;  // the first search; 0 = search only at scale_step
  int min_neighbors = 3;
  std::string profile_cascade_path;  // empty = no profile search (detect_profile() finds nothing)
  int profile_min_neighbors = 3;
  // The profile search's own smallest face over the whole frame (0 = min_face_px;
  // never below it) and its one scale step (0 = the frontal search's
  // coarse-then-fine passes). The profile cascade costs several times the
  // frontal one per window and runs twice (image and mirror); both are faster
  // when raised, and lose faces turned beyond 30 degrees, so the defaults keep
  // the first round's search (bench/landmarks/turned_heads.txt, "Profile search speed").
  int profile_min_face_px = 0;
  double profile_step = 0.0;
};

// The default cascade: a frontal-face Haar cascade from opencv-data.
std::string default_cascade_path();
// Full path of a cascade given by file name, looked up in opencv-data's folders.
std::string cascade_path_for(const std::string& file_name);
// The profile cascade of opencv-data (haarcascade_profileface.xml); empty if not installed.
std::string default_profile_cascade_path();

// Which way a found face is turned, by the side of the image its nose points
// to: frontal boxes come from the frontal cascade, the others from the profile
// cascade on the image (kProfileCascadeView) or on its mirror image.
enum class FaceView : uint8_t { kFrontal = 0, kNoseLeft = 1, kNoseRight = 2 };
// The view opencv-data's profile cascade finds without mirroring: on the profile
// model's fold-0 training faces, all turned nose-left by their AFLW2000 yaw, it
// matched 276 of 434 (bench/landmarks/turned_heads.txt); the detector test checks
// it on a real face and its mirror image.
constexpr FaceView kProfileCascadeView = FaceView::kNoseLeft;
// "frontal", "nose_left", "nose_right".
inline const char* view_name(FaceView v) {
  return v == FaceView::kNoseLeft ? "nose_left" : v == FaceView::kNoseRight ? "nose_right" : "frontal";
}
inline FaceView mirrored(FaceView v) {
  return v == FaceView::kNoseLeft ? FaceView::kNoseRight : v == FaceView::kNoseRight ? FaceView::kNoseLeft : v;
}

// A face the detector found: `box` (image pixels) as it lies in the image turned
// by roll_rad about the box's centre. roll_rad is the angle of the face's
// horizontal axis in the image (x right, y down: positive turns x towards y);
// 0 for the upright search.
struct FaceBox {
  cv::Rect2f box;
  float roll_rad = 0.0f;
  FaceView view = FaceView::kFrontal;
};

class FaceDetector {
 public:
  explicit FaceDetector(const DetectorOptions& options);
  std::vector<cv::Rect> detect(const cv::Mat& gray);
  // Searches around `hint` (grown by `grow` on each side, in box sizes) first.
  std::vector<cv::Rect> detect_near(const cv::Mat& gray, const cv::Rect& hint, float grow = 0.75f);
  // detect() / detect_near() (with a hint) for faces tilted by roll_rad.
  std::vector<FaceBox> detect_tilted(const cv::Mat& gray, float roll_rad, const cv::Rect* hint = nullptr,
                                     float grow = 0.75f);
  // The profile cascade's boxes on the image and on its mirror image (mapped
  // back), each with its view, largest first; around `hint` first as detect_near().
  // Empty when the options name no profile cascade.
  std::vector<FaceBox> detect_profile(const cv::Mat& gray, const cv::Rect* hint = nullptr, float grow = 0.75f);
  bool has_profile() const { return !profile_.empty(); }
  const DetectorOptions& options() const { return options_; }
  const std::string& cascade_file_name() const { return cascade_name_; }

 private:
  std::vector<cv::Rect> search(const cv::Mat& gray, const cv::Rect& region, int min_face_px);
  std::vector<FaceBox> search_tilted(const cv::Mat& gray, const cv::Rect& region, int min_face_px, float roll_rad);
  double reduce_region(const cv::Mat& gray, const cv::Rect& region, int min_face_px);
  std::vector<FaceBox> search_profile(const cv::Mat& gray, const cv::Rect& region, int min_face_px);
  std::vector<cv::Rect> passes(cv::CascadeClassifier& cascade, const cv::Mat& image);
  std::vector<cv::Rect> profile_passes(const cv::Mat& image);
  std::vector<cv::Rect> search_at(cv::CascadeClassifier& cascade, const cv::Mat& image, double step);
  cv::Rect near_region(const cv::Mat& gray, const cv::Rect& hint, float grow) const;
  template <typename Search>
  auto near_then_whole(const cv::Mat& gray, const cv::Rect* hint, float grow, Search search)
      -> decltype(search(cv::Rect(), 0));

  DetectorOptions options_;
  std::string cascade_name_;
  cv::CascadeClassifier cascade_, profile_;
  cv::Size profile_window_;
  cv::Size window_;
  cv::Mat small_, turned_, flipped_;
};

}  // namespace ft

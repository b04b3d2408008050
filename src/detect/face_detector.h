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
// Requires: a CV_8UC1 image. Options checked at construction: a missing or
// unreadable cascade throws ft::Error (FT_ERR_NOT_FOUND / FT_ERR_BAD_MODEL).
// Promises: boxes in the input image's pixels, largest first; a FaceBox's box
// is upright in the frame turned by its roll about the box's centre.
// Thread safety: detect() is not reentrant (the cascade keeps scratch state);
// use one detector per thread.
#pragma once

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
};

// The default cascade: a frontal-face Haar cascade from opencv-data.
std::string default_cascade_path();
// Full path of a cascade given by file name, looked up in opencv-data's folders.
std::string cascade_path_for(const std::string& file_name);

// A face the detector found: `box` (image pixels) as it lies in the image turned
// by roll_rad about the box's centre. roll_rad is the angle of the face's
// horizontal axis in the image (x right, y down: positive turns x towards y);
// 0 for the upright search.
struct FaceBox {
  cv::Rect2f box;
  float roll_rad = 0.0f;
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
  const DetectorOptions& options() const { return options_; }
  const std::string& cascade_file_name() const { return cascade_name_; }

 private:
  std::vector<cv::Rect> search(const cv::Mat& gray, const cv::Rect& region, int min_face_px);
  std::vector<FaceBox> search_tilted(const cv::Mat& gray, const cv::Rect& region, int min_face_px, float roll_rad);
  double reduce_region(const cv::Mat& gray, const cv::Rect& region, int min_face_px);
  std::vector<cv::Rect> passes(const cv::Mat& image);
  std::vector<cv::Rect> search_at(const cv::Mat& image, double step);
  cv::Rect near_region(const cv::Mat& gray, const cv::Rect& hint, float grow) const;
  template <typename Search>
  auto near_then_whole(const cv::Mat& gray, const cv::Rect* hint, float grow, Search search)
      -> decltype(search(cv::Rect(), 0));

  DetectorOptions options_;
  std::string cascade_name_;
  cv::CascadeClassifier cascade_;
  cv::Size window_;
  cv::Mat small_, turned_;
};

}  // namespace ft

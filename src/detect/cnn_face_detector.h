// CnnFaceDetector - a small convolutional face detector for heads the cascades miss.
//
// Represents: OpenSeeFace's MobileNetV3 face detector (models/face_detector_mnv3.onnx,
// rewritten for OpenCV's dnn by scripts/convert-face-detector.py), run through
// cv::dnn on one thread. The frame, padded to a square, is reduced to 224x224; the network
// gives a 56x56 map of face-centre scores and one of face radii. The local maxima
// above `min_score` are the faces. It finds heads turned to full profile, which
// the Haar cascades mostly miss (bench/landmarks/turned_heads.txt, "CNN detector").
// The box says nothing about which way the face is turned: its view is frontal,
// and the landmark stage tries its views on it.
// Requires: a CV_8UC1 image (gray is replicated to the network's three channels)
// or a CV_8UC3 one in BGR order, as the network was trained (each plane normalised
// as the network's own channel; bench/landmarks/turned_heads.txt, nineteenth round);
// a readable model file (checked at construction, which also runs the network
// once so its buffers exist before the first frame: Status::kNotFound / Status::kBadModel).
// Promises: at most `max_faces` boxes in the input image's pixels, best score first,
// each the square the network predicts with its centre moved and its side scaled
// as calibrated on the shared AFLW2000 faces (CnnBoxCalibration), so that it frames
// the 68 points as a bounding box does.
// Thread safety: detect() is not reentrant (the network keeps its buffers); use one
// detector per thread.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include "detect/face_detector.h"

namespace ft {

// The bundled detector's file name, found through the model search path.
constexpr const char* kDefaultCnnDetectorModel = "face_detector_mnv3.onnx";

// Whether a landmark model's detector name (SdmModel::detector_cascade) names a
// CNN detector model rather than a cascade: its box mapping was then fitted to
// CnnFaceDetector's boxes (`facetrack train --cnn-detector`).
inline bool is_cnn_detector_name(const std::string& name) {
  return name.size() > 5 && name.compare(name.size() - 5, 5, ".onnx") == 0;
}

// Where the 68 points lie relative to the network's square (centre cx, cy, side
// s): their bounding box is centred at (cx, cy + dy * s) and is `width` * s wide.
// Medians over the 936 shared AFLW2000 dev faces the network finds: 0.184 and
// 1.060 (the two halves: 0.186 / 1.064 and 0.182 / 1.057), printed by
// `python3 bench/detect/cnn_box_calibration.py`.
struct CnnBoxCalibration {
  float dy = 0.18f;
  float width = 1.06f;
};

struct CnnDetectorOptions {
  std::string model_path;   // empty = the bundled model; a bare file name is also looked up in the model search path
  float min_score = 0.2f;   // a face-centre score below this is no face
  int max_faces = 3;
  CnnBoxCalibration calibration;
};

struct CnnFace {
  FaceBox face;       // the points' expected bounding box (square), view kFrontal
  float score = 0.0f;
};

// The boxes of `faces` largest first, as the cascades' boxes are taken: in a
// photo of several people the best-scoring face is not always the one in front.
std::vector<FaceBox> largest_first(const std::vector<CnnFace>& faces);

class CnnFaceDetector {
 public:
  explicit CnnFaceDetector(const CnnDetectorOptions& options);
  std::vector<CnnFace> detect(const cv::Mat& image);
  const CnnDetectorOptions& options() const { return options_; }

  static constexpr int kInputSize = 224;
  // A frame whose gray levels span less than this is flat: no face, no network run.
  static constexpr double kFlatRange = 8.0;

 private:
  void run_network(const cv::Mat& image);

  CnnDetectorOptions options_;
  cv::dnn::Net net_;
  cv::Mat small_, blob_;
  std::vector<cv::Mat> planes_;
  std::vector<cv::Mat> outputs_;
};

}  // namespace ft

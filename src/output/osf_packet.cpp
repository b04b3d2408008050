// OpenSeeFace's tracking packet, see packets.h and docs/output.md.
//
// Layout (little-endian, 1785 bytes per face), as OpenSeeFace's tracker
// writes it and its Unity receiver reads it:
//   f64 time (s) | i32 face id | f32 width, height | f32 right eye open,
//   left eye open | u8 3D fit succeeded | f32 fit error | f32 quaternion
//   x, y, z, w | f32 euler x, y, z | f32 translation x, y, z |
//   f32 confidence[68] | f32 (x, y)[68] image points | f32 (x, -y, -z)[70]
//   model points | f32 features[14].
// OpenSeeFace solves its pose on (row, column) image coordinates and a model
// whose x is the subject's right; the pose written here is facetrack's in
// those same axes, so receivers apply their usual conversions unchanged.
#include <array>
#include <cmath>
#include <cstring>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>

#include "blendshapes/blendshape_set.h"
#include "output/packets.h"

namespace ft {

namespace {

// OpenSeeFace's 66 face points in iBUG terms (it leaves out the inner mouth
// corners 60 and 64), then its two pupils (here: the eye centres).
constexpr std::array<int, 66> kOsfToIbug = {
    0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21,
    22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40, 41, 42, 43,
    44, 45, 46, 47, 49, 50, 51, 52, 53, 55, 56, 57, 58, 59, 48, 61, 62, 63, 54, 65, 66, 67};
// Pupil distance of OpenSeeFace's reference model (its pupils at x = +-0.258):
// one model unit is the user's interpupillary distance / this.
constexpr double kOsfModelIpd = 0.51598;
// OpenSeeFace puts the eyeball centre behind the eye's corners by this share
// of the corner-to-corner distance (a 12.5 mm eyeball over 30-35 mm).
constexpr double kEyeballDepthShare = 0.385;

class Writer {
 public:
  explicit Writer(Datagram& out) : out_(out) {}
  void f32(double v) {
    float f = std::isfinite(v) ? static_cast<float>(v) : 0.0f;
    uint32_t bits;
    std::memcpy(&bits, &f, 4);
    le(bits, 4);
  }
  void f64(double v) {
    uint64_t bits;
    std::memcpy(&bits, &v, 8);
    le(bits, 8);
  }
  void i32(int32_t v) { le(static_cast<uint32_t>(v), 4); }
  void u8(uint8_t v) { out_.push_back(v); }

 private:
  void le(uint64_t bits, int bytes) {
    for (int b = 0; b < bytes; ++b) out_.push_back(static_cast<uint8_t>(bits >> (8 * b)));
  }
  Datagram& out_;
};

struct OsfPose {
  Eigen::Matrix3d rotation;   // OpenSeeFace model -> its (row, column, depth) camera
  Eigen::Matrix3d to_model;   // facetrack camera -> OpenSeeFace model axes (before scaling)
};

OsfPose osf_pose(const TrackState& s) {
  Eigen::Quaterniond q(s.quaternion[0], s.quaternion[1], s.quaternion[2], s.quaternion[3]);
  Eigen::Matrix3d r = q.normalized().toRotationMatrix();      // our head frame -> camera
  Eigen::Matrix3d swap_xy;                                     // camera (x, y, z) -> (row, column, depth)
  swap_xy << 0, 1, 0, 1, 0, 0, 0, 0, 1;
  Eigen::Matrix3d mirror_x = Eigen::Vector3d(-1, 1, 1).asDiagonal();  // our head frame <-> OSF model
  OsfPose p;
  p.rotation = swap_xy * r * mirror_x;
  p.to_model = mirror_x * r.transpose();
  return p;
}

// A landmark back-projected to the depth of the head origin, in the camera frame (mm).
Eigen::Vector3d back_project(const OutputFrame& f, float x, float y) {
  double depth = f.state.translation_mm[2];
  double focal = f.focal_px > 0 ? f.focal_px : f.image_width;
  return {(x - 0.5 * f.image_width) / focal * depth, (y - 0.5 * f.image_height) / focal * depth, depth};
}

void write_features(Writer& w, const OutputFrame& f) {
  const BlendshapeValues& b = f.blendshapes.values;
  auto both = [](float v) { return std::fmax(-1.0f, std::fmin(1.0f, v)); };
  float pucker = b[kMouthPucker];
  const float features[14] = {
      both(b[kEyeWideLeft] - b[kEyeBlinkLeft]),  // eye_l: openness
      both(b[kEyeWideRight] - b[kEyeBlinkRight]),
      0.0f,  // eyebrow_steepness_l: not derived
      both(std::fmax(b[kBrowOuterUpLeft], b[kBrowInnerUp]) - b[kBrowDownLeft]),
      0.0f,  // eyebrow_quirk_l: not derived
      0.0f,
      both(std::fmax(b[kBrowOuterUpRight], b[kBrowInnerUp]) - b[kBrowDownRight]),
      0.0f,
      both(b[kMouthSmileLeft] - b[kMouthFrownLeft]),
      both(b[kMouthStretchLeft] - pucker),
      both(b[kMouthSmileRight] - b[kMouthFrownRight]),
      both(b[kMouthStretchRight] - pucker),
      b[kJawOpen],
      both(0.5f * (b[kMouthStretchLeft] + b[kMouthStretchRight]) - pucker)};
  for (float v : features) w.f32(v);
}

}  // namespace

Datagram encode_osf(const OutputFrame& f) {
  const TrackState& s = f.state;
  if (s.tracking != Tracking::kTracking || f.image_width <= 0 || !(s.translation_mm[2] > 0)) return {};
  double qnorm = std::sqrt(static_cast<double>(s.quaternion[0]) * s.quaternion[0] +
                           static_cast<double>(s.quaternion[1]) * s.quaternion[1] +
                           static_cast<double>(s.quaternion[2]) * s.quaternion[2] +
                           static_cast<double>(s.quaternion[3]) * s.quaternion[3]);
  if (!(qnorm > 0.5 && qnorm < 2.0)) return {};  // no pose (facetrack's states carry unit quaternions)
  Datagram out;
  out.reserve(kOsfPacketSize);
  Writer w(out);
  const double unit_mm = f.interpupillary_mm / kOsfModelIpd;
  OsfPose pose = osf_pose(s);

  // Image points in OpenSeeFace's order (pupils = eye centres).
  std::array<std::array<float, 2>, 68> points;
  for (int j = 0; j < 66; ++j) points[j] = {s.landmarks[kOsfToIbug[j]][0], s.landmarks[kOsfToIbug[j]][1]};
  for (int eye = 0; eye < 2; ++eye) {
    float x = 0, y = 0;
    for (int i = 36 + 6 * eye; i < 42 + 6 * eye; ++i) {
      x += s.landmarks[i][0] / 6.0f;
      y += s.landmarks[i][1] / 6.0f;
    }
    points[static_cast<size_t>(66 + eye)] = {x, y};
  }
  // Model points: back-projected, into the model frame, origin at the nose
  // tip (OpenSeeFace's model origin), in its units.
  Eigen::Vector3d nose = back_project(f, s.landmarks[30][0], s.landmarks[30][1]);
  std::array<Eigen::Vector3d, 70> model;
  for (int j = 0; j < 68; ++j)
    model[j] = pose.to_model * (back_project(f, points[j][0], points[j][1]) - nose) / unit_mm;
  for (int eye = 0; eye < 2; ++eye) {
    const Eigen::Vector3d& outer = model[static_cast<size_t>(eye == 0 ? 36 : 45)];
    const Eigen::Vector3d& inner = model[static_cast<size_t>(eye == 0 ? 39 : 42)];
    Eigen::Vector3d centre = 0.5 * (outer + inner);
    centre.z() -= kEyeballDepthShare * (outer - inner).norm();
    model[static_cast<size_t>(68 + eye)] = centre;
  }

  const BlendshapeValues& b = f.blendshapes.values;
  auto open = [&](int blink, int au) {
    return f.blendshapes.valid ? 1.0 - b[blink] : 1.0 - std::fmin(1.0, std::fmax(0.0, s.au[au]));
  };
  w.f64(f.wall_time_s);
  w.i32(0);  // face id
  w.f32(f.image_width);
  w.f32(f.image_height);
  w.f32(open(kEyeBlinkRight, kAuRightEyeClosed));
  w.f32(open(kEyeBlinkLeft, kAuLeftEyeClosed));
  w.u8(1);
  w.f32(0.0);  // fit error: not measured by facetrack's filter
  Eigen::Quaterniond q(pose.rotation);
  q = q.conjugate();  // OpenSeeFace writes the quaternion of the transposed matrix
  if (q.w() < 0) q.coeffs() *= -1;
  w.f32(q.x());
  w.f32(q.y());
  w.f32(q.z());
  w.f32(q.w());
  cv::Matx33d rotation, upper, orthogonal;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) rotation(r, c) = pose.rotation(r, c);
  cv::Vec3d euler = cv::RQDecomp3x3(rotation, upper, orthogonal);
  for (int i = 0; i < 3; ++i) w.f32(euler[i]);
  Eigen::Vector3d t = Eigen::Vector3d(nose.y(), nose.x(), nose.z()) / unit_mm;  // (row, column, depth)
  for (int i = 0; i < 3; ++i) w.f32(t[i]);
  for (int j = 0; j < 68; ++j) w.f32(s.confidence);
  for (const auto& p : points) {
    w.f32(p[0]);
    w.f32(p[1]);
  }
  for (const Eigen::Vector3d& p : model) {
    w.f32(p.x());
    w.f32(-p.y());
    w.f32(-p.z());
  }
  write_features(w, f);
  return out;
}

}  // namespace ft

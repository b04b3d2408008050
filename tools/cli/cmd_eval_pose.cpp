// `facetrack eval-pose`: head pose against labelled real faces (docs/kernel.md,
// "Real faces"). Per image a fresh tracker sees the image as K frames (or, with
// --gt-landmarks, the labelled points K times: the 3D kernel alone); the last
// state's rotation is compared with the label's.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "capi/state_map.h"
#include "capi/tracker_map.h"
#include "cli/command.h"
#include "cli/frame_source.h"
#include "cli/kernel_config_args.h"
#include "cli/landmark_cli_common.h"
#include "cli/pose_labels.h"
#include "common/error.h"
#include "common/model_locator.h"
#include "face3d/landmark_geometry.h"
#include "landmarks/pts_io.h"
#include "tracker/tracker.h"

namespace {

namespace fs = std::filesystem;
using ft::cli::PoseConvention;

constexpr const char* kUsage =
    "usage: facetrack eval-pose --images DIR [--frames K] [--gt-landmarks] [--gt-source pts|labels]\n"
    "                           [--plot FILE.png] [--out FILE.csv] [--convention aflw|facetrack]\n"
    "                           [--geometry shipped|candide|FILE] [--stage-geometry shipped|same|FILE]\n"
    "                           [--folds N --fold J] [--focal F]\n"
    "                           [--config KEY=V,...] [--pose-frame camera|ray]\n"
    "                           [--record-landmarks DIR | --replay-landmarks DIR]\n"
    "                           [--other-folds] [--level-pitch DEG [--level-fade none|cos2] [--level-gain K]]\n"
    "                           [--gray] [--jaw-convention outline|surface] [--track-start-modes K]\n"
    "                           [--track-start-below DEG]\n"
    "  DIR holds NAME.jpg and labels.csv (name,yaw_deg,pitch_deg,roll_deg,x0,y0,z0,...,z67).\n"
    "  Each image is shown to a fresh tracker as K frames at 30 fps (default 30: the kernel has\n"
    "  converged well before); the last frame's pose counts. The frames are the photo in colour\n"
    "  (BGR24, as a camera gives them: the landmark stage's CNN search reads colour); --gray pushes\n"
    "  it as GRAY8 instead (the figures before the colour pass). --gt-landmarks feeds the labelled\n"
    "  points to the 3D kernel instead (NAME.pts, 1-based, or with --gt-source labels the\n"
    "  x,y of labels.csv), pushed as ft_push_landmarks does with --jaw-convention: where the labels\n"
    "  put the jaw (facetrack.h's ft_jaw_convention: outline, the default, 300-W's visible outline;\n"
    "  surface, a fitted 3D face's points, as AFLW2000-3D's). --convention: the labels' angles, aflw (default: AFLW2000-3D's,\n"
    "  R = Rx(-pitch) Ry(-yaw) Rz(-roll) with x right, y up, z to the camera: yaw and roll\n"
    "  opposite to facetrack.h) or facetrack (facetrack.h's). Errors are in the labels'\n"
    "  convention. Bins by |yaw| [0,30] (30,60] (60,99]; 'all' = all three angles within +-99.\n"
    "  --geometry: the kernel's landmark positions (shipped default, Candide-3's own, or a\n"
    "  file from learn-geometry); --folds N --fold J evaluates only faces with index mod N = J.\n"
    "  --stage-geometry: the positions the kernel fits the landmark stage's own points with near\n"
    "  frontal (FaceKernel::set_source_geometry; learn-geometry --pts-dir on its predictions);\n"
    "  shipped (the default with the shipped --geometry), same (the default with any other:\n"
    "  --geometry's throughout) or a file. Not used by --gt-landmarks.\n"
    "  --focal: the camera's focal length in pixels (default 0 = the image width, the tracker's).\n"
    "  --config: kernel settings by name, as kernel-eval's (experiments).\n"
    "  --pose-frame: which rotation is compared with the label: camera (default), the head's\n"
    "  rotation in the camera frame as facetrack.h reports it, or ray, the same rotation taken\n"
    "  relative to the line of sight through the landmarks' centroid (the frame of a weak-\n"
    "  perspective label such as AFLW2000-3D's; they differ by the face's viewing angle,\n"
    "  atan(offset from the image centre / focal)).\n"
    "  --record-landmarks DIR (own detector): also writes what the landmark stage gave on every\n"
    "  frame, DIR/NAME.lmk; --replay-landmarks DIR feeds those recorded outputs to the stages\n"
    "  after the landmark stage instead of running it (the same kernel path, its noise model and\n"
    "  hidden points; for comparing kernel settings without re-running the detector).\n"
    "  --other-folds: with --folds N --fold J, every face NOT in fold J (learning on training folds).\n"
    "  --level-pitch DEG: the level reference for the landmark stage's points instead of the\n"
    "  shipped model's (FaceKernel::set_level_pitch_deg; experiments); --level-fade cos2: the\n"
    "  offset times cos^2 of the fitted yaw; --level-gain K: the offset grows by K x the fitted\n"
    "  pitch away from the line of sight (the reported pitch about (1 - K) x the fitted one).\n"
    "  --track-start-modes K: the landmark stage's frontal tracking starts keep the previous\n"
    "  shape's deviation along the shape prior's K largest modes (default the tracker's\n"
    "  kTrackingStartModes, 0: the aligned mean shape; bench/kernel/pose_cv.txt, twenty-eighth\n"
    "  and twenty-ninth rounds); --track-start-below DEG: only while the previous fit's |estimated\n"
    "  yaw| is below DEG (default kTrackingStartModesBelowDeg, 0: at any yaw; thirtieth round).\n";

struct FaceResult {
  Eigen::Vector3d truth = Eigen::Vector3d::Zero(), estimate = Eigen::Vector3d::Zero(), error = Eigen::Vector3d::Zero();
  bool found = false;
  double geodesic_deg = 0;
};

double wrap_deg(double d) { return std::remainder(d, 360.0); }

double geodesic_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle() * 180.0 / M_PI;
}

// Runs K frames of one face through the tracker; true when it tracks a face at the end.
class PoseRunner {
 public:
  PoseRunner(const Eigen::Matrix3Xd& geometry, const Eigen::Matrix3Xd& stage_geometry, int frames, float focal_px,
             const std::string& kernel_settings)
      : tracker_(ft::core_config(config_with(focal_px)), geometry,
                 [&](ft::KernelConfig& k) { if (!kernel_settings.empty()) ft::cli::apply_kernel_config(k, kernel_settings); },
                 stage_geometry),
        frames_(frames) {}

  // recorded (may be null) receives the landmark stage's output of every frame.
  // image: 8-bit gray or BGR.
  bool run_image(const cv::Mat& image, ft_state& state, std::vector<ft::LandmarkResult>* recorded) {
    tracker_.reset();
    const ft::PixelFormat format = image.channels() == 3 ? ft::PixelFormat::kBgr24 : ft::PixelFormat::kGray8;
    for (int k = 0; k < frames_; ++k) {
      tracker_.push_frame(ft::frame_view(image, format, next_timestamp()));
      if (recorded != nullptr) recorded->push_back(tracker_.last_landmark_result());
    }
    state = ft::public_state(tracker_.state());
    return state.tracking == FT_TRACKING_TRACKING;
  }

  // The recorded frames (as many as given) through the stages after the landmark stage.
  bool replay(const std::vector<ft::LandmarkResult>& recorded, int width, int height, ft_state& state) {
    tracker_.reset();
    for (const ft::LandmarkResult& r : recorded) tracker_.push_landmark_result(r, width, height, next_timestamp());
    state = ft::public_state(tracker_.state());
    return state.tracking == FT_TRACKING_TRACKING;
  }

  void set_jaw_convention(int32_t jaw) { jaw_convention_ = jaw; }

  void set_level_pitch(double deg, bool fades_with_yaw, double gain) {
    tracker_.set_landmark_model_level_pitch(deg, fades_with_yaw, gain);
  }
  void set_tracking_start_modes(int modes, float below_deg) { tracker_.set_tracking_start_modes(modes, below_deg); }

  bool run_landmarks(const ft::Shape& points, int width, int height, ft_state& state) {
    tracker_.reset();
    ft_landmarks lm;
    ft_landmarks_init(&lm);
    lm.image_width = width;
    lm.image_height = height;
    for (int i = 0; i < FT_LANDMARK_COUNT; ++i) {
      lm.points[i][0] = points[static_cast<size_t>(i)].x;
      lm.points[i][1] = points[static_cast<size_t>(i)].y;
    }
    lm.jaw_convention = jaw_convention_;
    for (int k = 0; k < frames_; ++k) {
      lm.timestamp_us = next_timestamp();
      tracker_.push_landmarks(ft::core_landmarks(lm));
    }
    state = ft::public_state(tracker_.state());
    return state.tracking == FT_TRACKING_TRACKING;
  }

 private:
  static ft_config config_with(float focal_px) {
    ft_config c;
    ft_config_init(&c);
    c.focal_length_px = focal_px;
    return c;
  }
  int64_t next_timestamp() { return timestamp_us_ += 33333; }

  ft::Tracker tracker_;
  int frames_;
  int64_t timestamp_us_ = 0;
  int32_t jaw_convention_ = FT_JAW_OUTLINE;
};

// NAME.lmk: one line per frame, "0" (no face) or "1" (a face; "2": another person than
// the previous frame's, LandmarkResult::other_face) then x y visible for each of the 68
// points (floats written to round-trip exactly).
void write_landmark_record(const std::string& path, const std::vector<ft::LandmarkResult>& frames) {
  std::ofstream out(path);
  if (!out) throw ft::Error(ft::Status::kIo, ft::format("%s: cannot write", path.c_str()));
  for (const ft::LandmarkResult& r : frames) {
    out << (r.found ? (r.other_face ? 2 : 1) : 0);
    if (r.found)
      for (size_t i = 0; i < r.points.size(); ++i)
        out << ' ' << ft::format("%.9g %.9g", r.points[i].x, r.points[i].y) << ' ' << int{r.visible[i]};
    out << '\n';
  }
  if (!out) throw ft::Error(ft::Status::kIo, ft::format("%s: write failed", path.c_str()));
}

std::vector<ft::LandmarkResult> read_landmark_record(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ft::Error(ft::Status::kIo, ft::format("%s: cannot read the recorded landmarks", path.c_str()));
  std::vector<ft::LandmarkResult> frames;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    ft::LandmarkResult r;
    int found = 0;
    if (!(fields >> found) || found < 0 || found > 2)
      throw ft::Error(ft::Status::kBadModel, ft::format("%s:%zu: a frame line starts with 0, 1 or 2", path.c_str(), frames.size() + 1));
    r.found = found > 0;
    r.other_face = found == 2;
    for (size_t i = 0; r.found && i < r.points.size(); ++i) {
      int visible = 0;
      if (!(fields >> r.points[i].x >> r.points[i].y >> visible) || (visible != 0 && visible != 1))
        throw ft::Error(ft::Status::kBadModel, ft::format("%s:%zu: point %zu is not 'x y visible'", path.c_str(), frames.size() + 1, i));
      r.visible[i] = static_cast<uint8_t>(visible);
    }
    frames.push_back(r);
  }
  if (frames.empty()) throw ft::Error(ft::Status::kBadModel, ft::format("%s: no frames", path.c_str()));
  return frames;
}

// The head rotation relative to the line of sight to the face: the camera-frame
// rotation turned back by the rotation that takes the optical axis onto the ray
// through the landmarks' centroid in the image (a head looking along that ray
// back at the camera reads level; a weak-perspective fit is the perspective
// view linearised about that ray). Rotations in the (x right, y up, z towards
// the camera) frame of rotation_from_facetrack; the camera as the tracker's:
// principal point at the image centre, focal = focal_px or the image width.
Eigen::Matrix3d relative_to_line_of_sight(const Eigen::Matrix3d& rotation, const ft_state& state, int width, int height,
                                          double focal_px) {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (int i = 0; i < FT_LANDMARK_COUNT; ++i) centroid += Eigen::Vector2d(state.landmarks[i][0], state.landmarks[i][1]);
  centroid /= FT_LANDMARK_COUNT;
  const double f = focal_px > 0 ? focal_px : width;
  const Eigen::Vector3d ray =
      Eigen::Vector3d((centroid.x() - 0.5 * (width - 1)) / f, -(centroid.y() - 0.5 * (height - 1)) / f, -1.0).normalized();
  const Eigen::Matrix3d to_ray = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d(0, 0, -1), ray).toRotationMatrix();
  return to_ray.transpose() * rotation;
}

Eigen::Matrix3Xd geometry_from(const std::string& choice) {
  if (choice == "shipped") return ft::shipped_neutral_landmarks();
  if (choice == "candide") return Eigen::Matrix3Xd(3, 0);
  return ft::read_landmark_geometry(choice);
}

struct BinStats {
  int faces = 0, found = 0;
  Eigen::Vector3d abs_sum = Eigen::Vector3d::Zero(), signed_sum = Eigen::Vector3d::Zero();
  double geodesic_sum = 0;
  void add(const FaceResult& r) {
    ++faces;
    if (!r.found) return;
    ++found;
    abs_sum += r.error.cwiseAbs();
    signed_sum += r.error;
    geodesic_sum += r.geodesic_deg;
  }
  void print(const char* name) const {
    const double n = std::max(found, 1);
    const Eigen::Vector3d mae = abs_sum / n, bias = signed_sum / n;
    std::printf("%-9s %5d %5d %6.1f%%  %7.2f %7.2f %7.2f %7.2f   %+7.2f %+7.2f %+7.2f   %7.2f\n", name, faces, found,
                100.0 * found / std::max(faces, 1), mae[0], mae[1], mae[2], mae.mean(), bias[0], bias[1], bias[2],
                geodesic_sum / n);
  }
};

void plot_scatter(const std::vector<FaceResult>& results, const std::string& path, const char* title) {
  const int panel = 320, margin = 40, w = 3 * panel, h = panel + 30;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const char* axes[] = {"yaw", "pitch", "roll"};
  const double range = 99;
  for (int a = 0; a < 3; ++a) {
    const int x0 = a * panel + margin, y0 = 20, size = panel - margin - 10;
    auto to_px = [&](double t, double e) {
      return cv::Point(x0 + static_cast<int>(size * (t + range) / (2 * range)),
                       y0 + size - static_cast<int>(size * (std::clamp(e, -range, range) + range) / (2 * range)));
    };
    cv::rectangle(img, to_px(-range, -range), to_px(range, range), cv::Scalar(0, 0, 0), 1);
    cv::line(img, to_px(-range, -range), to_px(range, range), cv::Scalar(160, 160, 160), 1, cv::LINE_AA);
    for (const FaceResult& r : results)
      if (r.found) cv::circle(img, to_px(r.truth[a], r.estimate[a]), 2, cv::Scalar(200, 60, 0), -1, cv::LINE_AA);
    cv::putText(img, cv::format("%s: estimate vs label (deg, -99..99)", axes[a]), cv::Point(x0, y0 + size + 22),
                cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0));
  }
  cv::putText(img, title, cv::Point(margin, 14), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
  if (!cv::imwrite(path, img)) throw ft::Error(ft::Status::kIo, ft::format("%s: cannot write the plot", path.c_str()));
}

int run_eval_pose(int argc, char** argv) {
  ft::cli::Args args(argc, argv,
                     {"--images", "--frames", "--plot", "--out", "--convention", "--geometry", "--stage-geometry", "--gt-source", "--folds",
                      "--fold", "--focal", "--config", "--pose-frame", "--record-landmarks", "--replay-landmarks",
                      "--level-pitch", "--level-fade", "--level-gain", "--jaw-convention", "--track-start-modes", "--track-start-below"},
                     {"--gt-landmarks", "--other-folds", "--gray"});
  if (args.has("--help")) {
    std::printf("%s", kUsage);
    return 0;
  }
  if (!args.has("--images")) throw ft::cli::UsageError(std::string("--images is required\n") + kUsage);
  const std::string dir = args.get("--images");
  const long frames = args.get_int("--frames", 30);
  if (frames < 1 || frames > 10000) throw ft::cli::UsageError("--frames must be 1..10000");
  const PoseConvention convention = ft::cli::pose_convention_from(args.get("--convention", "aflw"));
  const bool gt = args.has("--gt-landmarks");
  const std::string source = args.get("--gt-source", "pts");
  if (source != "pts" && source != "labels") throw ft::cli::UsageError("--gt-source takes pts or labels");
  const int folds = static_cast<int>(args.get_int("--folds", 0)), fold = static_cast<int>(args.get_int("--fold", 0));
  if (folds < 0 || (folds > 0 && (fold < 0 || fold >= folds))) throw ft::cli::UsageError("--fold must be in 0..folds-1");

  const std::string pose_frame = args.get("--pose-frame", "camera");
  if (pose_frame != "camera" && pose_frame != "ray") throw ft::cli::UsageError("--pose-frame takes camera or ray");
  const std::string record_dir = args.get("--record-landmarks"), replay_dir = args.get("--replay-landmarks");
  if ((!record_dir.empty() || !replay_dir.empty()) && gt)
    throw ft::cli::UsageError("--record-landmarks / --replay-landmarks are for the own detector, not --gt-landmarks");
  if (!record_dir.empty() && !replay_dir.empty())
    throw ft::cli::UsageError("--record-landmarks and --replay-landmarks exclude each other");
  if (!record_dir.empty()) fs::create_directories(record_dir);
  const std::vector<ft::cli::PoseLabel> labels = ft::cli::read_pose_labels((fs::path(dir) / "labels.csv").string());
  const double focal = args.get_double("--focal", 0);
  if (!(focal >= 0 && focal < 1e6)) throw ft::cli::UsageError("--focal must be 0 (= image width) or a focal length in pixels");
  // The shipped stage table belongs with the shipped shared one: a fold's own --geometry
  // runs without it unless a stage table of the same fold is given.
  const std::string geometry_choice = args.get("--geometry", "shipped");
  const std::string stage_choice = args.get("--stage-geometry", geometry_choice == "shipped" ? "shipped" : "same");
  const Eigen::Matrix3Xd stage_geometry = stage_choice == "same"      ? Eigen::Matrix3Xd()
                                          : stage_choice == "shipped" ? ft::landmark_stage_neutral_landmarks()
                                                                      : ft::read_landmark_geometry(stage_choice);
  PoseRunner runner(geometry_from(geometry_choice), stage_geometry, static_cast<int>(frames),
                    static_cast<float>(focal), args.get("--config"));
  if (args.has("--level-pitch")) {
    const double level = args.get_double("--level-pitch", 0);
    if (!(std::abs(level) <= 45)) throw ft::cli::UsageError("--level-pitch must be within +-45 degrees");
    const std::string fade = args.get("--level-fade", "none");
    if (fade != "none" && fade != "cos2") throw ft::cli::UsageError("--level-fade takes none or cos2");
    const double gain = args.get_double("--level-gain", 0);
    if (!(std::abs(gain) <= 2)) throw ft::cli::UsageError("--level-gain must be within +-2");
    runner.set_level_pitch(level, fade == "cos2", gain);
  } else if (args.has("--level-gain")) {
    throw ft::cli::UsageError("--level-gain needs --level-pitch DEG");
  }
  const std::string jaw = args.get("--jaw-convention", "outline");
  if (jaw != "outline" && jaw != "surface") throw ft::cli::UsageError("--jaw-convention takes outline or surface");
  if (jaw == "surface" && !gt) throw ft::cli::UsageError("--jaw-convention is for --gt-landmarks (the pushed points)");
  runner.set_jaw_convention(jaw == "surface" ? FT_JAW_SURFACE : FT_JAW_OUTLINE);
  const ft::cli::TrackingStartArgs start = ft::cli::tracking_start_from_args(args);
  runner.set_tracking_start_modes(start.modes, start.below_deg);
  const bool other_folds = args.has("--other-folds");
  const bool push_gray = args.has("--gray");
  if (other_folds && folds == 0) throw ft::cli::UsageError("--other-folds needs --folds N --fold J");
  std::vector<FaceResult> results;
  std::ofstream csv;
  if (args.has("--out")) {
    csv.open(args.get("--out"));
    if (!csv) throw ft::Error(ft::Status::kIo, ft::format("%s: cannot write", args.get("--out").c_str()));
    csv << "name,found,yaw_true,pitch_true,roll_true,yaw_est,pitch_est,roll_est,yaw_err,pitch_err,roll_err,geodesic_deg\n";
  }
  std::array<BinStats, 4> bins;  // |yaw| [0,30], (30,60], (60,99], all
  for (size_t index = 0; index < labels.size(); ++index) {
    const ft::cli::PoseLabel& label = labels[index];
    if (ft::cli::in_fold(index, folds, fold) == other_folds || !ft::cli::within_protocol(label)) continue;
    const std::string image_path = (fs::path(dir) / (label.name + ".jpg")).string();
    const cv::Mat image = cv::imread(image_path, push_gray ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
    if (image.empty()) throw ft::Error(ft::Status::kIo, ft::format("%s: cannot read the image", image_path.c_str()));
    ft_state state;
    FaceResult r;
    r.truth = label.angles_deg;
    if (!replay_dir.empty()) {
      r.found = runner.replay(read_landmark_record((fs::path(replay_dir) / (label.name + ".lmk")).string()), image.cols,
                              image.rows, state);
    } else if (!gt) {
      std::vector<ft::LandmarkResult> recorded;
      r.found = runner.run_image(image, state, record_dir.empty() ? nullptr : &recorded);
      if (!record_dir.empty()) write_landmark_record((fs::path(record_dir) / (label.name + ".lmk")).string(), recorded);
    } else {
      ft::Shape points;
      if (source == "pts") {
        points = ft::read_pts((fs::path(dir) / (label.name + ".pts")).string());
      } else {
        for (int i = 0; i < ft::kShapePoints; ++i)
          points[static_cast<size_t>(i)] = cv::Point2f(static_cast<float>(label.points(0, i)), static_cast<float>(label.points(1, i)));
      }
      r.found = runner.run_landmarks(points, image.cols, image.rows, state);
    }
    if (r.found) {
      Eigen::Matrix3d estimated = ft::cli::rotation_from_facetrack(state.rotation_deg);
      if (pose_frame == "ray") estimated = relative_to_line_of_sight(estimated, state, image.cols, image.rows, focal);
      r.estimate = ft::cli::angles_from_rotation(estimated, convention);
      for (int a = 0; a < 3; ++a) r.error[a] = wrap_deg(r.estimate[a] - r.truth[a]);
      r.geodesic_deg = geodesic_deg(estimated, ft::cli::rotation_from_angles(r.truth, convention));
    }
    const double yaw = std::abs(r.truth[0]);
    bins[yaw <= 30 ? 0 : yaw <= 60 ? 1 : 2].add(r);
    bins[3].add(r);
    results.push_back(r);
    if (csv.is_open())
      csv << label.name << ',' << (r.found ? 1 : 0) << ',' << r.truth[0] << ',' << r.truth[1] << ',' << r.truth[2] << ','
          << r.estimate[0] << ',' << r.estimate[1] << ',' << r.estimate[2] << ',' << r.error[0] << ',' << r.error[1]
          << ',' << r.error[2] << ',' << r.geodesic_deg << '\n';
  }
  const std::string frame_count = replay_dir.empty() ? ft::format("%ld frames", frames) : std::string("the recorded frames");
  std::printf("eval-pose: %s, %s, %s per image, labels in the %s convention, pose in the %s frame\n", dir.c_str(),
              gt ? (source == "pts" ? "labelled landmarks (NAME.pts)" : "labelled landmarks (labels.csv x,y)")
                 : replay_dir.empty() ? "own detector and landmarks" : "own detector's recorded landmarks",
              frame_count.c_str(), convention == PoseConvention::kAflw ? "aflw" : "facetrack",
              pose_frame == "ray" ? "line-of-sight" : "camera");
  std::printf("|yaw| bin faces found  share   MAE yaw   pitch    roll    mean    bias yaw   pitch    roll   geodesic\n");
  const char* names[] = {"[0,30]", "(30,60]", "(60,99]", "all"};
  for (size_t b = 0; b < bins.size(); ++b) bins[b].print(names[b]);
  if (args.has("--plot")) {
    plot_scatter(results, args.get("--plot"), gt ? "eval-pose, labelled landmarks" : "eval-pose, own detector");
    std::printf("plot: %s\n", args.get("--plot").c_str());
  }
  return 0;
}

}  // namespace

FT_REGISTER_COMMAND("eval-pose", "head pose against labelled faces (AFLW2000-3D format): MAE, bias, geodesic per yaw bin",
                    run_eval_pose);

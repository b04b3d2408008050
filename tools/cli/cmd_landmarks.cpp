// `facetrack landmarks`: detector + SDM regressor on images, one 300-W .pts per face.
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli/landmark_cli_common.h"
#include "common/error.h"
#include "landmarks/pts_io.h"

namespace {

constexpr const char* kUsage =
    "usage: facetrack landmarks --out OUTDIR [--model MODEL] [--detector CASCADE.xml] [--min-face PX]\n"
    "                           [--min-confidence C] [--lead-stages K] [--model-lead 0|1] [--mirror 0|1]\n"
    "                           [--mirror-stages K]"
    " [--tilted 0|1] [--init-from-pts]\n"
    "                           [--profile 0|1] [--profile-model MODEL] [--profile-from DEG] [--frontal-below DEG]\n"
    "                           [--hand-over-agreement A] [--agreement-turning-back 0|1] [--hand-back-contest DEG]\n"
    "                           [--near-profile-model MODEL --near-profile-below DEG]\n"
    "                           [--tracked-profile-from DEG --tracked-frontal-below DEG]\n"
    "                           [--profile-neighbors N] [--profile-min-face PX] [--profile-step S]\n"
    "                           [--cnn 0|1] [--cnn-model MODEL.onnx] [--cnn-score S] [--cnn-colour 0|1|2] [--nearer-face 0|1]"
    " [--haar-profile 0|1]"
    " [--views FILE.csv]\n"
    "                           [--hold N [--keep-confidence K] [--refit 0|1] [--held-out DIR] [--lose-on DIR]]\n"
    "                           [--faces N] IMAGE_OR_DIR...\n"
    "  Writes OUTDIR/NAME.pts (300-W format, 1-based) for every image with a face; an image\n"
    "  without a face gets no file and a line on stderr. As in the tracker, the detector's boxes\n"
    "  are fitted largest first and the first fit with confidence >= C (default 0.5, 0 = keep the\n"
    "  largest box's fit) is the face. A box is placed by the model's detection lead (if it has\n"
    "  one; --model-lead 0: by the cascade's first K stages, default 1), then the whole cascade\n"
    "  runs again from the mean shape aligned to it (--lead-stages 0: the cascade from the box\n"
    "  alone); --mirror 1 adds a second fit on the mirrored face region, averaged\n"
    "  (of its last --mirror-stages K stages). When no upright box gives an accepted fit, the image is\n"
    "  searched again turned by 15 degrees each way, for tilted heads (--tilted 0: upright only).\n"
    "  With a profile model (--profile-model, default the bundled landmarks68_profile.ftlm if\n"
    "  installed; --profile 0: none) the profile cascade searches both sides after the upright\n"
    "  search, and a fit whose estimated yaw reaches --profile-from DEG (default 30) is fitted\n"
    "  again by the profile model, a profile fit below --frontal-below DEG (default 20) by the\n"
    "  frontal one; in tracking mode (--hold) only if the two fits' inner points agree within A of\n"
    "  sqrt(w*h) of the face's box (--hand-over-agreement, default 0.03; 0 = always); with\n"
    "  --agreement-turning-back 0 only a turn away from frontal is held to it (default 1: both ways);\n"
    "  --hand-back-contest DEG (default 0, off): a tracked profile fit whose estimated |yaw| is below\n"
    "  DEG is also fitted by the frontal model, and handed back when that fit is more confident.\n"
    "  --near-profile-model with --near-profile-below DEG (default 0, off): in tracking mode a profile\n"
    "  view whose last fit's estimated |yaw| is below DEG is fitted by that model instead.\n"
    "  --tracked-profile-from DEG --tracked-frontal-below DEG (default 0, off): tracking mode (--hold)\n"
    "  changes the view at these angles instead of --profile-from / --frontal-below.\n"
    "  --views FILE.csv writes name,view,estimated_yaw_deg,confidence per face;\n"
    "  --profile-neighbors N: the profile cascade's min_neighbors (default 3); --profile-min-face PX\n"
    "  and --profile-step S: its smallest face over the whole image (default 0 = --min-face) and\n"
    "  one pass at step S (default 0 = the upright search's two passes); faster, but they lose\n"
    "  turned faces (bench/landmarks/turned_heads.txt).\n"
    "  --cnn 1 (default 1 if the profile model was fitted to the CNN's boxes, else 0) adds the\n"
    "  CNN face detector after the upright search (the bundled\n"
    "  face_detector_mnv3.onnx or --cnn-model; --cnn-score S its least score, default 0.2): its\n"
    "  boxes are fitted by the frontal model, and where that fit is refused by the profile model in\n"
    "  both views; --haar-profile 0 then leaves the profile cascade out. It finds more turned\n"
    "  faces, fits them worse, and costs 13 ms a frame against the cascade's 94 (turned_heads.txt).\n"
    "  --cnn-colour 2 (the default, as the tracker): the CNN runs on gray, and again on the colour image\n"
    "  when none of the gray boxes gives an accepted fit (the fits are on gray as ever; turned_heads.txt,\n"
    "  twentieth round); 1: on colour only (nineteenth round); 0: on gray only.\n"
    "  --nearer-face 1 (default 0): when the upright search finds a face, the CNN runs on gray once\n"
    "  more, and another face it accepts with at least twice the box area is the face instead (the\n"
    "  nearer person; turned_heads.txt, sixty-first round; eval-turns --nearer-face 1 for the tracker).\n"
    "  --cnn-side-margin M: a profile fit of a CNN box counts only if its confidence beats the\n"
    "  other side's by M (default 0.1).\n"
    "  --cnn-refine K: a refused profile fit of a CNN box is fitted again by up to K tracking\n"
    "  passes from its own shape, until one is accepted (default 3, as the tracker; 0: not;\n"
    "  --cnn-refine-frontal 1: the frontal model's fit of the box too; turned_heads.txt, ninth and\n"
    "  sixteenth rounds); --cnn-refine-confirm 0|1|2: such a fit counts only if one more tracking pass\n"
    "  keeps it (1, the default: at the tracking mode's keep share, eleventh round; 2: at the\n"
    "  confidence test itself, twelfth round; 0: no confirming pass).\n"
    "  --cnn-roll DEG: a CNN box none of whose upright fits is accepted is fitted again from starts\n"
    "  turned by +DEG, then -DEG (default 30, as the tracker; 0: not; turned_heads.txt, fourteenth round);\n"
    "  --cnn-roll-best 1: both turns are fitted and the more confident accepted fit wins (seventeenth).\n"
    "  --cnn-frontal-confidence C, --cnn-profile-confidence C: the confidence a CNN box's frontal fit\n"
    "  and its profile fits need (default --min-confidence; turned_heads.txt, twenty-second round).\n"
    "  --cnn-shift-starts S, --cnn-scale-starts S: when no CNN box gives an accepted fit, the largest\n"
    "  box is fitted again moved sideways by +-S of its width / scaled by 1 -+ S (default 0: not;\n"
    "  twenty-third round).\n"
    "  --cnn-frame-roll DEG: when every other search is refused, the CNN also runs on the frame turned\n"
    "  by +DEG and -DEG, for heads on their side (default 60, the thirty-third round; 0: not).\n"
    "  --cnn-min-fit-share S: a CNN box's fit counts only if the longer side of its points' box is\n"
    "  at least S of the box's (default 0: no check; twenty-seventh round).\n"
    "  --track-refine K (with --hold): a refused tracking fit is fitted again by up to K tracking\n"
    "  passes from its own shape before the refit (default 3, as the tracker; turned_heads.txt,\n"
    "  tenth round).\n"
    "  --profile-contest M: an accepted frontal fit is fitted by the profile model in both views\n"
    "  too, and replaced by the better side if that beats the frontal fit's confidence by M\n"
    "  (default 0, as the tracker; negative: no contest; turned_heads.txt, seventh round).\n"
    "  --hold N: each found face is then tracked N more frames on the same image, as the tracker's\n"
    "  tracking mode does (its view's model from the last shape, then the hand-over); prints how\n"
    "  many faces stay found all N frames, by the view they were found in (--views adds a held\n"
    "  column: the frames held). A still should never be lost: a fit the confidence classifier\n"
    "  refuses on an unchanged image is a tracker that drops faces. As in the tracker, a tracked face\n"
    "  is kept at confidence >= --keep-confidence K (default 0.6 x C) and a refused tracking fit is\n"
    "  fitted again as detection mode does from the last shape (--refit 0: not); --held-out DIR\n"
    "  writes the last shape of each held face; --lose-on DIR then tracks each held face N frames\n"
    "  more on a face-free image of DIR (resized to the photo) and prints how many it keeps.\n"
    "  --faces N (1..8, default 1): up to N faces per image, for scoring a labelled face in a photo of\n"
    "  several people: the search runs again with each found face's landmark hull filled with its mean\n"
    "  grey, and a further accepted face whose box centre is outside every earlier face's box is\n"
    "  written as NAME.face2.pts, NAME.face3.pts, ... (NAME.pts stays the first, the tracker's face;\n"
    "  --views and --hold see the first only; turned_heads.txt, eighteenth round).\n"
    "  --init-from-pts starts from the box of NAME.pts next to the\n"
    "  image instead of running the detector (protocol comparisons; no confidence test).\n";

namespace fs = std::filesystem;

// The reference shape placed so its bounding box is the box of the given points.
ft::Shape start_from_points_box(const ft::SdmModel& model, const ft::Shape& points) {
  cv::Rect2f ref = ft::bounding_box(model.frame.reference), box = ft::bounding_box(points);
  ft::Shape s;
  for (int i = 0; i < ft::kShapePoints; ++i)
    s[i] = {box.x + (model.frame.reference[i].x - ref.x) * box.width / ref.width,
            box.y + (model.frame.reference[i].y - ref.y) * box.height / ref.height};
  return s;
}

// The image with each face's landmark hull filled with the hull's mean colour: the
// detectors find nothing there, so the next search finds the next face (--faces).
cv::Mat with_faces_filled(const cv::Mat& image, const std::vector<ft::Shape>& faces) {
  cv::Mat out = image.clone();
  for (const ft::Shape& face : faces) {
    std::vector<cv::Point> points, hull;
    for (const cv::Point2f& p : face) points.emplace_back(cvRound(p.x), cvRound(p.y));
    cv::convexHull(points, hull);
    cv::Mat mask = cv::Mat::zeros(image.size(), CV_8U);
    cv::fillConvexPoly(mask, hull, cv::Scalar(255));
    out.setTo(cv::mean(image, mask), mask);
  }
  return out;
}

// A fit is a further face when its box centre is outside every earlier face's box.
bool is_another_face(const ft::Shape& shape, const std::vector<ft::Shape>& earlier) {
  const cv::Rect2f box = ft::bounding_box(shape);
  const cv::Point2f centre(box.x + 0.5f * box.width, box.y + 0.5f * box.height);
  for (const ft::Shape& face : earlier)
    if (ft::bounding_box(face).contains(centre)) return false;
  return true;
}

// --faces N (1..8): the faces written per image.
int faces_per_image(const ft::cli::Args& args) {
  const long n = args.get_int("--faces", 1);
  if (n < 1 || n > 8) throw ft::cli::UsageError("--faces must be in 1..8");
  return static_cast<int>(n);
}

// --track-refine K: TrackMode::refine_passes (0..10).
int track_refine_passes(const ft::cli::Args& args) {
  const long k = args.get_int("--track-refine", ft::TrackMode{}.refine_passes);
  if (k < 0 || k > 10) throw ft::cli::UsageError("--track-refine must be in 0..10");
  return static_cast<int>(k);
}

// Frames (of `frames`) the tracking mode keeps the face on an image; `fit` ends as the last kept fit.
int frames_held(const ft::ViewRegressors& regs, const cv::Mat& gray, ft::ViewedFit& fit, int frames,
                float min_confidence, const ft::TrackMode& mode, const ft::ViewSwitch& rule) {
  for (int k = 0; k < frames; ++k) {
    std::optional<ft::ViewedFit> next = ft::track_and_hand_over(regs, gray, fit, min_confidence, mode, rule);
    if (!next) return k;
    fit = *next;
  }
  return frames;
}

// --hold and its companions: each found face tracked on its photo as the
// tracker's tracking mode does, then (--lose-on) on a face-free image, and the
// tallies by the view it was found in. Options are checked at construction.
class HoldCheck {
 public:
  HoldCheck(const ft::cli::Args& args, float min_confidence, const ft::BoxFitMode& mode, const ft::ViewSwitch& rule)
      : frames_(static_cast<int>(args.get_int("--hold", 0))),
        keep_(static_cast<float>(args.get_double("--keep-confidence", ft::kKeepConfidenceShare * min_confidence))),
        track_{mode.mirror_stages > 0, args.get_int("--refit", 1) != 0, track_refine_passes(args)},
        rule_(rule),
        held_out_(args.get("--held-out")) {
    if (frames_ < 0 || frames_ > 1000) throw ft::cli::UsageError("--hold wants 0..1000 frames");
    if (!(keep_ >= 0.0f && keep_ <= 1.0f)) throw ft::cli::UsageError("--keep-confidence must be in 0..1");
    if (args.has("--lose-on")) face_free_ = ft::list_images(args.get("--lose-on"));
    if (args.has("--lose-on") && (face_free_.empty() || frames_ == 0))
      throw ft::cli::UsageError("--lose-on wants a directory of images and --hold N");
    if (!held_out_.empty()) fs::create_directories(held_out_);
  }
  bool enabled() const { return frames_ > 0; }

  // The frames the face found on `gray` is held there.
  int run(const ft::ViewRegressors& regs, const cv::Mat& gray, const ft::ViewedFit& found, const std::string& path) {
    ft::ViewedFit last = found;
    const int held = frames_held(regs, gray, last, frames_, keep_, track_, rule_);
    const bool front = found.view == ft::FaceView::kFrontal;
    (front ? frontal_ : profile_) += 1;
    if (held < frames_) return held;
    (front ? frontal_held_ : profile_held_) += 1;
    if (!held_out_.empty()) ft::write_pts((fs::path(held_out_) / (ft::stem_of(path) + ".pts")).string(), last.fit.shape);
    if (!face_free_.empty()) lose_on_face_free(regs, gray.size(), last, path);
    return held;
  }

  void report() const {
    if (!enabled()) return;
    std::fprintf(stderr, "held %d tracking frames: %d of %d found faces (frontal %d of %d, profile %d of %d)\n", frames_,
                 frontal_held_ + profile_held_, frontal_ + profile_, frontal_held_, frontal_, profile_held_, profile_);
    if (tried_ > 0)
      std::fprintf(stderr, "kept on a face-free image: %d of %d held faces for at least one frame, %d for all %d\n",
                   kept_, tried_, kept_all_, frames_);
  }

 private:
  // The next face-free image, at the photo's size: a tracker must lose the face there.
  void lose_on_face_free(const ft::ViewRegressors& regs, cv::Size size, ft::ViewedFit last, const std::string& path) {
    const std::string& image = face_free_[static_cast<size_t>(tried_) % face_free_.size()];
    cv::Mat empty = cv::imread(image, cv::IMREAD_GRAYSCALE);
    if (empty.empty()) return;
    cv::resize(empty, empty, size, 0, 0, cv::INTER_AREA);
    ++tried_;
    const int kept = frames_held(regs, empty, last, frames_, keep_, track_, rule_);
    if (kept > 0) std::fprintf(stderr, "%s: kept %d frames on the face-free %s\n", path.c_str(), kept, image.c_str());
    kept_ += kept > 0 ? 1 : 0;
    kept_all_ += kept == frames_ ? 1 : 0;
  }

  int frames_;
  float keep_;
  ft::TrackMode track_;
  ft::ViewSwitch rule_;
  std::string held_out_;
  std::vector<std::string> face_free_;
  int frontal_ = 0, frontal_held_ = 0, profile_ = 0, profile_held_ = 0;
  int tried_ = 0, kept_ = 0, kept_all_ = 0;
};

int run_landmarks(int argc, char** argv) {
  ft::cli::Args args(argc, argv, ft::cli::with_view_switch_flags({"--out", "--model", "--detector", "--min-face", "--min-confidence", "--lead-stages", "--model-lead", "--mirror",
                      "--mirror-stages", "--tilted", "--profile", "--profile-model", "--views", "--profile-neighbors", "--profile-min-face", "--profile-step", "--cnn", "--cnn-model", "--cnn-score", "--haar-profile", "--hold", "--keep-confidence", "--held-out", "--refit", "--lose-on", "--cnn-side-margin", "--profile-contest", "--cnn-refine", "--cnn-refine-frontal", "--cnn-refine-confirm", "--track-refine", "--cnn-roll", "--cnn-roll-best", "--faces", "--cnn-colour", "--nearer-face", "--cnn-frontal-confidence", "--cnn-profile-confidence", "--cnn-shift-starts", "--cnn-scale-starts", "--cnn-frame-roll", "--cnn-min-fit-share"}),
                     {"--init-from-pts"});
  if (args.has("--help")) {
    std::printf("%s", kUsage);
    return 0;
  }
  if (!args.has("--out") || args.positional().empty()) throw ft::cli::UsageError(std::string("--out and at least one image are required\n") + kUsage);
  std::vector<std::string> images;
  for (const auto& p : args.positional()) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      for (auto& i : ft::list_images(p)) images.push_back(i);
    } else {
      images.push_back(p);
    }
  }
  // Options are checked before anything is loaded or written.
  const float min_confidence = ft::cli::min_confidence_from_args(args);
  const ft::BoxFitMode mode = ft::cli::box_fit_mode_from_args(args);
  const bool tilted = ft::cli::tilted_from_args(args);
  const ft::ViewSwitch rule = ft::cli::view_switch_from_args(args);
  HoldCheck hold(args, min_confidence, mode, rule);
  const int faces = faces_per_image(args);
  auto model = ft::cli::load_landmark_model(args);
  auto profile_model = ft::cli::load_profile_model(args);
  ft::DetectorOptions detector_options = ft::cli::detector_from_args(args, *model);
  // A profile model fitted to the CNN's boxes has no cascade of its own: the CNN finds its faces.
  if (profile_model) detector_options.profile_cascade_path = ft::profile_cascade_path_for(*profile_model);
  if (profile_model && detector_options.profile_cascade_path.empty() &&
      !ft::is_cnn_detector_name(profile_model->detector_cascade))
    throw ft::Error(ft::Status::kNotFound, "the profile model's cascade " + profile_model->detector_cascade + " is not installed");
  ft::FaceDetector detector(detector_options);
  // As in the tracker: the CNN searches for turned heads when the profile model was
  // fitted to its boxes (bench/landmarks/turned_heads.txt, fourth round).
  const bool cnn_fitted = profile_model && ft::is_cnn_detector_name(profile_model->detector_cascade);
  std::unique_ptr<ft::CnnFaceDetector> cnn = ft::cli::cnn_detector_from_args(args, cnn_fitted);
  ft::cli::TurnedSearch turned;
  turned.cnn = cnn.get();
  turned.haar_profile = args.get_int("--haar-profile", 1) != 0;
  const long cnn_colour = args.get_int("--cnn-colour", 2);
  if (cnn_colour < 0 || cnn_colour > 2) throw ft::cli::UsageError("--cnn-colour must be 0, 1 or 2");
  turned.colour_after_gray = cnn_colour == 2;
  turned.nearer_face = ft::cli::nearer_face_from_args(args);
  ft::SdmRegressor regressor(model);
  std::optional<ft::SdmRegressor> profile, near_profile;
  if (profile_model) profile.emplace(profile_model);
  if (auto near_model = ft::cli::load_near_profile_model(args)) near_profile.emplace(near_model);
  std::FILE* views = nullptr;
  if (args.has("--views")) {
    views = std::fopen(args.get("--views").c_str(), "w");
    if (views == nullptr) throw ft::Error(ft::Status::kIo, "cannot write " + args.get("--views"));
    std::fprintf(views, hold.enabled() ? "name,view,estimated_yaw_deg,confidence,held\n" : "name,view,estimated_yaw_deg,confidence\n");
  }
  const std::string out = args.get("--out");
  fs::create_directories(out);
  const bool from_pts = args.has("--init-from-pts");
  int written = 0, failed = 0;
  for (const auto& path : images) {
    cv::Mat gray = cv::imread(path, cv::IMREAD_GRAYSCALE);
    // The colour image is read apart (so the gray one stays what it was without it),
    // once, and only if a CNN search asks for it.
    std::optional<cv::Mat> colour;
    const auto colour_image = [&colour, &path]() {
      if (!colour) colour = cv::imread(path, cv::IMREAD_COLOR);
      return *colour;
    };
    turned.colour = cnn_colour != 0 ? std::function<cv::Mat()>(colour_image) : std::function<cv::Mat()>();
    if (gray.empty()) {
      std::fprintf(stderr, "%s: unreadable image, skipped\n", path.c_str());
      ++failed;
      continue;
    }
    ft::FitResult fit;
    if (from_pts) {
      std::string pts = fs::path(path).replace_extension(".pts").string();
      try {
        fit = regressor.fit(gray, start_from_points_box(*model, ft::read_pts(pts)));
      } catch (const ft::Error& e) {
        std::fprintf(stderr, "%s: %s, skipped\n", path.c_str(), e.what());
        ++failed;
        continue;
      }
    } else {
      ft::cli::StillDetection found = ft::cli::detect_still(detector, regressor, gray, tilted, min_confidence, mode,
                                                                 profile ? &*profile : nullptr, rule, turned);
      if (found.boxes == 0) {
        std::fprintf(stderr, "%s: no face found\n", path.c_str());
        continue;
      }
      if (!found.fit.accepted) {
        std::fprintf(stderr, "%s: no face accepted (%d detector box%s fitted, largest's confidence %.3f < %.2f)\n",
                     path.c_str(), found.fit.tried, found.fit.tried == 1 ? "" : "es", found.fit.first->confidence,
                     min_confidence);
        continue;
      }
      fit = *found.fit.accepted;
      const ft::ViewRegressors regs{&regressor, profile ? &*profile : nullptr, near_profile ? &*near_profile : nullptr};
      const int held = hold.enabled() ? hold.run(regs, gray, {fit, found.fit.view}, path) : 0;
      if (views != nullptr) {
        std::fprintf(views, "%s,%s,%.1f,%.3f", ft::stem_of(path).c_str(), ft::view_name(found.fit.view),
                     ft::estimated_yaw_deg(fit.shape), fit.confidence);
        if (hold.enabled()) std::fprintf(views, ",%d", held);
        std::fprintf(views, "\n");
      }
    }
    ft::write_pts((fs::path(out) / (ft::stem_of(path) + ".pts")).string(), fit.shape);
    ++written;
    std::vector<ft::Shape> found_faces{fit.shape};
    while (!from_pts && static_cast<int>(found_faces.size()) < faces) {
      ft::cli::TurnedSearch turned_filled = turned;
      turned_filled.nearer_face = false;  // the faces after the first are any others, not nearer ones
      if (turned.colour)
        turned_filled.colour = [&turned, &found_faces]() {
          const cv::Mat bgr = turned.colour();
          return bgr.empty() ? bgr : with_faces_filled(bgr, found_faces);
        };
      const ft::cli::StillDetection next =
          ft::cli::detect_still(detector, regressor, with_faces_filled(gray, found_faces), tilted, min_confidence,
                                mode, profile ? &*profile : nullptr, rule, turned_filled);
      if (!next.fit.accepted || !is_another_face(next.fit.accepted->shape, found_faces)) break;
      found_faces.push_back(next.fit.accepted->shape);
      const std::string name = ft::stem_of(path) + ".face" + std::to_string(found_faces.size()) + ".pts";
      ft::write_pts((fs::path(out) / name).string(), found_faces.back());
    }
  }
  if (views != nullptr) std::fclose(views);
  std::fprintf(stderr, "%d of %zu images: landmarks written to %s\n", written, images.size(), out.c_str());
  hold.report();
  return failed == 0 ? 0 : 1;
}

}  // namespace

FT_REGISTER_COMMAND("landmarks", "68 landmarks on images (detector + SDM), written as .pts", run_landmarks);

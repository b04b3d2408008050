// `facetrack eval-turns`: the landmark stage's tracking mode on turning heads made from
// labelled stills (landmarks/turned_photo.h: each face warped by yaw one degree a frame),
// for issue 23's "keep a face as it turns, hand over between views without a jump".
// There is no annotated video of a turning head here; what the warp can and cannot
// show is in turned_photo.h.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "capi/tracker_map.h"
#include "cli/command.h"
#include "cli/landmark_cli_common.h"
#include "cli/pose_labels.h"
#include "common/error.h"
#include "landmarks/shape.h"
#include "landmarks/turned_photo.h"
#include "tracker/tracker.h"

namespace {

namespace fs = std::filesystem;

constexpr const char* kUsage =
    "usage: facetrack eval-turns --images DIR [--folds N --fold J] [--model MODEL] [--profile-model MODEL]\n"
    "                            [--from-yaw A] [--to-yaw B] [--turn D] [--back E] [--csv FILE]\n"
    "                            [--profile-from DEG] [--frontal-below DEG] [--hand-over-agreement A]\n"
    "                            [--agreement-turning-back 0|1] [--hand-back-contest DEG]\n"
    "                            [--near-profile-model MODEL --near-profile-below DEG]\n"
    "                            [--tracked-profile-from DEG --tracked-frontal-below DEG]\n"
    "                            [--glide S,N[,jaw]] [--track-start-modes K [--track-start-below DEG]]\n"
    "                            [--nearer-face 0|1]\n"
    "  DIR holds NAME.jpg and labels.csv (AFLW2000-3D format, as eval-pose). Each face whose labelled\n"
    "  |yaw| is within [A, B] (default 15..35) and |pitch|, |roll| <= 30 becomes a sequence: its\n"
    "  fitted 3D points turned about the vertical axis (landmarks/turned_photo.h) one degree a frame,\n"
    "  out by D (default 35: further from frontal), held 5 frames, back by D + E (default E 20: past\n"
    "  the photo toward frontal) and out again to the photo's own pose. A fresh landmark tracker (the\n"
    "  tracker's search cycle and tracking mode, the views' hand-over) sees the frames in order.\n"
    "  Prints per face and in all: found within the search cycle, frames tracked after that,\n"
    "  losses, new detections, hand-overs between the views, whether the far end (applied |yaw| >= 50)\n"
    "  is fitted in a profile view and the near end (<= 15) in the frontal one, the largest step of\n"
    "  the fit's estimated yaw between frames (the turn moves 1 degree a frame), and the inner points'\n"
    "  (17-67) mean error over sqrt(w*h) of the turned points' box. Each frame's landmarks also go\n"
    "  through the 3D kernel as the tracker runs it (Tracker::push_landmark_result): the steps of its\n"
    "  yaw, what an avatar follows, at the hand-overs and elsewhere. --folds N --fold J: only faces with\n"
    "  index mod N = J (with --profile-model, a fold model trained without them). --csv: per frame.\n"
    "  --profile-from, --frontal-below, --hand-over-agreement, --agreement-turning-back, --hand-back-contest:\n"
    "  the hand-over between the views (as `landmarks`); --near-profile-model with --near-profile-below:\n"
    "  tracking fits a profile view with that model where the last fit's |yaw| is below DEG.\n"
    "  --tracked-profile-from, --tracked-frontal-below: tracking mode's own angles for the change of view.\n"
    "  --glide S,N: the kernel's landmark noise scaled by up to S over the N frames from a change of\n"
    "  view (the tracker's HandOverGlide; default none); S,N,jaw: the jaw outline's (0-16) only.\n"
    "  --track-start-modes K, --track-start-below DEG: the frontal view's tracking start (as eval-pose).\n"
    "  --nearer-face 1: after an upright find, one CNN search on the next frame for a nearer face\n"
    "  (LandmarkTracker::set_look_for_nearer_face; default 0, as the tracker).\n";

struct FaceSummary {
  std::string name;
  bool found = false;      // within the search cycle
  int tracked = 0, frames = 0, losses = 0, detections = 0, handovers = 0;
  int far_frames = 0, far_profile = 0, near_frames = 0, near_frontal = 0;
  double max_step_deg = 0, nme_sum = 0;
  // The kernel's yaw steps between consecutive tracked frames: at a hand-over, and otherwise;
  // and onto a frame where tracking failed and the face was detected again at once.
  std::vector<double> kernel_steps_at_handover, kernel_steps_elsewhere, kernel_steps_at_redetection;
};

class TurnRunner {
 public:
  explicit TurnRunner(const ft::cli::Args& args)
      : frontal_(ft::cli::load_landmark_model(args)),
        profile_(ft::cli::load_profile_model(args)),
        near_profile_(ft::cli::load_near_profile_model(args)),
        rule_(ft::cli::view_switch_from_args(args)),
        start_(ft::cli::tracking_start_from_args(args)),
        nearer_face_(ft::cli::nearer_face_from_args(args)) {
    if (!profile_) throw ft::Error(ft::Status::kNotFound, "eval-turns needs a profile model (--profile-model)");
    if (args.has("--glide")) pose_.set_hand_over_glide(glide_from(args.get("--glide")));
  }

  FaceSummary run(const std::string& name, const cv::Mat& photo, const ft::Points3d& points,
                  const std::vector<float>& turns, double labelled_abs_yaw, std::FILE* csv) {
    const std::unique_ptr<ft::LandmarkTracker> tracker = ft::make_landmark_tracker(
        frontal_, ft::detector_options_for(*frontal_, nullptr, pose_config().min_face_px), profile_,
        static_cast<float>(ft::cli::kDefaultMinConfidence), 1);
    ft::LandmarkTracker& t = *tracker;
    t.set_view_switch(rule_);
    t.set_near_profile_model(near_profile_);
    t.set_tracking_start_modes(start_.modes, start_.below_deg);
    t.set_look_for_nearer_face(nearer_face_);
    pose_.reset();
    FaceSummary s;
    s.name = name;
    bool have_last = false;  // the previous frame's fit, while the face is kept
    bool last_posed = false;  // and the kernel's pose of it
    float last_yaw = 0.0f, last_kernel_yaw = 0.0f;
    ft::FaceView last_view = ft::FaceView::kFrontal;
    for (size_t k = 0; k < turns.size(); ++k) {
      const ft::TurnedPhoto f = ft::turned_photo(photo, points, turns[k]);
      const ft::LandmarkResult r = t.process(f.image);
      pose_.push_landmark_result(r, f.image.cols, f.image.rows, static_cast<int64_t>(k + 1) * kFrameUs);
      const ft::TrackState state = pose_.state();
      const bool posed = r.found && state.tracking == ft::Tracking::kTracking;
      const float kernel_yaw = posed ? state.rotation_deg[0] : 0.0f;
      const double applied = labelled_abs_yaw + turns[k];
      const double nme = r.found ? ft::inner_points_nme(r.points, f.points) : 0.0;
      const float yaw = r.found ? ft::estimated_yaw_deg(r.points) : 0.0f;
      if (csv != nullptr)
        std::fprintf(csv, "%s,%zu,%.1f,%d,%d,%d,%.2f,%.4f,%.2f\n", name.c_str(), k, applied, r.found ? 1 : 0,
                     r.detected ? 1 : 0, static_cast<int>(r.view), yaw, nme, kernel_yaw);
      if (!s.found) {
        if (!r.found && static_cast<int>(k) + 1 < t.search_cycle_frames()) continue;
        if (!r.found) break;  // not found within the cycle: the sequence says nothing of tracking
        s.found = true;
      } else {
        ++s.frames;
        if (!r.found) {
          if (have_last) ++s.losses;
          have_last = last_posed = false;
          continue;
        }
        ++s.tracked;
        if (r.new_face) ++s.detections;
      }
      if (have_last && r.view != last_view) ++s.handovers;
      if (have_last) s.max_step_deg = std::max(s.max_step_deg, static_cast<double>(std::abs(yaw - last_yaw)));
      if (have_last && last_posed && posed)
        (r.new_face ? s.kernel_steps_at_redetection
                    : r.view != last_view ? s.kernel_steps_at_handover : s.kernel_steps_elsewhere)
            .push_back(std::abs(kernel_yaw - last_kernel_yaw));
      have_last = true;
      last_posed = posed;
      last_view = r.view;
      last_yaw = yaw;
      last_kernel_yaw = kernel_yaw;
      s.nme_sum += nme;
      if (applied >= 50.0) {
        ++s.far_frames;
        s.far_profile += r.view != ft::FaceView::kFrontal;
      }
      if (applied <= 15.0) {
        ++s.near_frames;
        s.near_frontal += r.view == ft::FaceView::kFrontal;
      }
    }
    return s;
  }

 private:
  static constexpr int64_t kFrameUs = 33333;  // 30 fps
  // The tracker's defaults (ft_config_init), for the kernel and the detector's least face.
  static ft::TrackerConfig pose_config() {
    ft_config c;
    ft_config_init(&c);
    return ft::core_config(c);
  }

  // --glide S,N[,jaw]: the tracker's HandOverGlide{S, N, jaw_only}.
  static ft::HandOverGlide glide_from(const std::string& text) {
    ft::HandOverGlide g;
    std::string numbers = text;
    const std::string jaw_suffix = ",jaw";
    if (numbers.size() > jaw_suffix.size() &&
        numbers.compare(numbers.size() - jaw_suffix.size(), jaw_suffix.size(), jaw_suffix) == 0) {
      g.jaw_only = true;
      numbers.resize(numbers.size() - jaw_suffix.size());
    }
    char tail = 0;
    if (std::sscanf(numbers.c_str(), "%f,%d%c", &g.peak_scale, &g.frames, &tail) != 2 || !(g.peak_scale >= 1.0f) ||
        g.peak_scale > 100.0f || g.frames < 0 || g.frames > 100)
      throw ft::cli::UsageError("--glide must be S,N or S,N,jaw with 1 <= S <= 100 and 0 <= N <= 100");
    return g;
  }

  std::shared_ptr<const ft::SdmModel> frontal_, profile_, near_profile_;
  ft::ViewSwitch rule_;
  ft::cli::TrackingStartArgs start_;
  bool nearer_face_;
  ft::Tracker pose_{pose_config()};  // the 3D kernel as the tracker runs it, fed the landmarks above
};

void print_summary(const std::vector<FaceSummary>& faces) {
  int found = 0, tracked = 0, frames = 0, never_lost = 0, losses = 0, detections = 0, handed = 0;
  int far_frames = 0, far_profile = 0, near_frames = 0, near_frontal = 0, fits = 0;
  double nme = 0;
  std::vector<double> steps, at_handover, elsewhere, at_redetection;
  for (const FaceSummary& f : faces) {
    if (!f.found) continue;
    ++found;
    tracked += f.tracked;
    frames += f.frames;
    never_lost += f.losses == 0 && f.tracked == f.frames;
    losses += f.losses;
    detections += f.detections;
    handed += f.handovers > 0;
    far_frames += f.far_frames;
    far_profile += f.far_profile;
    near_frames += f.near_frames;
    near_frontal += f.near_frontal;
    nme += f.nme_sum;
    fits += f.tracked + 1;
    steps.push_back(f.max_step_deg);
    at_handover.insert(at_handover.end(), f.kernel_steps_at_handover.begin(), f.kernel_steps_at_handover.end());
    elsewhere.insert(elsewhere.end(), f.kernel_steps_elsewhere.begin(), f.kernel_steps_elsewhere.end());
    at_redetection.insert(at_redetection.end(), f.kernel_steps_at_redetection.begin(),
                          f.kernel_steps_at_redetection.end());
  }
  std::sort(steps.begin(), steps.end());
  auto share = [](int a, int b) { return b > 0 ? 100.0 * a / b : 0.0; };
  // The percent-th percentile of sorted, non-empty values (the lower one).
  auto percentile = [](const std::vector<double>& sorted, size_t percent) {
    return sorted[std::min(sorted.size() - 1, sorted.size() * percent / 100)];
  };
  std::printf("faces %zu, found within the search cycle %d (%.1f%%)\n", faces.size(), found, share(found, static_cast<int>(faces.size())));
  std::printf("frames tracked after that %d of %d (%.1f%%); faces never lost %d (%.1f%%); losses %d; new detections %d\n",
              tracked, frames, share(tracked, frames), never_lost, share(never_lost, found), losses, detections);
  std::printf("faces handed over between the views %d (%.1f%%); far end (|yaw| >= 50) in a profile view %.1f%% of %d frames; "
              "near end (<= 15) frontal %.1f%% of %d\n",
              handed, share(handed, found), share(far_profile, far_frames), far_frames, share(near_frontal, near_frames),
              near_frames);
  if (!steps.empty())
    std::printf("largest estimated-yaw step per face (1 degree a frame applied): median %.1f, 90th percentile %.1f, worst %.1f deg\n",
                percentile(steps, 50), percentile(steps, 90), steps.back());
  std::printf("inner points' NME over the tracked frames: %.2f%%\n", fits > 0 ? 100.0 * nme / fits : 0.0);
  const std::pair<const char*, std::vector<double>*> kernel_steps[] = {
      {"at a hand-over", &at_handover},
      {"elsewhere (same view)", &elsewhere},
      {"at a new detection (tracking failed, found again on the frame)", &at_redetection}};
  for (const auto& [where, v] : kernel_steps) {
    if (v->empty()) continue;
    std::sort(v->begin(), v->end());
    const auto over10 = std::count_if(v->begin(), v->end(), [](double d) { return d > 10.0; });
    std::printf("the kernel's yaw step %s: %zu steps, median %.2f, 90th percentile %.2f, worst %.1f deg, over 10: %ld\n",
                where, v->size(), percentile(*v, 50), percentile(*v, 90), v->back(), static_cast<long>(over10));
  }
}

int run_eval_turns(int argc, char** argv) {
  ft::cli::Args args(argc, argv,
                     ft::cli::with_view_switch_flags({"--images", "--folds", "--fold", "--model", "--profile-model",
                                                      "--from-yaw", "--to-yaw", "--turn", "--back", "--csv", "--glide",
                                                      "--track-start-modes", "--track-start-below", "--nearer-face"}),
                     {});
  if (args.has("--help")) {
    std::printf("%s", kUsage);
    return 0;
  }
  if (!args.has("--images")) throw ft::cli::UsageError(std::string("--images is required\n") + kUsage);
  const std::string dir = args.get("--images");
  const int folds = static_cast<int>(args.get_int("--folds", 0)), fold = static_cast<int>(args.get_int("--fold", 0));
  if (folds < 0 || (folds > 0 && (fold < 0 || fold >= folds))) throw ft::cli::UsageError("--fold must be in 0..folds-1");
  const double from = args.get_double("--from-yaw", 15), to = args.get_double("--to-yaw", 35);
  if (!(from >= 0 && from <= to && to <= 90)) throw ft::cli::UsageError("--from-yaw and --to-yaw must satisfy 0 <= A <= B <= 90");
  const long out = args.get_int("--turn", 35), back = args.get_int("--back", 20);
  if (out < 1 || out > 60 || back < 0 || back > 60) throw ft::cli::UsageError("--turn must be 1..60 and --back 0..60");
  const std::vector<float> turns = ft::turn_schedule(static_cast<int>(out), static_cast<int>(back));
  std::FILE* csv = nullptr;
  if (args.has("--csv")) {
    csv = std::fopen(args.get("--csv").c_str(), "w");
    if (csv == nullptr) throw ft::Error(ft::Status::kIo, "cannot write " + args.get("--csv"));
    std::fprintf(csv, "name,frame,applied_abs_yaw_deg,found,detected,view,estimated_yaw_deg,inner_nme,kernel_yaw_deg\n");
  }
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> csv_guard(csv, csv ? std::fclose : [](std::FILE*) { return 0; });
  TurnRunner runner(args);
  const std::vector<ft::cli::PoseLabel> labels = ft::cli::read_pose_labels((fs::path(dir) / "labels.csv").string());
  std::vector<FaceSummary> faces;
  for (size_t i = 0; i < labels.size(); ++i) {
    const ft::cli::PoseLabel& l = labels[i];
    const double yaw = std::abs(l.angles_deg[0]);
    if (!ft::cli::in_fold(i, folds, fold) || yaw < from || yaw > to || std::abs(l.angles_deg[1]) > 30 ||
        std::abs(l.angles_deg[2]) > 30)
      continue;
    const std::string path = (fs::path(dir) / (l.name + ".jpg")).string();
    const cv::Mat photo = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (photo.empty()) throw ft::Error(ft::Status::kIo, path + ": cannot read the image");
    faces.push_back(runner.run(l.name, photo, ft::cli::fitted_points(l), turns, yaw, csv));
    const FaceSummary& f = faces.back();
    std::fprintf(stderr, "%s |yaw| %.0f: %s, tracked %d/%d, losses %d, hand-overs %d, largest step %.1f\n", l.name.c_str(),
                 yaw, f.found ? "found" : "not found", f.tracked, f.frames, f.losses, f.handovers, f.max_step_deg);
  }
  print_summary(faces);
  return 0;
}

}  // namespace

FT_REGISTER_COMMAND("eval-turns", "tracking mode on turning heads made from labelled stills warped by yaw", run_eval_turns);

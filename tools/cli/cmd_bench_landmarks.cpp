// `facetrack bench-landmarks`: accuracy and single-core speed of the landmark
// stage on an annotated test directory, with the shipped detector in the loop.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <memory>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli/cpu_clock.h"
#include "cli/landmark_cli_common.h"
#include "common/error.h"
#include "landmarks/pts_io.h"

namespace {

constexpr const char* kUsage =
    "usage: facetrack bench-landmarks --data DIR [--model MODEL] [--detector CASCADE.xml] [--repeat N]\n"
    "                                [--min-confidence C] [--lead-stages K] [--model-lead 0|1] [--mirror 0|1]\n"
    "                                [--mirror-stages K] [--tilted 0|1] [--profile 0|1] [--profile-model MODEL]\n"
    "                                [--profile-neighbors N] [--profile-min-face PX] [--profile-step S]\n"
    "                                [--cnn 0|1] [--cnn-model MODEL.onnx] [--cnn-score S] [--cnn-roll DEG]\n"
    "                                [--cnn-refine K] [--cnn-refine-confirm 0|1|2] [--cnn-colour 0|1|2] [--cnn-frame-roll DEG]\n"
    "  On every NAME.jpg + NAME.pts of DIR: detector -> SDM as the tracker runs it (boxes largest\n"
    "  first, each placed by the model's detection lead, or with --model-lead 0 or none by the\n"
    "  cascade's first K stages, default 1, then the whole cascade from the mean shape aligned\n"
    "  to them; the first fit with confidence >= C, default 0.5; --mirror 1 adds the\n"
    "  mirrored view; searched again turned by 15 degrees each way when no upright box gives an\n"
    "  accepted fit, unless --tilted 0), NME against the .pts; the median\n"
    "  per-face time of all regression stages (one core, median of N runs per face): one cascade\n"
    "  from the box, and detection mode as run; the median\n"
    "  detector time on 640x480 frames made from the images; the tracking-mode time; the time of\n"
    "  each stage's steps and the share of its canvas it samples; with a profile model (the bundled\n"
    "  one unless --profile 0) the profile search's time on the same frames (the faces are fitted\n"
    "  by the frontal model alone, as before); the profile search's settings as in `facetrack landmarks`.\n"
    "  With the CNN face detector (the bundled one unless --cnn 0; --cnn-model, --cnn-score) its time too,\n"
    "  and with the profile model also the CNN search as the tracker runs it (the detector and its boxes'\n"
    "  fits; --cnn-roll, --cnn-refine, --cnn-refine-confirm as in `facetrack landmarks`), the frames whose\n"
    "  boxes are all refused apart; with the colour pass where the gray boxes are all refused, as the\n"
    "  still commands (its 640x480 colour frame made before the timer starts; --cnn-colour 0: the gray\n"
    "  search alone, the tracker's first CNN entry; 1: the colour search alone, its second); and the\n"
    "  tracker's turned-frame entry (the frame turned by --cnn-frame-roll DEG, default 60, the CNN on it\n"
    "  and its boxes' fits; 0: not timed).\n";

using ft::cli::thread_cpu_ms;

struct Timer {
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
  double cpu = thread_cpu_ms();
  void stop_into(std::vector<double>& wall_ms, std::vector<double>& cpu_ms) const {
    wall_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall).count());
    cpu_ms.push_back(thread_cpu_ms() - cpu);
  }
};

// Wall-clock laps: the milliseconds since the previous lap (or construction).
struct StepClock {
  std::chrono::steady_clock::time_point last = std::chrono::steady_clock::now();
  void lap_into(std::vector<double>& ms) {
    const auto now = std::chrono::steady_clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(now - last).count());
    last = now;
  }
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

// The image (gray or BGR) scaled to 480 rows (at most 640 columns) centred on a 640x480 mid-gray frame.
cv::Mat vga_frame(const cv::Mat& image) {
  cv::Mat frame(480, 640, image.type(), cv::Scalar::all(128));
  double s = std::min(480.0 / image.rows, 640.0 / image.cols);
  cv::Mat scaled;
  cv::resize(image, scaled, cv::Size(), s, s, cv::INTER_LINEAR);
  scaled.copyTo(frame(cv::Rect((640 - scaled.cols) / 2, (480 - scaled.rows) / 2, scaled.cols, scaled.rows)));
  return frame;
}

// Runs `work` `repeat` times and appends the median wall and CPU milliseconds.
template <typename Work>
void time_median(int repeat, std::vector<double>& wall_ms, std::vector<double>& cpu_ms, Work work) {
  std::vector<double> wall, cpu;
  for (int r = 0; r < repeat; ++r) {
    Timer t;
    work();
    t.stop_into(wall, cpu);
  }
  wall_ms.push_back(median(wall));
  cpu_ms.push_back(median(cpu));
}

// Per stage of the cascade: the median CPU ms of its three steps and the share
// of its canvas that was sampled (what the sparse warp saves).
struct StageSteps {
  std::vector<double> features, projection, update, sampled, described;
  std::vector<double> place, sample, orient, bin;  // the features' four steps (shape_features.h)
};

// Runs the cascade from `start` `repeat` times step by step, as SdmRegressor::fit does.
void time_stages(const ft::SdmModel& model, const cv::Mat& gray, const ft::Shape& start, int repeat,
                 std::vector<StageSteps>& steps) {
  steps.resize(model.stages.size());
  ft::FeatureScratch scratch;
  std::vector<float> descriptors(static_cast<size_t>(ft::kShapePoints) * ft::kDescriptorSize);
  const size_t stages = model.stages.size();
  std::vector<std::vector<double>> f(stages), p(stages), u(stages), place(stages), sample(stages), orient(stages),
      bin(stages);
  for (int r = 0; r < repeat; ++r) {
    ft::PreparedFace face = ft::prepare_face(gray, start, model.frame);
    ft::Shape shape = start;
    for (size_t k = 0; k < model.stages.size(); ++k) {
      const ft::SdmStage& stage = model.stages[k];
      std::vector<float> phi(static_cast<size_t>(stage.feature_size()));
      std::vector<double> unused;
      // describe_shape()'s steps one by one: in all on the thread's CPU clock, like
      // the other steps; each on the steady clock, whose reading costs tens of
      // nanoseconds where the CPU clock's costs about a microsecond here.
      Timer t_features;
      StepClock clock;
      const ft::PlacedPatches placed = ft::place_patches(shape, stage.frame, stage.cell, {}, scratch);
      clock.lap_into(place[k]);
      ft::sample_patches(face, placed, stage.frame, scratch);
      clock.lap_into(sample[k]);
      ft::orient_patches(stage.frame, scratch);
      clock.lap_into(orient[k]);
      ft::bin_patches(placed, stage.cell, stage.norm, scratch, descriptors.data());
      clock.lap_into(bin[k]);
      t_features.stop_into(unused, f[k]);
      const ft::StageInput& in = placed.input;
      Timer t_projection;
      ft::project_descriptors(stage, descriptors.data(), phi.data());
      t_projection.stop_into(unused, p[k]);
      Timer t_update;
      shape = ft::apply_stage(stage, in, phi.data());
      t_update.stop_into(unused, u[k]);
      if (r == 0) {
        const double canvas = static_cast<double>(stage.frame.canvas_width) * stage.frame.canvas_height;
        steps[k].sampled.push_back(scratch.warped.pixels() / canvas);
        steps[k].described.push_back(scratch.described.pixels() / canvas);
      }
    }
  }
  for (size_t k = 0; k < model.stages.size(); ++k) {
    steps[k].features.push_back(median(f[k]));
    steps[k].projection.push_back(median(p[k]));
    steps[k].update.push_back(median(u[k]));
    steps[k].place.push_back(median(place[k]));
    steps[k].sample.push_back(median(sample[k]));
    steps[k].orient.push_back(median(orient[k]));
    steps[k].bin.push_back(median(bin[k]));
  }
}

void print_stage_steps(const ft::SdmModel& model, const std::vector<StageSteps>& steps) {
  std::printf("# per stage, from the detector box: median over faces of the CPU ms of each step "
              "(features: sparse warp, gradients, descriptors), mean share of the canvas sampled / described\n");
  for (size_t k = 0; k < steps.size(); ++k) {
    const ft::SdmStage& stage = model.stages[k];
    std::printf("stage %zu  canvas %dx%d cell %d  sampled %.0f%% described %.0f%%  features %.3f  projection %.3f  "
                "update %.3f\n",
                k + 1, stage.frame.canvas_width, stage.frame.canvas_height, stage.cell, 100 * mean(steps[k].sampled),
                100 * mean(steps[k].described), median(steps[k].features), median(steps[k].projection),
                median(steps[k].update));
  }
  std::printf("# the features' steps (shape_features.h), median wall ms: spans = similarity, corners and canvas "
              "spans; warp; planes = orientation planes; descriptors\n");
  for (size_t k = 0; k < steps.size(); ++k)
    std::printf("stage %zu  spans %.4f  warp %.4f  planes %.4f  descriptors %.4f\n", k + 1, median(steps[k].place),
                median(steps[k].sample), median(steps[k].orient), median(steps[k].bin));
}

int run_bench(int argc, char** argv) {
  ft::cli::Args args(argc, argv, {"--data", "--model", "--profile", "--profile-model", "--detector", "--min-face", "--scale-step", "--coarse-step", "--repeat", "--min-confidence", "--lead-stages", "--model-lead", "--mirror", "--mirror-stages",
                                  "--tilted", "--profile-neighbors", "--profile-min-face", "--profile-step", "--cnn", "--cnn-model", "--cnn-score", "--cnn-roll", "--cnn-refine",
                                  "--cnn-refine-confirm", "--cnn-colour", "--cnn-frame-roll"});
  if (args.has("--help")) {
    std::printf("%s", kUsage);
    return 0;
  }
  if (!args.has("--data")) throw ft::cli::UsageError(std::string("--data is required\n") + kUsage);
  const int repeat = static_cast<int>(std::max(1L, args.get_int("--repeat", 5)));
  const float min_confidence = ft::cli::min_confidence_from_args(args);
  const ft::BoxFitMode mode = ft::cli::box_fit_mode_from_args(args);
  const bool mirror = mode.mirror_stages > 0;
  const bool tilted = ft::cli::tilted_from_args(args);
  cv::setNumThreads(1);  // one core, as the targets are stated
  auto model = ft::cli::load_landmark_model(args);
  // The profile search (of the bundled profile model's cascade, --profile 0: none) is timed
  // on the same frames; the faces are fitted as before, by the frontal model alone.
  auto profile_model = ft::cli::load_profile_model(args);
  ft::DetectorOptions detector_options = ft::cli::detector_from_args(args, *model);
  // A profile model fitted to the CNN's boxes has no cascade of its own: the CNN finds its faces.
  if (profile_model) detector_options.profile_cascade_path = ft::profile_cascade_path_for(*profile_model);
  ft::FaceDetector detector(detector_options);
  ft::SdmRegressor regressor(model);
  std::vector<double> profile_ms, profile_cpu;
  // The CNN detector (the bundled one unless --cnn 0), timed on the same frames.
  std::unique_ptr<ft::CnnFaceDetector> cnn = ft::cli::cnn_detector_from_args(args, true);
  std::vector<double> cnn_ms, cnn_cpu;
  // The CNN search as the tracker's turned-head entry runs it (detect_cnn_and_fit: the
  // detector, then its boxes' fits in the three views), with the profile model; the
  // frames on which no fit is accepted apart, where every box gets all its fits.
  std::unique_ptr<ft::SdmRegressor> profile_regressor;
  if (cnn && profile_model) profile_regressor = std::make_unique<ft::SdmRegressor>(profile_model);
  std::vector<double> search_ms, search_cpu, refused_ms, refused_cpu;
  // The tracker's turned-frame entry (detect_cnn_frame_turned_by_and_fit at +cnn_frame_roll_rad):
  // the frame turned, the CNN on it and its boxes' fits.
  std::vector<double> turned_ms, turned_cpu;
  // --cnn-colour 2 (the still commands'): the search runs the CNN again on the colour frame where
  // the gray boxes are all refused; 0 / 1: the gray / the colour search alone (the tracker's two
  // CNN entries of the search cycle).
  const long cnn_colour = args.get_int("--cnn-colour", 2);
  if (cnn_colour < 0 || cnn_colour > 2) throw ft::cli::UsageError("--cnn-colour must be 0, 1 or 2");
  std::vector<double> errors, confidence;
  std::vector<double> fit_ms, fit_cpu, lead_ms, lead_cpu, mirror_ms, mirror_cpu, track_ms, track_cpu, detect_ms, detect_cpu;
  std::vector<double> all_errors;  // every detected face's largest-box fit, rejected or not
  int misses = 0, rejected = 0, tilted_found = 0;
  std::vector<StageSteps> stage_steps;
  auto faces = ft::list_annotated_faces(args.get("--data"));
  for (const auto& face : faces) {
    cv::Mat gray = cv::imread(face.image_path, cv::IMREAD_GRAYSCALE);
    if (gray.empty()) throw ft::Error(ft::Status::kIo, ft::format("%s: unreadable image", face.image_path.c_str()));
    ft::Shape truth = ft::read_pts(face.pts_path);
    cv::Mat vga = vga_frame(gray);
    Timer t_detect;
    detector.detect(vga);
    t_detect.stop_into(detect_ms, detect_cpu);
    if (detector.has_profile()) {
      Timer t_profile;
      detector.detect_profile(vga);
      t_profile.stop_into(profile_ms, profile_cpu);
    }
    if (cnn) {
      Timer t_cnn;
      cnn->detect(vga);
      t_cnn.stop_into(cnn_ms, cnn_cpu);
    }
    if (profile_regressor) {
      // The colour frame is made before the timer starts (the tracker converts a frame in
      // memory, a fraction of a millisecond; decoding the file again would dwarf that).
      const cv::Mat vga_colour = cnn_colour != 0 ? vga_frame(cv::imread(face.image_path, cv::IMREAD_COLOR)) : cv::Mat();
      const auto colour = [&vga_colour]() { return vga_colour; };
      const ft::ViewRegressors views{&regressor, profile_regressor.get()};
      Timer t_search;
      const ft::DetectionSearch search =
          cnn_colour == 1 ? ft::detect_cnn_and_fit(*cnn, views, vga, min_confidence, mode, &vga_colour)
                          : ft::detect_cnn_gray_then_colour(*cnn, views, vga, colour, min_confidence, mode);
      if (search.fit.accepted || search.boxes.empty()) t_search.stop_into(search_ms, search_cpu);
      else t_search.stop_into(refused_ms, refused_cpu);
      if (mode.cnn_frame_roll_rad != 0.0f) {
        Timer t_turned;
        ft::detect_cnn_frame_turned_by_and_fit(*cnn, views, vga, min_confidence, mode, mode.cnn_frame_roll_rad);
        t_turned.stop_into(turned_ms, turned_cpu);
      }
    }
    // Detection mode as the tracker runs it (boxes largest first, the first accepted fit;
    // tilted searches if no upright box is accepted), timed for the accepted box's fit alone.
    ft::cli::StillDetection found = ft::cli::detect_still(detector, regressor, gray, tilted, min_confidence, mode);
    if (found.boxes == 0) {
      ++misses;
      continue;
    }
    all_errors.push_back(ft::nme(found.fit.first->shape, truth));
    if (!found.fit.accepted) {
      ++rejected;
      continue;
    }
    ft::FitResult fit = *found.fit.accepted;
    if (found.accepted_box.roll_rad != 0.0f) ++tilted_found;
    errors.push_back(ft::nme(fit.shape, truth));
    confidence.push_back(fit.confidence);
    // Times of the pieces, each the median of `repeat` runs: one cascade from the
    // accepted box; detection mode's fit of that box (its lead stages and the
    // cascade after them); the mirrored view on top of that; one cascade from the
    // previous shape.
    ft::Shape start = ft::shape_in_face_box(model->box_shape, found.accepted_box);
    time_median(repeat, fit_ms, fit_cpu, [&] { regressor.fit(gray, start); });
    time_median(repeat, lead_ms, lead_cpu, [&] { regressor.fit_restarted(gray, start, mode.lead_stages, mode.model_lead); });
    if (mirror) {
      const ft::FitResult one = regressor.fit_restarted(gray, start, mode.lead_stages, mode.model_lead);
      time_median(repeat, mirror_ms, mirror_cpu, [&] { regressor.mirror_refine(gray, one, mode.mirror_stages); });
    }
    ft::Shape track_start = ft::aligned_reference(model->frame, fit.shape);
    time_median(repeat, track_ms, track_cpu, [&] { regressor.fit(gray, track_start); });
    time_stages(*model, gray, start, repeat, stage_steps);
  }
  std::vector<double> sorted = errors;
  std::sort(sorted.begin(), sorted.end());
  long fails = std::count_if(errors.begin(), errors.end(), [](double e) { return e > 0.08; }) + misses + rejected;
  std::printf("# facetrack");
  for (int i = 0; i < argc; ++i) std::printf(" %s", argv[i]);
  std::printf("\n# model: %s, trained %s\n", model->meta("command").c_str(), model->meta("date").c_str());
  std::printf("faces                        %zu (%d without a detection, %d fits rejected by confidence < %.2f)\n",
              faces.size(), misses, rejected, min_confidence);
  if (tilted)
    std::printf("found tilted                 %d (accepted only in the image turned by 15 degrees)\n", tilted_found);
  std::printf("mean NME                     %.2f%%  (accepted fits)\n", 100 * mean(errors));
  std::printf("mean NME, rejected kept      %.2f%%  (largest box's fit on every detected face)\n", 100 * mean(all_errors));
  std::printf("median NME                   %.2f%%\n", 100 * median(errors));
  std::printf("failure rate @0.08           %.2f%% (misses and rejections count as failures)\n",
              100.0 * static_cast<double>(fails) / static_cast<double>(faces.size()));
  std::printf("mean confidence              %.3f\n", mean(confidence));
  std::printf("# times: median over faces, CPU time of the one thread (wall time in brackets)\n");
  std::printf("regression ms/face           %.3f  (%.3f)  one cascade (%zu stages) from the detector box\n",
              median(fit_cpu), median(fit_ms), model->stages.size());
  const int lead = std::min<int>(mode.lead_stages, static_cast<int>(model->stages.size()));
  const std::string placed_by =
      lead == 0 ? std::string("no lead")
      : mode.model_lead && model->lead
          ? ft::format("the model's detection lead (%d points)", model->lead->point_count())
          : ft::format("%d lead stage%s", lead, lead == 1 ? "" : "s");
  std::printf("detection-mode ms/face       %.3f  (%.3f)  %s, then the cascade (--lead-stages %d --model-lead %d)\n",
              median(lead_cpu), median(lead_ms), placed_by.c_str(), mode.lead_stages, mode.model_lead ? 1 : 0);
  if (mirror)
    std::printf("mirrored view ms/face        %.3f  (%.3f)  added in detection mode (--mirror 1)\n", median(mirror_cpu),
                median(mirror_ms));
  std::printf("tracking-mode ms/face        %.3f  (%.3f)  from the previous shape\n", median(track_cpu),
              median(track_ms));
  std::printf("detection ms on 640x480      %.2f  (%.2f)  min face %d px, %s\n", median(detect_cpu),
              median(detect_ms), detector.options().min_face_px, detector.cascade_file_name().c_str());
  std::printf("detection ms on 640x480 mean %.2f  (%.2f)\n", mean(detect_cpu), mean(detect_ms));
  if (!profile_ms.empty())
    std::printf("profile search ms on 640x480 %.2f  (%.2f)  both sides, mean %.2f, min face %d px, step %.2f, %s\n",
                median(profile_cpu), median(profile_ms), mean(profile_cpu),
                std::max(detector_options.min_face_px, detector_options.profile_min_face_px),
                detector_options.profile_step, detector_options.profile_cascade_path.c_str());
  if (!cnn_ms.empty())
    std::printf("CNN detector ms on 640x480   %.2f  (%.2f)  mean %.2f, %dx%d input, %s\n", median(cnn_cpu), median(cnn_ms),
                mean(cnn_cpu), ft::CnnFaceDetector::kInputSize, ft::CnnFaceDetector::kInputSize,
                ft::kDefaultCnnDetectorModel);
  if (!search_ms.empty() || !refused_ms.empty()) {
    std::vector<double> all_cpu = search_cpu, all_ms = search_ms;
    all_cpu.insert(all_cpu.end(), refused_cpu.begin(), refused_cpu.end());
    all_ms.insert(all_ms.end(), refused_ms.begin(), refused_ms.end());
    std::printf("CNN search + fits ms 640x480 %.2f  (%.2f)  mean %.2f; the %zu frames whose boxes are all refused: "
                "median %.2f, max %.2f (--cnn-roll %.0f)\n",
                median(all_cpu), median(all_ms), mean(all_cpu), refused_cpu.size(),
                refused_cpu.empty() ? 0.0 : median(refused_cpu),
                refused_cpu.empty() ? 0.0 : *std::max_element(refused_cpu.begin(), refused_cpu.end()),
                mode.cnn_roll_rad * 180.0 / M_PI);
  }
  if (!turned_ms.empty())
    std::printf("turned-frame entry ms 640x480 %.2f  (%.2f)  mean %.2f, max %.2f (the frame turned by %.0f degrees, "
                "the CNN on it, its boxes' fits)\n",
                median(turned_cpu), median(turned_ms), mean(turned_cpu),
                *std::max_element(turned_cpu.begin(), turned_cpu.end()), mode.cnn_frame_roll_rad * 180.0 / M_PI);
  print_stage_steps(*model, stage_steps);
  return 0;
}

}  // namespace

FT_REGISTER_COMMAND("bench-landmarks", "landmark accuracy (NME) and speed on an annotated directory", run_bench);

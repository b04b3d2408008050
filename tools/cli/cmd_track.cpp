// `facetrack track SOURCE`: runs the tracker on a webcam or a video file, prints
// progress and a timing summary, and writes STATES.csv rows and an overlay video.
#include <algorithm>
#include <csignal>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>
#include <opencv2/videoio.hpp>

#include "cli/capi_check.h"
#include "capi/handle.h"
#include "cli/command.h"
#include "cli/frame_source.h"
#include "cli/overlay.h"
#include "cli/state_csv.h"
#include "common/clock.h"
#include "common/error.h"
#include "facetrack.h"

namespace {

using ft::cli::check_call;

constexpr const char* kUsage =
    "usage: facetrack track SOURCE [--csv out.csv] [--overlay out.mp4] [--max-frames N] [--focal F]\n"
    "                              [--width W --height H --fps R --format any|yuyv|mjpeg] [--threads N]\n"
    "                              [--landmark-model M] [--face-model M] [--detector XML] [--views 1|2] [--quiet]\n"
    "                              [--send URL]... [--send-rate HZ] [--blendshapes out.csv]\n"
    "  SOURCE: /dev/videoN (or N) for a webcam, or a video file / image pattern (img_%04d.png).\n"
    "  --csv      one row per frame, the columns of `facetrack fit`'s STATES.csv ('-' = stdout)\n"
    "  --overlay  video with landmarks, mesh, pose axes and AU bars (.mp4 or .avi)\n"
    "  --focal    focal length in pixels (default: the image width)\n"
    "  --threads  OpenCV worker threads (1 = single core, as the benchmarks run)\n"
    "  --views    landmark fits per tracked frame (ft_config.landmark_views): 1 (default), or 2 to add\n"
    "             the mirrored view (about twice the landmark time, lower error, eyelids read better)\n"
    "  --send     stream every frame to another app (repeatable): vmc://HOST[:PORT] (VSeeFace, VNyan,\n"
    "             Warudo, EVMC4U...), opentrack://HOST[:PORT], osf://HOST[:PORT] (OpenSeeFace's packet)\n"
    "  --send-rate  at most this many frames per second per sender (default 60; 0 = every frame)\n"
    "  --blendshapes  one row per frame: frame, valid, then the 52 ARKit coefficients\n"
    "  Camera mode options pick the nearest mode the camera offers; the chosen one is printed.\n"
    "  Ctrl-C stops a webcam session and still finalises the CSV and the overlay video.\n";

// Ctrl-C ends a webcam session cleanly: the loop stops and the overlay video
// and CSV are finalised (an mp4 cut off mid-write does not play).
volatile std::sig_atomic_t g_interrupted = 0;
void on_interrupt(int) { g_interrupted = 1; }

struct Totals {
  uint64_t frames = 0, tracked = 0, detections = 0, no_model = 0, posed = 0;
  double convert_ms = 0, detect_ms = 0, landmarks_ms = 0, kernel_ms = 0, total_ms = 0;
  double latency_us = 0, max_latency_us = 0;

  void add(const ft_state& s, const ft_stats& st) {
    ++frames;
    if (s.tracking == FT_TRACKING_TRACKING) ++tracked;
    if (s.detected) ++detections;
    if (s.tracking == FT_TRACKING_NONE) ++no_model;
    if (s.tracking == FT_TRACKING_TRACKING && s.translation_mm[2] > 0.0f) ++posed;
    convert_ms += st.convert_ms;
    detect_ms += st.detect_ms;
    landmarks_ms += st.landmarks_ms;
    kernel_ms += st.kernel_ms;
    total_ms += st.total_ms;
    latency_us += static_cast<double>(s.latency_us);
    max_latency_us = std::max(max_latency_us, static_cast<double>(s.latency_us));
  }
};

int32_t parse_format(const std::string& f) {
  if (f == "any") return FT_CAMERA_FORMAT_ANY;
  if (f == "yuyv") return FT_CAMERA_FORMAT_YUYV;
  if (f == "mjpeg") return FT_CAMERA_FORMAT_MJPEG;
  throw ft::cli::UsageError("--format must be any, yuyv or mjpeg");
}


struct TrackerHandle {
  ft_tracker* t = nullptr;
  ~TrackerHandle() { ft_destroy(t); }
};

cv::VideoWriter open_overlay(const std::string& path, double fps, cv::Size size) {
  bool avi = path.size() > 4 && path.compare(path.size() - 4, 4, ".avi") == 0;
  int fourcc = avi ? cv::VideoWriter::fourcc('M', 'J', 'P', 'G') : cv::VideoWriter::fourcc('m', 'p', '4', 'v');
  cv::VideoWriter w(path, fourcc, fps > 0 ? fps : 25.0, size);
  if (!w.isOpened()) throw ft::Error(ft::Status::kIo, "cannot write the overlay video '" + path + "' (try .avi)");
  return w;
}

void print_progress(const ft::cli::InputFrame& in, int64_t count, const ft_state& s, const ft_stats& st,
                    double fps) {
  char total[32] = "";
  if (count > 0) std::snprintf(total, sizeof(total), "/%lld", static_cast<long long>(count));
  std::fprintf(stderr, "\rframe %llu%s  %5.1f fps  %-9s  latency %6.1f ms  det %5.1f lm %5.1f kf %5.1f ms ",
               static_cast<unsigned long long>(in.index + 1), total, fps,
               s.tracking == FT_TRACKING_TRACKING ? "tracking" : s.tracking == FT_TRACKING_SEARCHING ? "searching" : "no-model",
               static_cast<double>(s.latency_us) / 1000.0, st.detect_ms, st.landmarks_ms, st.kernel_ms);
}

void print_summary(const Totals& t, double wall_s) {
  if (t.frames == 0) {
    std::printf("no frames read\n");
    return;
  }
  double n = static_cast<double>(t.frames);
  std::printf("frames %llu  wall %.2f s  %.1f fps (decode + track + output)  tracker %.1f fps\n",
              static_cast<unsigned long long>(t.frames), wall_s, n / wall_s,
              t.total_ms > 0 ? 1000.0 * n / t.total_ms : 0.0);
  std::printf("tracked %.1f%% of frames  detector runs %llu (%.2f per 100 frames)\n", 100.0 * static_cast<double>(t.tracked) / n,
              static_cast<unsigned long long>(t.detections), 100.0 * static_cast<double>(t.detections) / n);
  std::printf("per frame, mean ms: convert %.3f  detect %.3f  landmarks %.3f  kernel %.3f  total %.3f\n",
              t.convert_ms / n, t.detect_ms / n, t.landmarks_ms / n, t.kernel_ms / n, t.total_ms / n);
  std::printf("latency (capture to state published): mean %.2f ms  max %.2f ms\n", t.latency_us / n / 1000.0,
              t.max_latency_us / 1000.0);
  if (t.no_model == t.frames)
    std::printf("note: no frame produced face-model output (tracking = none): this build's tracker lacks the "
                "landmark and/or 3D kernel stage, so the overlay shows frames and timing only\n");
  else if (t.tracked > 0 && t.posed == 0)
    std::printf("note: landmarks were tracked but no frame got a 3D pose: this build's tracker does not run the "
                "3D kernel on frames, so pose, AUs and measures stay empty\n");
}

// --send URL...: one sender each; a bad URL or an unknown host stops here with its message.
std::vector<int32_t> add_senders(ft_tracker* t, const ft::cli::Args& args) {
  std::vector<int32_t> ids;
  const double rate = args.get_double("--send-rate", 60.0);
  for (const std::string& url : args.get_all("--send")) {
    ft_sender_config sc;
    ft_sender_config_init(&sc);
    sc.url = url.c_str();
    sc.max_rate_hz = static_cast<float>(rate);
    int32_t id = 0;
    check_call(ft_sender_add(t, &sc, &id), t, ("--send " + url).c_str());
    ft_sender_info info;
    info.struct_size = sizeof(info);
    check_call(ft_sender_get_info(t, id, &info), t, "reading a sender");
    std::printf("sending: %s -> %s\n", url.c_str(), info.address);
    ids.push_back(id);
  }
  return ids;
}

void print_senders(ft_tracker* t, const std::vector<int32_t>& ids) {
  if (ids.empty()) return;
  // The last frame may still wait for the sender thread: let it go out first,
  // so the counters account for every frame.
  if (t->senders) t->senders->wait_idle();
  ft_stats st;
  st.struct_size = sizeof(st);
  if (ft_get_stats(t, &st) == FT_OK)
    std::printf("senders: %llu frames replaced by a newer one before the sender thread took them\n",
                static_cast<unsigned long long>(st.sender_frames_replaced));
  for (int32_t id : ids) {
    ft_sender_info i;
    i.struct_size = sizeof(i);
    if (ft_sender_get_info(t, id, &i) != FT_OK) continue;
    std::printf("sent to %s: %llu frames, %llu datagrams, %llu bytes, %llu skipped (rate limit / no face), "
                "%llu send errors%s%s\n",
                i.address, static_cast<unsigned long long>(i.frames_sent),
                static_cast<unsigned long long>(i.packets_sent), static_cast<unsigned long long>(i.bytes_sent),
                static_cast<unsigned long long>(i.frames_skipped), static_cast<unsigned long long>(i.send_errors),
                i.error_message[0] ? ": last " : "", i.error_message);
  }
}

// --blendshapes out.csv: frame, valid, the 52 coefficients by Apple's names.
class BlendshapeCsv {
 public:
  explicit BlendshapeCsv(const std::string& path) : path_(path), file_(std::fopen(path.c_str(), "w")) {
    if (file_ == nullptr) throw ft::Error(ft::Status::kIo, "cannot open '" + path + "' for writing");
    std::fprintf(file_, "frame,valid");
    for (int i = 0; i < FT_BLENDSHAPE_COUNT; ++i) std::fprintf(file_, ",%s", ft_blendshape_name(i));
    std::fprintf(file_, "\n");
  }
  ~BlendshapeCsv() { std::fclose(file_); }
  void write(ft_tracker* t) {
    ft_blendshapes b;
    b.struct_size = sizeof(b);
    check_call(ft_get_blendshapes(t, &b), t, "reading the blendshapes");
    int ok = std::fprintf(file_, "%llu,%d", static_cast<unsigned long long>(b.frame_index), b.valid);
    for (float v : b.values) ok |= std::fprintf(file_, ",%.4f", static_cast<double>(v));
    ok |= std::fprintf(file_, "\n");
    if (ok < 0) throw ft::Error(ft::Status::kIo, "cannot write to '" + path_ + "'");
  }

 private:
  std::string path_;
  std::FILE* file_;
};

int run_track(int argc, char** argv) {
  ft::cli::Args args(argc, argv,
                     {"--csv", "--overlay", "--max-frames", "--focal", "--width", "--height", "--fps", "--format",
                      "--threads", "--landmark-model", "--face-model", "--detector", "--views", "--send",
                      "--send-rate", "--blendshapes"},
                     {"--quiet"});
  if (args.has("--help") || args.has("-h")) {
    std::printf("%s", kUsage);
    return 0;
  }
  if (args.positional().size() != 1) throw ft::cli::UsageError(std::string("one SOURCE is required\n") + kUsage);
  const long max_frames = args.get_int("--max-frames", -1);
  const double focal = args.get_double("--focal", 0.0);
  if (focal < 0.0) throw ft::cli::UsageError("--focal must be positive");
  if (args.has("--threads")) cv::setNumThreads(static_cast<int>(args.get_int("--threads", 1)));
  const bool quiet = args.has("--quiet");

  ft::cli::InputOptions io;
  io.width = static_cast<int>(args.get_int("--width", io.width));
  io.height = static_cast<int>(args.get_int("--height", io.height));
  io.fps = static_cast<int>(args.get_int("--fps", io.fps));
  io.format = parse_format(args.get("--format", "any"));
  auto input = ft::cli::FrameInput::open(args.positional()[0], io);
  std::printf("input: %s\n", input->description().c_str());
  for (const auto& note : input->notes()) std::printf("camera: %s\n", note.c_str());

  ft_config config;
  ft_config_init(&config);
  config.focal_length_px = static_cast<float>(focal);
  config.landmark_views = static_cast<int32_t>(args.get_int("--views", 1));
  std::string landmark_model = args.get("--landmark-model"), face_model = args.get("--face-model"),
              detector = args.get("--detector");
  if (!landmark_model.empty()) config.landmark_model_path = landmark_model.c_str();
  if (!face_model.empty()) config.face_model_path = face_model.c_str();
  if (!detector.empty()) config.detector_path = detector.c_str();
  TrackerHandle tracker;
  check_call(ft_create(&config, &tracker.t), nullptr, "creating the tracker");

  std::vector<int32_t> senders = add_senders(tracker.t, args);
  std::unique_ptr<BlendshapeCsv> blendshape_csv;
  if (args.has("--blendshapes")) blendshape_csv = std::make_unique<BlendshapeCsv>(args.get("--blendshapes"));

  std::unique_ptr<ft::cli::StateCsvWriter> csv;
  if (args.has("--csv")) csv = std::make_unique<ft::cli::StateCsvWriter>(args.get("--csv"));
  cv::VideoWriter overlay;
  const std::string overlay_path = args.get("--overlay");

  Totals totals;
  ft::cli::InputFrame in;
  ft::cli::OverlayMesh mesh;
  auto start = std::chrono::steady_clock::now();
  g_interrupted = 0;
  auto previous_handler = std::signal(SIGINT, on_interrupt);
  while (!g_interrupted && (max_frames < 0 || static_cast<long>(totals.frames) < max_frames) && input->next(in)) {
    if (in.after_outage) check_call(ft_reset(tracker.t), tracker.t, "resetting the tracker after the camera came back");
    check_call(ft_push_frame(tracker.t, &in.frame), tracker.t, "processing a frame");
    ft_state s;
    s.struct_size = sizeof(s);
    ft_stats st;
    st.struct_size = sizeof(st);
    check_call(ft_get_state(tracker.t, &s), tracker.t, "reading the state");
    check_call(ft_get_stats(tracker.t, &st), tracker.t, "reading the stats");
    // Capture to state, measured here: the tracker's own figure is against the
    // frame's timestamp, which for a file is its time in the video.
    s.latency_us = ft::steady_clock_us() - in.capture_us;
    totals.add(s, st);
    if (csv) csv->write(s);
    if (blendshape_csv) blendshape_csv->write(tracker.t);
    if (!overlay_path.empty()) {
      if (!overlay.isOpened()) overlay = open_overlay(overlay_path, input->fps(), in.bgr.size());
      // The CLI pushes synchronously, so reading the tracker's mesh between frames is safe.
      bool have_mesh = tracker.t->impl->projected_mesh(mesh.vertices, mesh.triangles);
      draw_overlay(in.bgr, s, st, ft::cli::intrinsics_for(config, in.bgr.size()), have_mesh ? &mesh : nullptr);
      overlay.write(in.bgr);
    }
    double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!quiet && (in.index % 10 == 0)) print_progress(in, input->frame_count(), s, st, static_cast<double>(totals.frames) / wall);
  }
  std::signal(SIGINT, previous_handler);
  double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!quiet) std::fprintf(stderr, "\n");
  if (csv) csv->flush();
  overlay.release();
  print_summary(totals, wall_s);
  print_senders(tracker.t, senders);
  if (blendshape_csv) std::printf("blendshapes: %s\n", args.get("--blendshapes").c_str());
  if (csv) std::printf("states: %s\n", args.get("--csv").c_str());
  if (!overlay_path.empty()) std::printf("overlay: %s\n", overlay_path.c_str());
  return 0;
}

FT_REGISTER_COMMAND("track", "track a face in a webcam stream or video file (CSV, overlay video)", run_track);

}  // namespace

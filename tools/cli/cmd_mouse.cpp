// `facetrack mouse SOURCE --sink ...`: a head mouse on a webcam or a video.
// The pointer follows the head, the face clicks (see docs/mouse.md). With
// --sink print each frame becomes one line `frame dx dy buttons` on stdout, so
// behaviour on a recorded video can be checked and plotted.
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>

#include "capi/status_map.h"
#include "cli/command.h"
#include "cli/frame_source.h"
#include "cli/state_csv.h"
#include "cli/state_csv_reader.h"
#include "common/clock.h"
#include "common/error.h"
#include "facetrack.h"
#include "capi/mouse_map.h"
#include "mouse/mouse_config.h"

namespace {

// Ctrl-C ends the loop so the mouse is destroyed properly: a drag's held
// button is released on the sink rather than left down on a HID bridge.
volatile std::sig_atomic_t g_stop = 0;
void request_stop(int) { g_stop = 1; }

constexpr const char* kUsage =
    "usage: facetrack mouse SOURCE --sink uinput|hid:VID:PID|hid:/dev/hidrawN|print\n"
    "         [--mode relative|absolute] [--click GESTURE=ACTION[,GESTURE=ACTION...]] [--dwell-ms MS]\n"
    "         [--dead-zone DEG] [--range DEG] [--exponent E] [--max-speed PX_PER_S] [--smoothing 0..1]\n"
    "         [--span YAW_DEG,PITCH_DEG] [--screen WxH] [--auto-recenter SECONDS] [--min-confidence C]\n"
    "         [--pose] [--csv STATES.csv] [--max-frames N] [--focal F] [--fps R]\n"
    "         [--landmark-model M] [--face-model M] [--detector XML] [--views 1|2]\n"
    "  SOURCE   /dev/videoN (or N) for a webcam, a video file (replayed at its own frame times), or a\n"
    "           STATES.csv of `facetrack fit/track` (replayed states; --fps R spaces rows without times)\n"
    "  --sink   uinput: a virtual pointer moves this machine's cursor (needs /dev/uinput, docs/mouse.md)\n"
    "           hid:VID:PID or hid:PATH: boot-protocol reports to a HID bridge\n"
    "           print: one line per frame on stdout: frame dx dy buttons\n"
    "  --pose   with print: append yaw pitch tracking gesture to each line\n"
    "  --views  landmark fits per tracked frame: 1 (default), or 2 to add the mirrored view, which\n"
    "           reads shut eyes more reliably for eye clicks at about 0.25 ms more per frame\n"
    "  --click  GESTURE: blink, wink-left, wink-right, mouth, dwell\n"
    "           ACTION:  none, left, right, double, drag, pause, recenter\n"
    "           default: blink=left,wink-left=left,wink-right=right,mouth=pause,dwell=none\n";

int32_t parse_action(const std::string& name) {
  for (int32_t a = FT_ACTION_NONE; a <= FT_ACTION_RECENTER; ++a)
    if (name == ft::mouse_action_name(ft::core_mouse_action(a))) return a;
  throw ft::cli::UsageError("--click: unknown action '" + name + "' (none, left, right, double, drag, pause, recenter)");
}

void parse_clicks(const std::string& list, ft_mouse_config& c) {
  std::stringstream items(list);
  std::string item;
  while (std::getline(items, item, ',')) {
    size_t eq = item.find('=');
    if (eq == std::string::npos) throw ft::cli::UsageError("--click: '" + item + "' is not GESTURE=ACTION");
    std::string gesture = item.substr(0, eq);
    int32_t action = parse_action(item.substr(eq + 1));
    if (gesture == "blink") c.long_blink_action = action;
    else if (gesture == "wink-left") c.wink_left_action = action;
    else if (gesture == "wink-right") c.wink_right_action = action;
    else if (gesture == "mouth") c.mouth_open_action = action;
    else if (gesture == "dwell") c.dwell_action = action;
    else throw ft::cli::UsageError("--click: unknown gesture '" + gesture + "' (blink, wink-left, wink-right, mouth, dwell)");
  }
}

uint16_t parse_hex_id(const std::string& text, const char* what) {
  char* end = nullptr;
  unsigned long v = std::strtoul(text.c_str(), &end, 16);
  if (text.empty() || *end != '\0' || v == 0 || v > 0xffff)
    throw ft::cli::UsageError(std::string("--sink hid: ") + what + " '" + text + "' is not a hex id 1..ffff");
  return static_cast<uint16_t>(v);
}

// Returns true for the print sink; fills the HID fields (hid_path points into `spec`).
bool parse_sink(const std::string& spec, ft_mouse_config& c) {
  if (spec == "print") return true;
  if (spec == "uinput") {
    c.sink = FT_MOUSE_SINK_UINPUT;
    return false;
  }
  if (spec.rfind("hid:", 0) == 0) {
    c.sink = FT_MOUSE_SINK_HID;
    const std::string rest = spec.substr(4);
    if (rest.find('/') != std::string::npos) {
      c.hid_path = spec.c_str() + 4;
      return false;
    }
    size_t colon = rest.find(':');
    if (colon == std::string::npos) throw ft::cli::UsageError("--sink hid: expected hid:VID:PID or hid:/dev/hidrawN");
    c.hid_vendor_id = parse_hex_id(rest.substr(0, colon), "vendor id");
    c.hid_product_id = parse_hex_id(rest.substr(colon + 1), "product id");
    return false;
  }
  throw ft::cli::UsageError("--sink must be uinput, hid:VID:PID, hid:PATH or print");
}

void parse_pair(const std::string& text, char sep, double& a, double& b, const char* flag) {
  size_t at = text.find(sep);
  char* end = nullptr;
  if (at != std::string::npos) {
    a = std::strtod(text.substr(0, at).c_str(), &end);
    if (*end == '\0') {
      b = std::strtod(text.substr(at + 1).c_str(), &end);
      if (*end == '\0') return;
    }
  }
  throw ft::cli::UsageError(std::string(flag) + ": '" + text + "' is not two numbers separated by '" + sep + "'");
}

// sink_spec must outlive the config: hid_path points into it.
ft_mouse_config mouse_config_from(const ft::cli::Args& args, const std::string& sink_spec, bool& print) {
  ft_mouse_config c;
  ft_mouse_config_init(&c);
  if (!args.has("--sink")) throw ft::cli::UsageError(std::string("--sink is required\n") + kUsage);
  print = parse_sink(sink_spec, c);
  const std::string mode = args.get("--mode", "relative");
  if (mode != "relative" && mode != "absolute") throw ft::cli::UsageError("--mode must be relative or absolute");
  c.mode = mode == "absolute" ? FT_MOUSE_ABSOLUTE : FT_MOUSE_RELATIVE;
  if (args.has("--click")) parse_clicks(args.get("--click"), c);
  c.dwell_ms = static_cast<int32_t>(args.get_int("--dwell-ms", c.dwell_ms));
  c.dead_zone_deg = static_cast<float>(args.get_double("--dead-zone", c.dead_zone_deg));
  c.range_deg = static_cast<float>(args.get_double("--range", c.range_deg));
  c.exponent = static_cast<float>(args.get_double("--exponent", c.exponent));
  c.max_speed_px_s = static_cast<float>(args.get_double("--max-speed", c.max_speed_px_s));
  c.smoothing = static_cast<float>(args.get_double("--smoothing", c.smoothing));
  c.auto_recenter_s = static_cast<float>(args.get_double("--auto-recenter", c.auto_recenter_s));
  c.min_confidence = static_cast<float>(args.get_double("--min-confidence", c.min_confidence));
  if (args.has("--span")) {
    double yaw = 0, pitch = 0;
    parse_pair(args.get("--span"), ',', yaw, pitch, "--span");
    c.absolute_span_deg[0] = static_cast<float>(yaw);
    c.absolute_span_deg[1] = static_cast<float>(pitch);
  }
  if (args.has("--screen")) {
    double w = 0, h = 0;
    parse_pair(args.get("--screen"), 'x', w, h, "--screen");
    c.screen_width = static_cast<int32_t>(w);
    c.screen_height = static_cast<int32_t>(h);
  }
  return c;
}

// The message is read only after the call: as an argument beside the call it
// could be read first (unspecified order) and name the previous failure.
template <typename Call, typename Message>
void check(Call call, const char* what, Message message) {
  ft_status s = call();
  if (s != FT_OK) throw ft::Error(ft::core_status(s), std::string(what) + ": " + message());
}

void print_line(const ft_state& s, const ft_mouse_event& e, bool pose) {
  std::printf("%llu %d %d %u", static_cast<unsigned long long>(s.frame_index), e.dx, e.dy, e.buttons | e.clicks);
  if (pose)
    std::printf(" %.3f %.3f %d %s", static_cast<double>(s.rotation_deg[0]), static_cast<double>(s.rotation_deg[1]),
                s.tracking, ft::mouse_action_name(ft::core_mouse_action(e.gesture)));
  std::printf("\n");
}

bool is_states_file(const std::string& source) {
  return source.size() > 4 && source.compare(source.size() - 4, 4, ".csv") == 0;
}

// Where the states come from: a webcam or video through a tracker, or the rows
// of a STATES.csv (replayed states: the mouse needs no image).
class StateInput {
 public:
  virtual ~StateInput() { ft_destroy(tracker_); }
  virtual bool next(ft_state& s) = 0;
  ft_tracker* tracker() const { return tracker_; }

 protected:
  ft_tracker* tracker_ = nullptr;
};

class TrackedInput : public StateInput {
 public:
  TrackedInput(const std::string& source, const ft::cli::Args& args)
      : input_(ft::cli::FrameInput::open(source)) {
    std::fprintf(stderr, "input: %s\n", input_->description().c_str());
    ft_config config;
    ft_config_init(&config);
    config.focal_length_px = static_cast<float>(args.get_double("--focal", 0.0));
    config.landmark_views = static_cast<int32_t>(args.get_int("--views", 1));
    const std::string landmark_model = args.get("--landmark-model"), face_model = args.get("--face-model"),
                      detector = args.get("--detector");
    if (!landmark_model.empty()) config.landmark_model_path = landmark_model.c_str();
    if (!face_model.empty()) config.face_model_path = face_model.c_str();
    if (!detector.empty()) config.detector_path = detector.c_str();
    check([&] { return ft_create(&config, &tracker_); }, "creating the tracker", ft_last_error);
    if (args.has("--csv")) csv_ = std::make_unique<ft::cli::StateCsvWriter>(args.get("--csv"));
  }
  ~TrackedInput() override {
    if (csv_) csv_->flush();
  }
  bool next(ft_state& s) override {
    // A file's frames carry their own frame times (FrameInput), so the filter
    // and the mouse give the same result on every run.
    if (!input_->next(frame_)) return false;
    auto error = [&] { return ft_tracker_error(tracker_); };
    if (frame_.after_outage)
      check([&] { return ft_reset(tracker_); }, "resetting the tracker after the camera came back", error);
    check([&] { return ft_push_frame(tracker_, &frame_.frame); }, "processing a frame", error);
    s.struct_size = sizeof(s);
    check([&] { return ft_get_state(tracker_, &s); }, "reading the state", error);
    // The tracker's latency is against the frame's timestamp, a video time for files.
    s.latency_us = ft::steady_clock_us() - frame_.capture_us;
    if (csv_) csv_->write(s);
    return true;
  }

 private:
  std::unique_ptr<ft::cli::FrameInput> input_;
  std::unique_ptr<ft::cli::StateCsvWriter> csv_;
  ft::cli::InputFrame frame_;
};

class ReplayInput : public StateInput {
 public:
  ReplayInput(const std::string& path, double fps) : reader_(path), frame_us_(1e6 / fps) {
    std::fprintf(stderr, "input: states %s (replayed)\n", path.c_str());
  }
  bool next(ft_state& s) override {
    if (!reader_.next(s)) return false;
    // Rows without capture times are spaced at the nominal frame rate.
    if (s.timestamp_us == 0) s.timestamp_us = std::llround(static_cast<double>(s.frame_index) * frame_us_);
    return true;
  }

 private:
  ft::cli::StateCsvReader reader_;
  double frame_us_;
};

std::unique_ptr<StateInput> open_input(const std::string& source, const ft::cli::Args& args) {
  if (!is_states_file(source)) return std::make_unique<TrackedInput>(source, args);
  double fps = args.get_double("--fps", 25.0);
  if (!(fps > 0)) throw ft::cli::UsageError("--fps must be positive");
  return std::make_unique<ReplayInput>(source, fps);
}

int run_mouse(int argc, char** argv) {
  ft::cli::Args args(argc, argv,
                     {"--sink", "--mode", "--click", "--dwell-ms", "--dead-zone", "--range", "--exponent",
                      "--max-speed", "--smoothing", "--span", "--screen", "--auto-recenter", "--min-confidence",
                      "--csv", "--max-frames", "--focal", "--fps", "--landmark-model", "--face-model", "--detector",
                      "--views"},
                     {"--pose"});
  if (args.has("--help") || args.has("-h")) {
    std::printf("%s", kUsage);
    return 0;
  }
  if (args.positional().size() != 1) throw ft::cli::UsageError(std::string("one SOURCE is required\n") + kUsage);
  bool print = false;
  const std::string sink_spec = args.get("--sink");  // outlives the config's hid_path
  ft_mouse_config mouse_config = mouse_config_from(args, sink_spec, print);
  const bool pose = args.has("--pose");
  const long max_frames = args.get_int("--max-frames", -1);

  std::unique_ptr<StateInput> input = open_input(args.positional()[0], args);
  ft_mouse* mouse = nullptr;
  check([&] { return ft_mouse_create(input->tracker(), &mouse_config, &mouse); }, "opening the mouse output",
        ft_last_error);
  // Destroyed before the input's tracker: a held drag button is released first.
  std::unique_ptr<ft_mouse, void (*)(ft_mouse*)> owned(mouse, ft_mouse_destroy);

  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  if (print) std::setvbuf(stdout, nullptr, _IOLBF, 0);  // live: each frame's line as it happens
  long frames = 0;
  ft_state s;
  while (!g_stop && (max_frames < 0 || frames < max_frames) && input->next(s)) {
    ft_mouse_event e;
    e.struct_size = sizeof(e);
    check([&] { return ft_mouse_update(mouse, &s, &e); }, "updating the mouse", [&] { return ft_mouse_error(mouse); });
    if (print) print_line(s, e, pose);
    ++frames;
  }
  std::fprintf(stderr, "frames: %ld\n", frames);
  return 0;
}

FT_REGISTER_COMMAND("mouse", "move the pointer with the head, click with the face (uinput, HID, print)", run_mouse);

}  // namespace

#include "cli/frame_source.h"

#include <sys/stat.h>
#include <time.h>

#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "capi/camera_map.h"
#include "capture/reconnecting_source.h"
#include "capture/v4l2_camera.h"
#include "common/clock.h"
#include "common/error.h"

namespace ft::cli {

namespace {

void set_view(InputFrame& out) { out.frame = frame_view(out.bgr, FT_PIXEL_BGR24, out.capture_us); }

// Sleeps ms milliseconds unless a signal handler runs meanwhile (Ctrl-C in
// `track` and `mouse`, whose handlers end the loop): then asks to stop waiting.
bool sleep_unless_signalled(int ms) {
  timespec left{ms / 1000, static_cast<long>(ms % 1000) * 1000000L};
  return ::nanosleep(&left, &left) == 0;
}

// A webcam that rides out an unplug: the reconnect is announced on stderr and
// the next frame comes from the re-opened device, on the same steady clock.
class CameraInput : public FrameInput {
 public:
  CameraInput(const std::string& path, const InputOptions& o) : path_(path), timeout_ms_(o.timeout_ms) {
    auto camera = std::make_unique<V4l2Camera>(options(path, o));
    camera_ = camera.get();
    source_ = std::make_unique<ReconnectingSource>(
        std::move(camera), ReconnectPolicy{kRetryMs, -1}, [this](const ReconnectNotice& n) { announce(n); },
        [this](int ms) {
          stopped_ = !sleep_unless_signalled(ms);
          return !stopped_;
        });
    source_->open();  // a camera missing at start is an error, not an outage
  }
  bool next(InputFrame& out) override {
    try {
      source_->grab(captured_, timeout_ms_);
    } catch (const Error&) {
      if (stopped_) return false;  // Ctrl-C while waiting for the camera: end of stream
      throw;
    }
    captured_.storage.copyTo(out.bgr);  // kColor decodes to BGR already
    if (start_us_ == 0) start_us_ = captured_.frame.timestamp_us;
    out.capture_us = captured_.frame.timestamp_us;
    out.media_time_s = static_cast<double>(out.capture_us - start_us_) * 1e-6;
    out.index = index_++;
    out.after_outage = source_->reconnects() != outages_seen_;
    outages_seen_ = source_->reconnects();
    set_view(out);
    return true;
  }
  double fps() const override { return camera_->mode().fps; }
  cv::Size size() const override { return {camera_->mode().width, camera_->mode().height}; }
  int64_t frame_count() const override { return -1; }
  std::string description() const override {
    auto m = camera_->mode();
    return format("camera %s (%s) %dx%d %s @ %.1f fps", path_.c_str(), camera_->name().c_str(), m.width, m.height,
                  fourcc_name(m.fourcc).c_str(), m.fps);
  }
  std::vector<std::string> notes() const override { return camera_->notes(); }

 private:
  static constexpr int kRetryMs = 1000;

  static V4l2Options options(const std::string& path, const InputOptions& o) {
    V4l2Options v;
    v.path = path;
    v.request = {o.width, o.height, static_cast<float>(o.fps), ft::core_camera_format(o.format)};
    v.target = DecodeTarget::kColor;
    return v;
  }
  // One line each way; the leading newline ends a `\r` progress line.
  void announce(const ReconnectNotice& n) const {
    if (n.event == ReconnectEvent::kLost)
      std::fprintf(stderr, "\ncamera %s lost: %s; reconnecting every %d s (Ctrl-C to stop)\n", path_.c_str(),
                   n.message.c_str(), kRetryMs / 1000);
    else
      std::fprintf(stderr, "camera %s is back (%s, %d attempt%s)\n", path_.c_str(), n.message.c_str(), n.attempts,
                   n.attempts == 1 ? "" : "s");
  }

  std::string path_;
  int timeout_ms_;
  V4l2Camera* camera_ = nullptr;  // owned by source_
  std::unique_ptr<ReconnectingSource> source_;
  bool stopped_ = false;
  CapturedFrame captured_;
  int64_t start_us_ = 0;
  uint64_t index_ = 0;
  int outages_seen_ = 0;
};

class VideoFileInput : public FrameInput {
 public:
  // Image sequences (and some containers) give no frame rate.
  static constexpr double kAssumedFps = 30.0;

  explicit VideoFileInput(const std::string& path) : path_(path) {
    bool pattern = path.find('%') != std::string::npos;
    struct stat st {};
    if (!pattern && ::stat(path.c_str(), &st) != 0)
      throw Error(ft::Status::kNotFound, format("input '%s' does not exist", path.c_str()));
    if (!capture_.open(path) || !capture_.isOpened())
      throw Error(ft::Status::kIo, format("OpenCV cannot decode '%s' as a video or image sequence", path.c_str()));
    fps_ = capture_.get(cv::CAP_PROP_FPS);
    if (!std::isfinite(fps_) || fps_ <= 0.0 || fps_ > 1000.0) fps_ = 0.0;
    count_ = static_cast<int64_t>(capture_.get(cv::CAP_PROP_FRAME_COUNT));
    if (count_ <= 0) count_ = -1;
    size_ = {static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_WIDTH)),
             static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_HEIGHT))};
  }
  bool next(InputFrame& out) override {
    if (!capture_.read(decoded_) || decoded_.empty()) return false;
    // The frame counts as captured once decoded: latency then covers the tracker only.
    out.capture_us = steady_clock_us();
    if (decoded_.channels() == 1) cv::cvtColor(decoded_, out.bgr, cv::COLOR_GRAY2BGR);
    else if (decoded_.channels() == 4) cv::cvtColor(decoded_, out.bgr, cv::COLOR_BGRA2BGR);
    else decoded_.copyTo(out.bgr);
    out.index = index_++;
    out.media_time_s = static_cast<double>(out.index) / (fps_ > 0.0 ? fps_ : kAssumedFps);
    set_view(out);
    // The filter steps by the time between frames: decoded at 2000 fps, a 30 fps
    // video would otherwise be filtered as 2000 fps footage, differently on each
    // run. (+1: 0 would mean "arrival time".)
    out.frame.timestamp_us = std::llround(out.media_time_s * 1e6) + 1;
    return true;
  }
  double fps() const override { return fps_; }
  cv::Size size() const override { return size_; }
  int64_t frame_count() const override { return count_; }
  std::string description() const override {
    return format("video %s %dx%d @ %.2f fps, %lld frames", path_.c_str(), size_.width, size_.height, fps_,
                  static_cast<long long>(count_));
  }

 private:
  std::string path_;
  cv::VideoCapture capture_;
  cv::Mat decoded_;
  double fps_ = 0.0;
  int64_t count_ = -1;
  cv::Size size_;
  uint64_t index_ = 0;
};

bool all_digits(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

}  // namespace

bool FrameInput::is_camera_source(const std::string& source) {
  return source.rfind("/dev/video", 0) == 0 || all_digits(source);
}

std::unique_ptr<FrameInput> FrameInput::open(const std::string& source, const InputOptions& options) {
  if (is_camera_source(source)) {
    std::string path = all_digits(source) ? "/dev/video" + source : source;
    return std::make_unique<CameraInput>(path, options);
  }
  return std::make_unique<VideoFileInput>(source);
}

}  // namespace ft::cli

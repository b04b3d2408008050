// facetrack_track: facetrack's own tracking loop on a video, timed the way the peer
// loops are, through the public C ABI only (as an application links it).
//
// Represents: a benchmark consumer of libfacetrack. It decodes every frame with OpenCV
// (decode is not timed), pushes it as BGR24 in FT_THREADING_SYNC mode, and after each
// frame reads ft_get_stats (per-stage times of that frame) and ft_get_state.
// Promises: one line on stdout, key=value pairs: frames, tracked (frames whose state is
// TRACKING), detections (detector runs), model_ms (median ft_stats.landmarks_ms, the
// library's own wall-clock figure), total_ms (median ft_stats.total_ms, wall), loop_ms
// (median CPU time of the calling thread in ft_push_frame, the whole pipeline including
// the state publication: the figure comparable to the peers' CPU-time loops), and the
// other stages' medians. Medians over frames, because the machine is shared.
// Thread safety: a single-threaded program; the tracker runs synchronously.
#include <opencv2/core/utility.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "facetrack.h"

namespace {

// CPU time of the calling thread: in FT_THREADING_SYNC mode the whole pipeline runs on
// it, and on a shared machine CPU time is not inflated by other jobs as wall time is.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) / 1e6;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int fail(const char* what, const ft_tracker* tracker) {
  std::fprintf(stderr, "facetrack_track: %s: %s\n", what, tracker ? ft_tracker_error(tracker) : ft_last_error());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: facetrack_track VIDEO [MAX_FRAMES]\n");
    return 2;
  }
  const long max_frames = argc > 2 ? std::strtol(argv[2], nullptr, 10) : 0;
  cv::setNumThreads(1);
  cv::VideoCapture cap(argv[1]);
  if (!cap.isOpened()) {
    std::fprintf(stderr, "facetrack_track: cannot open %s\n", argv[1]);
    return 1;
  }
  ft_config config;
  ft_config_init(&config);
  config.threading = FT_THREADING_SYNC;
  ft_tracker* tracker = nullptr;
  if (ft_create(&config, &tracker) != FT_OK) return fail("ft_create", nullptr);

  cv::Mat bgr;
  long frames = 0, tracked = 0;
  std::vector<double> landmarks_ms, total_ms, push_ms, detect_ms, kernel_ms, convert_ms;
  ft_stats stats{};
  stats.struct_size = sizeof stats;
  ft_state state{};
  state.struct_size = sizeof state;
  while ((max_frames <= 0 || frames < max_frames) && cap.read(bgr)) {
    ft_frame frame;
    ft_frame_init(&frame);
    frame.data = bgr.data;
    frame.width = bgr.cols;
    frame.height = bgr.rows;
    frame.stride = static_cast<int32_t>(bgr.step[0]);
    frame.format = FT_PIXEL_BGR24;
    frame.timestamp_us = static_cast<int64_t>(frames + 1) * 40000;  // 25 fps; 0 would mean "arrival time"
    const double t0 = thread_cpu_ms();
    if (ft_push_frame(tracker, &frame) != FT_OK) return fail("ft_push_frame", tracker);
    push_ms.push_back(thread_cpu_ms() - t0);
    if (ft_get_stats(tracker, &stats) != FT_OK) return fail("ft_get_stats", tracker);
    if (ft_get_state(tracker, &state) != FT_OK) return fail("ft_get_state", tracker);
    landmarks_ms.push_back(stats.landmarks_ms);
    total_ms.push_back(stats.total_ms);
    detect_ms.push_back(stats.detect_ms);
    kernel_ms.push_back(stats.kernel_ms);
    convert_ms.push_back(stats.convert_ms);
    tracked += state.tracking == FT_TRACKING_TRACKING ? 1 : 0;
    ++frames;
  }
  if (frames == 0) {
    ft_destroy(tracker);
    std::fprintf(stderr, "facetrack_track: no frames decoded\n");
    return 1;
  }
  std::printf("frames=%ld tracked=%ld detections=%llu model_ms=%.4f total_ms=%.4f loop_ms=%.4f "
              "detect_ms=%.4f kernel_ms=%.4f convert_ms=%.4f\n",
              frames, tracked, static_cast<unsigned long long>(stats.detections), median(landmarks_ms),
              median(total_ms), median(push_ms), median(detect_ms), median(kernel_ms), median(convert_ms));
  std::fflush(stdout);  // the figures are out even if tearing the tracker down fails
  ft_destroy(tracker);
  return 0;
}

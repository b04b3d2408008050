// facetrack_track: facetrack's own tracking loop on a video, timed the way the peer
// loops are, through the public C ABI only (as an application links it).
//
// Represents: a benchmark consumer of libfacetrack. It decodes every frame with OpenCV
// (decode is not timed), pushes it as BGR24 in FT_THREADING_SYNC mode, and after each
// frame reads ft_get_stats (per-stage times of that frame) and ft_get_state.
// Promises: one line on stdout, key=value pairs: frames, tracked (frames whose state is
// TRACKING), detections (detector runs), model_ms (median ft_stats.landmarks_ms),
// loop_ms (median ft_stats.total_ms), push_ms (median wall time of ft_push_frame,
// which also covers the state publication), and the other stages' medians. Medians
// over frames, as for the peers, because the machine is shared.
// Thread safety: a single-threaded program; the tracker runs synchronously.
#include <opencv2/core/utility.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "facetrack.h"

namespace {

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
    frame.timestamp_us = static_cast<int64_t>(frames) * 40000;
    const auto t0 = std::chrono::steady_clock::now();
    if (ft_push_frame(tracker, &frame) != FT_OK) return fail("ft_push_frame", tracker);
    push_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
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
  std::printf("frames=%ld tracked=%ld detections=%llu model_ms=%.4f loop_ms=%.4f push_ms=%.4f "
              "detect_ms=%.4f kernel_ms=%.4f convert_ms=%.4f\n",
              frames, tracked, static_cast<unsigned long long>(stats.detections), median(landmarks_ms),
              median(total_ms), median(push_ms), median(detect_ms), median(kernel_ms), median(convert_ms));
  std::fflush(stdout);  // the figures are out even if tearing the tracker down fails
  ft_destroy(tracker);
  return 0;
}

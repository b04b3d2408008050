// `facetrack decode`: a video file, image sequence or camera as a stream of PPM
// frames on stdout, for programs that have no video decoder of their own (the
// examples in C, Python and C#).
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "cli/command.h"
#include "cli/frame_source.h"
#include "cli/pnm_stream.h"

namespace {

constexpr const char* kUsage =
    "usage: facetrack decode SOURCE [--max-frames N] [--gray] [--info | --count]\n"
    "  Writes the frames of SOURCE (video file, image pattern, /dev/videoN) to stdout as\n"
    "  concatenated binary PPM images (PGM with --gray). --info prints instead one line:\n"
    "  'WIDTH HEIGHT FPS FRAMES' (FRAMES from the container, -1 when unknown); --count\n"
    "  decodes every frame and prints how many there were.\n";

int run_decode(int argc, char** argv) {
  ft::cli::Args args(argc, argv, {"--max-frames"},
                     {"--info", "--gray", "--count"});
  if (args.has("--help")) {
    std::printf("%s", kUsage);
    return 0;
  }
  if (args.positional().size() != 1) throw ft::cli::UsageError(std::string("one SOURCE is required\n") + kUsage);
  auto input = ft::cli::FrameInput::open(args.positional()[0]);
  if (args.has("--info")) {
    std::printf("%d %d %.6g %lld\n", input->size().width, input->size().height, input->fps(),
                static_cast<long long>(input->frame_count()));
    return 0;
  }
  const long max_frames = args.get_int("--max-frames", -1);
  const bool gray = args.has("--gray"), count_only = args.has("--count");
  ft::cli::InputFrame frame;
  cv::Mat out;
  long n = 0;
  for (; (max_frames < 0 || n < max_frames) && input->next(frame); ++n) {
    if (count_only) continue;
    if (gray)
      cv::cvtColor(frame.bgr, out, cv::COLOR_BGR2GRAY);
    else
      out = frame.bgr;
    ft::cli::write_pnm(stdout, out);
  }
  if (count_only) std::printf("%ld\n", n);
  std::fflush(stdout);
  return 0;
}

}  // namespace

FT_REGISTER_COMMAND("decode", "video/camera frames to stdout as a PPM stream (for the examples)", run_decode);

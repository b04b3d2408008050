// `facetrack encode`: a stream of PPM/PGM frames on stdin into a video file or one
// image, for programs that have no encoder of their own (examples/python/avatar.py).
#include <cstdio>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "cli/command.h"
#include "cli/pnm_stream.h"
#include "common/error.h"

namespace {

constexpr const char* kUsage =
    "usage: facetrack encode OUTPUT [--fps F] [--fourcc CODE]\n"
    "  Reads concatenated binary PPM/PGM frames from stdin. OUTPUT ending in .png/.jpg gets\n"
    "  one image (the stream must hold exactly one frame); anything else is a video written\n"
    "  with OpenCV (default fourcc mp4v for .mp4, MJPG otherwise; --fps default 30).\n";

bool is_image_path(const std::string& path) {
  for (const char* ext : {".png", ".jpg", ".jpeg", ".bmp", ".ppm"})
    if (path.size() > std::string(ext).size() && path.compare(path.size() - std::string(ext).size(),
                                                              std::string::npos, ext) == 0)
      return true;
  return false;
}

std::string default_fourcc(const std::string& path) {
  return path.size() > 4 && path.compare(path.size() - 4, 4, ".mp4") == 0 ? "mp4v" : "MJPG";
}

int run_encode(int argc, char** argv) {
  ft::cli::Args args(argc, argv, {"--fps", "--fourcc"});
  if (args.has("--help")) {
    std::printf("%s", kUsage);
    return 0;
  }
  if (args.positional().size() != 1) throw ft::cli::UsageError(std::string("one OUTPUT is required\n") + kUsage);
  const std::string out = args.positional()[0];
  const double fps = args.get_double("--fps", 30.0);
  const std::string fourcc = args.get("--fourcc", default_fourcc(out));
  if (fps <= 0 || fourcc.size() != 4) throw ft::cli::UsageError("--fps must be > 0 and --fourcc 4 characters");

  cv::Mat frame, bgr;
  cv::VideoWriter writer;
  long frames = 0;
  while (ft::cli::read_pnm(stdin, frame)) {
    if (frame.channels() == 1) cv::cvtColor(frame, bgr, cv::COLOR_GRAY2BGR); else bgr = frame;
    if (is_image_path(out)) {
      if (frames > 0) throw ft::Error(ft::Status::kInvalidArgument, "an image OUTPUT takes exactly one frame");
      if (!cv::imwrite(out, bgr)) throw ft::Error(ft::Status::kIo, "cannot write " + out);
    } else {
      if (!writer.isOpened() &&
          !writer.open(out, cv::VideoWriter::fourcc(fourcc[0], fourcc[1], fourcc[2], fourcc[3]), fps, bgr.size()))
        throw ft::Error(ft::Status::kIo, "cannot open " + out + " for writing with fourcc " + fourcc);
      writer.write(bgr);
    }
    ++frames;
  }
  if (frames == 0) throw ft::Error(ft::Status::kIo, "no frames on stdin");
  std::fprintf(stderr, "encode: wrote %ld frame(s) to %s\n", frames, out.c_str());
  return 0;
}

}  // namespace

FT_REGISTER_COMMAND("encode", "a PPM stream on stdin into a video or image file (for the examples)", run_encode);

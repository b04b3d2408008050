// `facetrack turn-stills`: labelled stills turned further by yaw, as training faces.
//
// Each face of an AFLW2000-3D style directory (NAME.jpg, NAME.pts, labels.csv) whose
// labelled |yaw| lies in [from, to] is turned about the vertical axis by `by` degrees
// further from frontal (landmarks/turned_photo.h: the fitted 3D points carry a piecewise
// affine warp of the photo), and written as NAME_tD.jpg with its hand-annotated points
// carried by the same warp as NAME_tD.pts, plus OUT/turned.csv (name, source, yaw_deg).
// Why: the profile model has few training faces beyond 60 degrees (turned_heads.txt,
// forty-eighth round); the warp cannot turn hair, ears or the head's outline and
// stretches the far cheek, so what it teaches is measured on real held-out faces.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "cli/command.h"
#include "cli/landmark_cli_common.h"
#include "cli/pose_labels.h"
#include "common/error.h"
#include "landmarks/pts_io.h"
#include "landmarks/turned_photo.h"

namespace {

namespace fs = std::filesystem;

constexpr const char* kUsage =
    "usage: facetrack turn-stills --images DIR --out OUT [--from-yaw A] [--to-yaw B] [--by D]\n"
    "  DIR holds NAME.jpg, NAME.pts (the points to train on) and labels.csv (AFLW2000-3D format:\n"
    "  each face's fitted 3D points, which carry the warp). Every face whose labelled |yaw| is\n"
    "  within [A, B] (default 30..75) and whose |pitch| and |roll| are at most 45 is turned D degrees\n"
    "  (default 15, 1..45) further from frontal and written to OUT as NAME_tD.jpg + NAME_tD.pts (the\n"
    "  .pts points moved with the pixels under them; a face whose fitted points leave the photo is\n"
    "  skipped); OUT/turned.csv lists name,source,yaw_deg with the labelled yaw moved by D (its sign\n"
    "  kept). Hair, ears and the head's outline do not turn.\n";

// turned_photo() requires the fitted points inside the photo; a far profile's hidden side
// or a face cut by the crop can put some outside it.
bool inside(const ft::Points3d& p, const cv::Mat& photo) {
  return std::all_of(p.begin(), p.end(), [&](const cv::Point3f& q) {
    return q.x >= 0 && q.y >= 0 && q.x <= static_cast<float>(photo.cols - 1) && q.y <= static_cast<float>(photo.rows - 1);
  });
}

int run_turn_stills(int argc, char** argv) {
  const ft::cli::Args args(argc, argv, {"--images", "--out", "--from-yaw", "--to-yaw", "--by"});
  if (args.has("--help")) {
    std::printf("%s", kUsage);
    return 0;
  }
  if (!args.has("--images") || !args.has("--out"))
    throw ft::cli::UsageError(std::string("--images and --out are required\n") + kUsage);
  const double from = args.get_double("--from-yaw", 30), to = args.get_double("--to-yaw", 75);
  const long by = args.get_int("--by", 15);
  if (!(from >= 0 && from <= to && to <= 90)) throw ft::cli::UsageError("--from-yaw and --to-yaw must satisfy 0 <= A <= B <= 90");
  if (by < 1 || by > 45) throw ft::cli::UsageError("--by must be 1..45");
  const fs::path dir = args.get("--images"), out = args.get("--out");
  fs::create_directories(out);
  std::FILE* csv = std::fopen((out / "turned.csv").string().c_str(), "w");
  if (csv == nullptr) throw ft::Error(ft::Status::kIo, "cannot write " + (out / "turned.csv").string());
  std::fprintf(csv, "name,source,yaw_deg\n");
  int written = 0, outside = 0;
  for (const ft::cli::PoseLabel& l : ft::cli::read_pose_labels((dir / "labels.csv").string())) {
    const double yaw = l.angles_deg[0];
    if (std::abs(yaw) < from || std::abs(yaw) > to || std::abs(l.angles_deg[1]) > 45 || std::abs(l.angles_deg[2]) > 45)
      continue;
    const std::string image_path = (dir / (l.name + ".jpg")).string();
    const cv::Mat photo = cv::imread(image_path, cv::IMREAD_COLOR);
    if (photo.empty()) throw ft::Error(ft::Status::kIo, image_path + ": cannot read the image");
    const ft::Points3d fitted = ft::cli::fitted_points(l);
    if (!inside(fitted, photo)) {
      ++outside;
      continue;
    }
    const ft::Shape hand = ft::read_pts((dir / (l.name + ".pts")).string());
    const std::vector<cv::Point2f> carried(hand.begin(), hand.end());
    const ft::TurnedPhoto t = ft::turned_photo(photo, fitted, static_cast<float>(by), carried);
    ft::Shape moved;
    std::copy(t.carried.begin(), t.carried.end(), moved.begin());
    const std::string name = l.name + "_t" + std::to_string(by);
    if (!cv::imwrite((out / (name + ".jpg")).string(), t.image, {cv::IMWRITE_JPEG_QUALITY, 95}))
      throw ft::Error(ft::Status::kIo, "cannot write " + (out / (name + ".jpg")).string());
    ft::write_pts((out / (name + ".pts")).string(), moved);
    std::fprintf(csv, "%s,%s,%.4f\n", name.c_str(), l.name.c_str(), yaw + static_cast<double>(yaw >= 0 ? by : -by));
    ++written;
  }
  std::fclose(csv);
  std::fprintf(stderr, "%s: %d turned faces (%d skipped: fitted points outside the photo)\n", out.string().c_str(),
               written, outside);
  return 0;
}

}  // namespace

FT_REGISTER_COMMAND("turn-stills", "labelled stills turned further by yaw (training faces for the profile model)", run_turn_stills);

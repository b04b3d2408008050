// `facetrack turn-stills`: labelled stills turned further by yaw, or nodded, as training faces.
//
// Each face of an AFLW2000-3D style directory (NAME.jpg, NAME.pts, labels.csv) whose
// labelled |yaw| lies in [from, to] is turned about the vertical axis by `by` degrees
// further from frontal (landmarks/turned_photo.h: the fitted 3D points carry a piecewise
// affine warp of the photo), and written as NAME_tD.jpg with its hand-annotated points
// carried by the same warp as NAME_tD.pts, plus OUT/turned.csv (name, source, yaw_deg, pitch_deg).
// Why: the profile model has few training faces beyond 60 degrees (turned_heads.txt,
// forty-eighth round); the warp cannot turn hair, ears or the head's outline and
// stretches the far cheek, so what it teaches is measured on real held-out faces. --nod writes
// each face nodded up and down instead: nods for the frontal model from faces with a 300-W
// annotation (bench/landmarks/w300_depth.py gives them depth; turned_heads.txt, fifty-fifth round).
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
    "usage: facetrack turn-stills --images DIR --out OUT [--from-yaw A] [--to-yaw B] [--by D | --nod D]\n"
    "  DIR holds NAME.jpg|png, NAME.pts (the points to train on) and labels.csv (AFLW2000-3D format:\n"
    "  each face's fitted 3D points, which carry the warp). Every face whose labelled |yaw| is\n"
    "  within [A, B] (default 30..75; 0..30 with --nod) and whose |pitch| and |roll| are at most 45 is\n"
    "  turned D degrees (default 15, 1..45) further from frontal and written to OUT as NAME_tD.jpg +\n"
    "  NAME_tD.pts (the .pts points moved with the pixels under them; a face whose fitted points leave\n"
    "  the photo is skipped). --nod D (1..45) instead nods each face D degrees up and D down about the\n"
    "  horizontal axis, written as NAME_uD and NAME_dD. OUT/turned.csv lists name,source,yaw_deg,\n"
    "  pitch_deg with the labelled angle moved by D (yaw: its sign kept; pitch: + up, the shared\n"
    "  data's sign). Hair, ears and the head's outline do not turn.\n";

// turned_photo() requires the fitted points inside the photo; a far profile's hidden side
// or a face cut by the crop can put some outside it.
bool inside(const ft::Points3d& p, const cv::Mat& photo) {
  return std::all_of(p.begin(), p.end(), [&](const cv::Point3f& q) {
    return q.x >= 0 && q.y >= 0 && q.x <= static_cast<float>(photo.cols - 1) && q.y <= static_cast<float>(photo.rows - 1);
  });
}

// NAME.jpg, else NAME.png (the 300-W faces carry both).
cv::Mat read_photo(const fs::path& dir, const std::string& name) {
  for (const char* ext : {".jpg", ".png"}) {
    const fs::path path = dir / (name + ext);
    if (!fs::exists(path)) continue;
    const cv::Mat photo = cv::imread(path.string(), cv::IMREAD_COLOR);
    if (photo.empty()) throw ft::Error(ft::Status::kIo, path.string() + ": cannot read the image");
    return photo;
  }
  throw ft::Error(ft::Status::kIo, (dir / name).string() + ".jpg|png: no such image");
}

// One warped copy: its name, the warp's output, and the labelled angles it stands for.
struct WarpedCopy {
  std::string name;
  ft::TurnedPhoto photo;
  double yaw_deg, pitch_deg;
};

std::vector<WarpedCopy> copies_of(const ft::cli::PoseLabel& l, const ft::Points3d& fitted, const cv::Mat& photo,
                                  const std::vector<cv::Point2f>& hand, long by, long nod) {
  const double yaw = l.angles_deg[0], pitch = l.angles_deg[1];
  const float n = static_cast<float>(nod);
  if (nod > 0)
    return {{l.name + "_u" + std::to_string(nod), ft::nodded_photo(photo, fitted, n, hand), yaw, pitch + static_cast<double>(nod)},
            {l.name + "_d" + std::to_string(nod), ft::nodded_photo(photo, fitted, -n, hand), yaw, pitch - static_cast<double>(nod)}};
  return {{l.name + "_t" + std::to_string(by), ft::turned_photo(photo, fitted, static_cast<float>(by), hand),
           yaw + static_cast<double>(yaw >= 0 ? by : -by), pitch}};
}

void write_copy(const fs::path& out, const WarpedCopy& c, const std::string& source, std::FILE* csv) {
  ft::Shape moved;
  std::copy(c.photo.carried.begin(), c.photo.carried.end(), moved.begin());
  const fs::path image = out / (c.name + ".jpg");
  if (!cv::imwrite(image.string(), c.photo.image, {cv::IMWRITE_JPEG_QUALITY, 95}))
    throw ft::Error(ft::Status::kIo, "cannot write " + image.string());
  ft::write_pts((out / (c.name + ".pts")).string(), moved);
  std::fprintf(csv, "%s,%s,%.4f,%.4f\n", c.name.c_str(), source.c_str(), c.yaw_deg, c.pitch_deg);
}

int run_turn_stills(int argc, char** argv) {
  const ft::cli::Args args(argc, argv, {"--images", "--out", "--from-yaw", "--to-yaw", "--by", "--nod"});
  if (args.has("--help")) {
    std::printf("%s", kUsage);
    return 0;
  }
  if (!args.has("--images") || !args.has("--out"))
    throw ft::cli::UsageError(std::string("--images and --out are required\n") + kUsage);
  if (args.has("--by") && args.has("--nod")) throw ft::cli::UsageError("--by turns and --nod nods: give one of them");
  const long nod = args.get_int("--nod", 0);
  if (args.has("--nod") && (nod < 1 || nod > 45)) throw ft::cli::UsageError("--nod must be 1..45");
  const double from = args.get_double("--from-yaw", nod > 0 ? 0 : 30), to = args.get_double("--to-yaw", nod > 0 ? 30 : 75);
  const long by = args.get_int("--by", 15);
  if (!(from >= 0 && from <= to && to <= 90)) throw ft::cli::UsageError("--from-yaw and --to-yaw must satisfy 0 <= A <= B <= 90");
  if (by < 1 || by > 45) throw ft::cli::UsageError("--by must be 1..45");
  const fs::path dir = args.get("--images"), out = args.get("--out");
  fs::create_directories(out);
  std::FILE* csv = std::fopen((out / "turned.csv").string().c_str(), "w");
  if (csv == nullptr) throw ft::Error(ft::Status::kIo, "cannot write " + (out / "turned.csv").string());
  std::fprintf(csv, "name,source,yaw_deg,pitch_deg\n");
  int written = 0, outside = 0;
  for (const ft::cli::PoseLabel& l : ft::cli::read_pose_labels((dir / "labels.csv").string())) {
    const double yaw = l.angles_deg[0];
    if (std::abs(yaw) < from || std::abs(yaw) > to || std::abs(l.angles_deg[1]) > 45 || std::abs(l.angles_deg[2]) > 45)
      continue;
    const cv::Mat photo = read_photo(dir, l.name);
    const ft::Points3d fitted = ft::cli::fitted_points(l);
    if (!inside(fitted, photo)) {
      ++outside;
      continue;
    }
    const ft::Shape hand = ft::read_pts((dir / (l.name + ".pts")).string());
    for (const WarpedCopy& c : copies_of(l, fitted, photo, std::vector<cv::Point2f>(hand.begin(), hand.end()), by, nod)) {
      write_copy(out, c, l.name, csv);
      ++written;
    }
  }
  std::fclose(csv);
  std::fprintf(stderr, "%s: %d %s faces (%d skipped: fitted points outside the photo)\n", out.string().c_str(), written,
               nod > 0 ? "nodded" : "turned", outside);
  return 0;
}

}  // namespace

FT_REGISTER_COMMAND("turn-stills", "labelled stills turned further by yaw or nodded (training faces)", run_turn_stills);

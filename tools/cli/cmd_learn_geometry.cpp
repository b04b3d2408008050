// `facetrack learn-geometry`: learns where the 68 landmarks sit on the neutral
// model face from faces with known 3D landmarks and pose (labels.csv of the
// shared AFLW2000-3D format; src/face3d/landmark_geometry.h). Writes the text
// form (for eval-pose --geometry) and/or the shipped C++ table.
#include <cstdio>
#include <filesystem>
#include <map>

#include "cli/command.h"
#include "cli/pose_labels.h"
#include "common/error.h"
#include "common/model_locator.h"
#include "face3d/landmark_geometry.h"
#include "landmarks/pts_io.h"

namespace {

namespace fs = std::filesystem;

constexpr const char* kUsage =
    "usage: facetrack learn-geometry --images DIR [--out FILE.txt] [--cpp FILE.cpp]\n"
    "                                [--variant refined|positions|level] [--folds N --fold J]\n"
    "                                [--pts-dir DIR] [--cpp-function NAME]\n"
    "  Learns from every face of DIR/labels.csv with all angles within +-99 (with --folds:\n"
    "  every face NOT in fold J, index mod N = J, so eval-pose --folds N --fold J scores it on\n"
    "  held-out faces). positions: the mean real face's 3D landmarks (labels.csv), scaled and\n"
    "  moved onto Candide-3's; refined (default): those refined to match the hand-annotated\n"
    "  NAME.pts under each face's known pose; level: Candide-3's own landmarks turned to the\n"
    "  real faces' level. --pts-dir DIR: refine on DIR/NAME.pts instead of the hand-annotated\n"
    "  points (e.g. `facetrack landmarks`' predictions, so the geometry follows the landmark\n"
    "  model's convention); a face without DIR/NAME.pts adds no 2D points. --cpp-function: the\n"
    "  function the C++ table defines, shipped_neutral_landmarks (default: the shared table,\n"
    "  src/face3d/learned_landmarks.cpp) or landmark_stage_neutral_landmarks (the landmark\n"
    "  stage's near-frontal table, src/face3d/learned_stage_landmarks.cpp).\n";

int run_learn_geometry(int argc, char** argv) {
  ft::cli::Args args(argc, argv, {"--images", "--out", "--cpp", "--variant", "--folds", "--fold", "--pts-dir",
                                  "--cpp-function"});
  if (args.has("--help")) {
    std::printf("%s", kUsage);
    return 0;
  }
  if (!args.has("--images") || (!args.has("--out") && !args.has("--cpp")))
    throw ft::cli::UsageError(std::string("--images and --out or --cpp are required\n") + kUsage);
  const std::string variant_name = args.get("--variant", "refined");
  const std::map<std::string, ft::GeometryVariant> variants = {{"positions", ft::GeometryVariant::kLearnedPositions},
                                                               {"level", ft::GeometryVariant::kLevelReference},
                                                               {"refined", ft::GeometryVariant::kRefinedOn2d}};
  if (!variants.count(variant_name)) throw ft::cli::UsageError("--variant takes refined, positions or level");
  const ft::GeometryVariant variant = variants.at(variant_name);
  const int folds = static_cast<int>(args.get_int("--folds", 0)), fold = static_cast<int>(args.get_int("--fold", 0));
  if (folds < 0 || (folds > 0 && (fold < 0 || fold >= folds))) throw ft::cli::UsageError("--fold must be in 0..folds-1");

  const auto labels = ft::cli::read_pose_labels((fs::path(args.get("--images")) / "labels.csv").string());
  std::vector<ft::PosedLandmarks3d> faces;
  for (size_t i = 0; i < labels.size(); ++i) {
    if ((folds > 0 && ft::cli::in_fold(i, folds, fold)) || !ft::cli::within_protocol(labels[i])) continue;
    ft::PosedLandmarks3d face;
    face.points = labels[i].points;
    face.points.row(1) *= -1.0;  // image y down -> y up (x right, z towards the camera already)
    face.rotation = ft::cli::rotation_from_angles(labels[i].angles_deg, ft::cli::PoseConvention::kAflw);
    const fs::path pts_path = fs::path(args.get("--pts-dir", args.get("--images"))) / (labels[i].name + ".pts");
    if (variant == ft::GeometryVariant::kRefinedOn2d && (!args.has("--pts-dir") || fs::exists(pts_path))) {
      const ft::Shape pts = ft::read_pts(pts_path.string());
      face.annotated.resize(2, ft::kShapePoints);
      for (int k = 0; k < ft::kShapePoints; ++k) face.annotated.col(k) = Eigen::Vector2d(pts[static_cast<size_t>(k)].x, -pts[static_cast<size_t>(k)].y);
    }
    faces.push_back(std::move(face));
  }
  const ft::CandideModel model = ft::load_candide3(ft::locate_model(nullptr, "candide3.wfm"));
  const Eigen::Matrix3Xd positions = ft::learn_neutral_landmarks(faces, model, variant);
  const std::string comment =
      ft::format("learn-geometry --variant %s on %zu faces of %s%s%s", variant_name.c_str(), faces.size(),
                 fs::path(args.get("--images")).filename().string().c_str(),
                 folds > 0 ? ft::format(" (all but fold %d of %d)", fold, folds).c_str() : "",
                 args.has("--pts-dir") ? ft::format(", 2D points of %s", fs::path(args.get("--pts-dir")).filename().string().c_str()).c_str() : "");
  if (args.has("--out")) ft::write_landmark_geometry(args.get("--out"), positions, comment);
  const std::string function = args.get("--cpp-function", "shipped_neutral_landmarks");
  if (function != "shipped_neutral_landmarks" && function != "landmark_stage_neutral_landmarks")
    throw ft::cli::UsageError("--cpp-function takes shipped_neutral_landmarks or landmark_stage_neutral_landmarks");
  if (args.has("--cpp")) ft::write_landmark_geometry_cpp(args.get("--cpp"), positions, comment, function);
  const Eigen::Matrix3Xd candide = ft::candide_landmarks(model);
  std::printf("%s: mean move from Candide-3's landmarks %.4f model units (jaw %.4f)\n", comment.c_str(),
              (positions - candide).rightCols(51).colwise().norm().mean(),
              (positions - candide).leftCols(17).colwise().norm().mean());
  return 0;
}

}  // namespace

FT_REGISTER_COMMAND("learn-geometry", "learn the landmarks' 3D positions on the model face from posed 3D labels",
                    run_learn_geometry);

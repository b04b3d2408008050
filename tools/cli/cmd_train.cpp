// `facetrack train`: fits the SDM landmark model on a directory of annotated faces.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <opencv2/core.hpp>

#include "cli/command.h"
#include "common/error.h"
#include "landmarks/sdm_trainer.h"

namespace {

constexpr const char* kUsage =
    "usage: facetrack train --data DIR [--out MODEL] [--stages T] [--augment L] [--lambda X]\n"
    "                       [--threads N] [--seed S] [--holdout-every K] [--holdout-offset J]\n"
    "                       [--pca-dims D] [--rank R]\n"
    "                       [--cells C1,C2,...] [--iods I1,I2,...] [--detector CASCADE.xml | --cnn-detector MODEL.onnx]\n"
    "                       [--min-face PX]\n"
    "                       [--small-starts K] [--small-iod LO,HI] [--shut-eye-starts K] [--shut-eye-lids-only]\n"
    "                       [--descriptor sift|rootsift]\n"
    "                       [--shape-prior NOISE] [--prior-every-stage] [--train-restart] [--detections CACHE.txt]\n"
    "                       [--photometric SHARE] [--region-cache-mb MB]\n"
    "                       [--lead-points P1,P2,... [--lead-iod I] [--lead-cell C]]\n"
    "                       [--one-view] [--confidence-ridge R] [--confidence-yaw DEG]\n"
    "                       [--confidence-skip TEXT] [--outline-skip TEXT] [--face-weight TEXT=W]\n"
    "  DIR holds NAME.jpg|png + NAME.pts (300-W, 68 points). Every K-th face (default 10;\n"
    "  0 = none), from the J-th by name (default 0), is held out to measure the per-landmark\n"
    "  residual and NME. --cells: descriptor cell size per stage; --iods: each stage's canvas\n"
    "  scale (inter-ocular distance, px).\n"
    "  --small-starts K: K more starts on a copy of each face reduced to webcam size, LO-HI px\n"
    "  between the outer eye corners (--small-iod, default 40,90).\n"
    "  --shut-eye-starts K: K more starts on each face whose annotation shows an eye shut or\n"
    "  nearly (lid gap under 0.15 of the eye's width); --shut-eye-lids-only: those starts fit\n"
    "  only the lid points' updates.\n"
    "  --descriptor: normalise-clip-normalise (sift, default), or that and then the square root\n"
    "  of every value (rootsift).\n"
    "  --shape-prior NOISE: pull each fitted shape towards the training faces' shapes, as seen\n"
    "  through landmark noise of NOISE inter-ocular distances (e.g. 0.02; default 0 = none).\n"
    "  --prior-every-stage: also pull each stage's output before the next stage (which is then\n"
    "  trained on such inputs); needs --shape-prior.\n"
    "  --train-restart: the starts from a detector box are restarted after the first stage as\n"
    "  detection mode restarts them (the mean shape aligned to their shape, the first stage\n"
    "  again), so the later stages train on what detection mode gives them.\n"
    "  --photometric SHARE: that share of the starts (0-1, default 0) sees its face region\n"
    "  degraded like a webcam frame: blur, contrast, tone curve, noise, JPEG.\n"
    "  --region-cache-mb MB: memory for keeping the starts' prepared face regions between the\n"
    "  stages (default 4096; 0 prepares each region again at every read): time and peak memory\n"
    "  only, the weights are the same.\n"
    "  --lead-points: train a detection lead on these landmarks (0-based, ascending), on a\n"
    "  canvas of I px between the outer eye corners (default 16) with cells of C px (default\n"
    "  2): detection mode then places a detector box's start with it, not with the first\n"
    "  stage, before the cascade restarts.\n"
    "  --one-view: no mirror images (each face gets a second set of starts instead): a model of\n"
    "  one view of a turned head, e.g. the profile model with --detector haarcascade_profileface.xml.\n"
    "  --cnn-detector MODEL.onnx fits the box -> shape mapping to the CNN face detector's boxes\n"
    "  instead of a cascade's (a profile model for the CNN's turned-head search).\n"
    "  --confidence-ridge R: the ridge strength of the confidence classifier (default 0.1; the\n"
    "  bundled profile model uses 10: at 0.1 its scores of good tracked fits swing from 0 to 1).\n"
    "  --confidence-yaw DEG (with --one-view): the classifier reads only the points visible at\n"
    "  |yaw| DEG with the nose to the image's left; beyond 60 degrees the hidden points show hair\n"
    "  or background on a well-fitted face (bench/landmarks/turned_heads.txt, eighth round).\n"
    "  --confidence-skip TEXT: faces whose name holds TEXT (e.g. turn-stills' _t15 copies) train the\n"
    "  regression only, not the confidence classifier (turned_heads.txt, forty-ninth round).\n"
    "  --outline-skip TEXT: faces whose name holds TEXT (e.g. frontal_faces.py's zz_aflw_ faces) train\n"
    "  the inner points only: the jaw outline and brows (0-26), which data sets annotate by their own\n"
    "  conventions, are fitted without them (turned_heads.txt, fifty-first round).\n"
    "  --face-weight TEXT=W: the starts of faces whose name holds TEXT weigh W (> 0) in every stage's\n"
    "  regression instead of 1: a data set's share without copying its faces (fifty-fourth round).\n";

std::vector<int> parse_cells(const std::string& text) {
  std::vector<int> cells;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    long v = std::strtol(item.c_str(), &end, 10);
    if (end == item.c_str() || *end != '\0') throw ft::cli::UsageError("--cells: '" + item + "' is not an integer");
    cells.push_back(static_cast<int>(v));
  }
  return cells;
}

void draw_progress(int done, int total) {
  if (total <= 0) return;
  int width = 40, filled = static_cast<int>(static_cast<long>(width) * done / total);
  std::fprintf(stderr, "\r  [%s%s] %3d%%", std::string(static_cast<size_t>(filled), '#').c_str(),
               std::string(static_cast<size_t>(width - filled), ' ').c_str(), 100 * done / total);
  if (done >= total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

int run_train(int argc, char** argv) {
  ft::cli::Args args(argc, argv,
                     {"--data", "--out", "--stages", "--augment", "--lambda", "--threads", "--seed", "--holdout-every", "--holdout-offset",
                      "--pca-dims", "--rank", "--small-starts", "--small-iod", "--shut-eye-starts", "--cells", "--iods", "--descriptor", "--shape-prior", "--detector", "--cnn-detector", "--min-face", "--detections", "--photometric",
                      "--lead-points", "--lead-iod", "--lead-cell", "--confidence-ridge", "--confidence-yaw", "--region-cache-mb", "--confidence-skip", "--outline-skip", "--face-weight"},
                     {"--prior-every-stage", "--shut-eye-lids-only", "--train-restart", "--one-view"});
  if (args.has("--help")) {
    std::printf("%s", kUsage);
    return 0;
  }
  if (!args.has("--data")) throw ft::cli::UsageError(std::string("--data is required\n") + kUsage);
  ft::TrainOptions o;
  o.data_dir = args.get("--data");
  o.stages = static_cast<int>(args.get_int("--stages", o.stages));
  o.augment = static_cast<int>(args.get_int("--augment", o.augment));
  o.lambda = static_cast<float>(args.get_double("--lambda", o.lambda));
  o.threads = static_cast<int>(args.get_int("--threads", o.threads));
  o.seed = static_cast<uint32_t>(args.get_int("--seed", o.seed));
  o.holdout_every = static_cast<int>(args.get_int("--holdout-every", o.holdout_every));
  o.holdout_offset = static_cast<int>(args.get_int("--holdout-offset", o.holdout_offset));
  o.pca_dims = static_cast<int>(args.get_int("--pca-dims", o.pca_dims));
  o.rank = static_cast<int>(args.get_int("--rank", o.rank));
  o.small_starts = static_cast<int>(args.get_int("--small-starts", o.small_starts));
  o.shut_eye_starts = static_cast<int>(args.get_int("--shut-eye-starts", o.shut_eye_starts));
  o.shut_eye_lids_only = args.has("--shut-eye-lids-only");
  if (args.has("--small-iod")) {
    std::vector<int> range = parse_cells(args.get("--small-iod"));
    if (range.size() != 2 || range[0] < 8 || range[1] < range[0])
      throw ft::cli::UsageError("--small-iod wants LO,HI with 8 <= LO <= HI");
    o.small_iod_lo = static_cast<float>(range[0]);
    o.small_iod_hi = static_cast<float>(range[1]);
  }
  if (args.has("--cells")) o.cells = parse_cells(args.get("--cells"));
  if (args.has("--iods")) {
    for (int v : parse_cells(args.get("--iods"))) o.iods.push_back(static_cast<float>(v));
  }
  std::string norm = args.get("--descriptor", "sift");
  if (norm == "rootsift") {
    o.descriptor_norm = ft::DescriptorNorm::kRootSift;
  } else if (norm != "sift") {
    throw ft::cli::UsageError("--descriptor wants sift or rootsift, not '" + norm + "'");
  }
  o.shape_prior_noise = static_cast<float>(args.get_double("--shape-prior", o.shape_prior_noise));
  o.prior_every_stage = args.has("--prior-every-stage");
  o.train_restart = args.has("--train-restart");
  o.one_view = args.has("--one-view");
  o.photometric_share = static_cast<float>(args.get_double("--photometric", o.photometric_share));
  const long cache_mb = args.get_int("--region-cache-mb", o.region_cache_mb);
  if (cache_mb < 0 || cache_mb > (1L << 20)) throw ft::cli::UsageError("--region-cache-mb wants 0 (none) to 1048576 MB");
  o.region_cache_mb = static_cast<int>(cache_mb);
  o.confidence_ridge = args.get_double("--confidence-ridge", o.confidence_ridge);
  if (!(o.confidence_ridge > 0.0)) throw ft::cli::UsageError("--confidence-ridge wants a positive number");
  if (args.has("--confidence-yaw")) {
    const double yaw = args.get_double("--confidence-yaw", 0.0);
    if (!(yaw >= 0.0 && yaw <= 99.0)) throw ft::cli::UsageError("--confidence-yaw wants degrees in 0..99");
    if (!o.one_view) throw ft::cli::UsageError("--confidence-yaw needs --one-view (a model of one turned view)");
    o.confidence_yaw_deg = static_cast<float>(yaw);
  }
  o.confidence_skip = args.get("--confidence-skip", "");
  if (args.has("--confidence-skip") && o.confidence_skip.empty())
    throw ft::cli::UsageError("--confidence-skip wants the text of the names to leave out");
  o.outline_skip = args.get("--outline-skip", "");
  if (args.has("--outline-skip") && o.outline_skip.empty())
    throw ft::cli::UsageError("--outline-skip wants the text of the names whose jaw and brows to leave out");
  if (args.has("--face-weight")) {
    const std::string spec = args.get("--face-weight");
    const size_t eq = spec.rfind('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size())
      throw ft::cli::UsageError("--face-weight wants TEXT=W, e.g. zz_aflw_=0.5");
    char* end = nullptr;
    const double w = std::strtod(spec.c_str() + eq + 1, &end);
    if (end == nullptr || *end != '\0' || !(w > 0.0 && w <= 100.0))
      throw ft::cli::UsageError("--face-weight wants a weight W in (0, 100] after the '='");
    o.weighted_faces = spec.substr(0, eq);
    o.weighted_faces_weight = static_cast<float>(w);
  }
  if (!(o.photometric_share >= 0.0f && o.photometric_share <= 1.0f))
    throw ft::cli::UsageError("--photometric wants a share between 0 and 1");
  if (o.prior_every_stage && !(o.shape_prior_noise > 0.0f))
    throw ft::cli::UsageError("--prior-every-stage needs --shape-prior NOISE > 0");
  if (args.has("--lead-points")) {
    o.lead_points = parse_cells(args.get("--lead-points"));
    if (!ft::valid_lead_points(o.lead_points))
      throw ft::cli::UsageError("--lead-points wants ascending landmark indices in 0..67");
  }
  if (!args.has("--lead-points") && (args.has("--lead-iod") || args.has("--lead-cell")))
    throw ft::cli::UsageError("--lead-iod and --lead-cell need --lead-points");
  o.lead_iod = static_cast<float>(args.get_double("--lead-iod", o.lead_iod));
  o.lead_cell = static_cast<int>(args.get_int("--lead-cell", o.lead_cell));
  o.detector.cascade_path = args.get("--detector");
  o.cnn_detector = args.get("--cnn-detector");
  if (!o.cnn_detector.empty() && args.has("--detector"))
    throw ft::cli::UsageError("--detector and --cnn-detector exclude each other");
  o.detector.min_face_px = static_cast<int>(args.get_int("--min-face", o.detector.min_face_px));
  o.detection_cache = args.get("--detections");
  std::string out = args.get("--out", "landmarks68.ftlm");
  // The recorded command keeps only the file name of --out: where the model was
  // written is no training parameter, and a machine's paths do not belong in it.
  o.command_line = "facetrack";
  for (int i = 0; i < argc; ++i) {
    std::string arg = argv[i];
    bool out_value = i > 0 && std::string(argv[i - 1]) == "--out";
    o.command_line += " " + (out_value ? std::filesystem::path(arg).filename().string() : arg);
  }
  o.log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  o.progress = draw_progress;
  cv::setNumThreads(1);  // the trainer runs its own worker threads
  ft::TrainReport report;
  ft::SdmModel model = ft::train_sdm(o, &report);
  ft::save_model(model, out);
  std::printf("training NME: start %.2f%%", 100.0 * report.start_train_nme);
  for (size_t t = 0; t < report.stage_train_nme.size(); ++t)
    std::printf(", stage %zu %.2f%%", t + 1, 100.0 * report.stage_train_nme[t]);
  std::printf("\nheld-out: %d faces, %d missed by the detector, mean NME %.2f%%\n", report.holdout_faces,
              report.holdout_missed, 100.0 * report.holdout_nme);
  std::printf("wrote %s in %.0f s\n", out.c_str(), report.seconds);
  return 0;
}

}  // namespace

FT_REGISTER_COMMAND("train", "train the SDM landmark model on annotated faces", run_train);

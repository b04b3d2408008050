// The trainer on a tiny data set: twelve views of the one annotated test face
// (rotated, scaled, shifted and re-lit copies, written to a temporary folder),
// trained with small settings so a run takes a second. Checks what the CLI
// promises a retraining user: the same seed and thread count give the same
// model, every stage lowers the training error, the options are validated, and
// unreadable images or malformed .pts files are reported by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <unistd.h>

#include "common/error.h"
#include "detect/cnn_face_detector.h"
#include "landmarks/pts_io.h"
#include "landmarks/sdm_trainer.h"

namespace fs = std::filesystem;

namespace {

const std::string kFace = std::string(FT_TEST_DATA_DIR) + "/lfpw_image_0001";
constexpr int kViews = 12;

// Writes kViews transformed copies of the test face (image + .pts) into dir.
void write_views(const fs::path& dir) {
  cv::Mat gray = cv::imread(kFace + ".jpg", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(gray.empty());
  ft::Shape truth = ft::read_pts(kFace + ".pts");
  fs::create_directories(dir);
  for (int k = 0; k < kViews; ++k) {
    const double angle = (k - 5.5) * 1.6, scale = 0.85 + 0.027 * k;
    cv::Mat m = cv::getRotationMatrix2D(
        cv::Point2f(static_cast<float>(gray.cols) / 2.0f, static_cast<float>(gray.rows) / 2.0f), angle, scale);
    m.at<double>(0, 2) += 3.0 * ((k * 7) % 5 - 2);
    m.at<double>(1, 2) += 3.0 * ((k * 3) % 5 - 2);
    cv::Mat view;
    cv::warpAffine(gray, view, m, gray.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    view.convertTo(view, -1, 0.8 + 0.03 * k, 10.0 - k);
    ft::Shape moved;
    for (int i = 0; i < ft::kShapePoints; ++i) {
      const cv::Point2f p = truth[i];
      moved[i] = {static_cast<float>(m.at<double>(0, 0) * p.x + m.at<double>(0, 1) * p.y + m.at<double>(0, 2)),
                  static_cast<float>(m.at<double>(1, 0) * p.x + m.at<double>(1, 1) * p.y + m.at<double>(1, 2))};
    }
    const std::string name = (dir / ("view_" + std::to_string(10 + k))).string();
    ASSERT_TRUE(cv::imwrite(name + ".png", view));
    ft::write_pts(name + ".pts", moved);
  }
}

class SdmTrainerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("facetrack_trainer_" + std::to_string(::getpid()));
    write_views(dir_);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static ft::TrainOptions small_options() {
    ft::TrainOptions o;
    o.data_dir = dir_.string();
    o.stages = 2;
    o.augment = 3;
    o.lambda = 1.0f;
    o.threads = 2;
    o.holdout_every = 4;  // 3 of the 12 views held out
    o.pca_dims = 8;
    o.rank = 10;
    o.cells = {4, 3};
    o.iods = {24, 32};
    return o;
  }

  // The model's bytes without the entries that differ between identical runs.
  static std::string bytes_without_clock(ft::SdmModel m) {
    m.set_meta("date", "");
    m.set_meta("train_seconds", "");
    return ft::serialize_model(m);
  }

  static fs::path dir_;
};

fs::path SdmTrainerTest::dir_;

TEST_F(SdmTrainerTest, SameSeedAndThreadsGiveTheSameModel) {
  ft::TrainReport first_report;
  ft::SdmModel first = ft::train_sdm(small_options(), &first_report);
  ft::SdmModel again = ft::train_sdm(small_options());
  EXPECT_EQ(bytes_without_clock(first), bytes_without_clock(again));
  ft::TrainOptions other = small_options();
  other.seed = 2;
  EXPECT_NE(bytes_without_clock(ft::train_sdm(other)), bytes_without_clock(first));
  EXPECT_EQ(first.stages.size(), 2u);
  EXPECT_EQ(first.meta("stages"), "2");
  EXPECT_EQ(first.meta("seed"), "1");
}

TEST_F(SdmTrainerTest, EveryStageLowersTheTrainingError) {
  ft::TrainReport report;
  ft::train_sdm(small_options(), &report);
  ASSERT_EQ(report.stage_train_nme.size(), 2u);
  EXPECT_LT(report.stage_train_nme[0], report.start_train_nme);
  EXPECT_LT(report.stage_train_nme[1], report.stage_train_nme[0]);
  EXPECT_EQ(report.holdout_faces, 3);
  EXPECT_GT(report.holdout_nme, 0.0f);
  EXPECT_LT(report.holdout_nme, 0.5f);  // the held-out views are views of a training face
}

TEST_F(SdmTrainerTest, AHeldOutOffsetHoldsOutOtherFaces) {
  ft::TrainOptions o = small_options();
  o.holdout_offset = 1;  // views 11, 15, 19 instead of 10, 14, 18
  ft::TrainReport report;
  ft::SdmModel fold = ft::train_sdm(o, &report);
  EXPECT_EQ(report.holdout_faces, 3);
  EXPECT_NE(fold.meta("holdout").find("faces 1, 1 + K"), std::string::npos) << fold.meta("holdout");
  EXPECT_NE(bytes_without_clock(fold), bytes_without_clock(ft::train_sdm(small_options())));
}

TEST_F(SdmTrainerTest, WebcamSizeCopiesAddStartsAndAreRecorded) {
  ft::TrainOptions o = small_options();
  std::vector<std::string> lines;
  o.log = [&](const std::string& line) { lines.push_back(line); };
  ft::TrainReport plain_report, small_report;
  ft::SdmModel plain = ft::train_sdm(o, &plain_report);
  o.small_starts = 2;
  o.small_iod_lo = 30.0f;
  o.small_iod_hi = 40.0f;  // the views span 70-110 px: every one is reduced
  lines.clear();
  ft::SdmModel small = ft::train_sdm(o, &small_report);
  bool logged = false;
  for (const auto& l : lines) logged = logged || l.find("18 webcam-size copies") != std::string::npos;
  EXPECT_TRUE(logged) << "9 training views and their mirrors, each reduced once";
  EXPECT_NE(small.meta("small_faces").find("30-40 px"), std::string::npos) << small.meta("small_faces");
  EXPECT_TRUE(plain.meta("small_faces").empty());
  EXPECT_NE(small_report.start_train_nme, plain_report.start_train_nme);
}

TEST_F(SdmTrainerTest, RootSiftIsUsedAndRecordedInEveryStage) {
  ft::TrainOptions o = small_options();
  o.descriptor_norm = ft::DescriptorNorm::kRootSift;
  ft::TrainReport report;
  ft::SdmModel root = ft::train_sdm(o, &report);
  ft::SdmModel back = ft::parse_model(ft::serialize_model(root), "root.ftlm");
  ASSERT_EQ(back.stages.size(), 2u);
  for (const auto& s : back.stages) EXPECT_EQ(s.norm, ft::DescriptorNorm::kRootSift);
  ft::SdmModel plain = ft::train_sdm(small_options());
  for (const auto& s : plain.stages) EXPECT_EQ(s.norm, ft::DescriptorNorm::kSift);
  EXPECT_NE(root.stages[0].pca_mean, plain.stages[0].pca_mean);  // trained on other features
  EXPECT_LT(report.holdout_nme, 0.5f);
}

TEST_F(SdmTrainerTest, TheShapePriorIsFittedRecordedAndUsedOnTheHeldOutFaces) {
  ft::TrainOptions o = small_options();
  o.shape_prior_noise = 0.02f;
  ft::TrainReport with_report, plain_report;
  ft::SdmModel with = ft::train_sdm(o, &with_report);
  ft::SdmModel plain = ft::train_sdm(small_options(), &plain_report);
  ASSERT_FALSE(with.shape_prior.empty());
  EXPECT_TRUE(plain.shape_prior.empty());
  EXPECT_NE(with.meta("shape_prior").find("noise 0.02"), std::string::npos) << with.meta("shape_prior");
  EXPECT_TRUE(plain.meta("shape_prior").empty());
  // The stages do not depend on the prior; only what the held-out faces are measured on does.
  EXPECT_EQ(with.stages.back().weights, plain.stages.back().weights);
  EXPECT_NE(with_report.holdout_nme, plain_report.holdout_nme);
  ft::SdmModel back = ft::parse_model(ft::serialize_model(with), "prior.ftlm");
  EXPECT_EQ(back.shape_prior.shrink(), with.shape_prior.shrink());
}

// --prior-every-stage: the stages after the first train on the prior's output,
// so they differ from the final-only model's; the first does not, and the
// model records where the prior applies.
TEST_F(SdmTrainerTest, APriorBetweenStagesChangesTheStagesAfterTheFirst) {
  ft::TrainOptions o = small_options();
  o.shape_prior_noise = 0.02f;
  ft::SdmModel final_only = ft::train_sdm(o);
  o.prior_every_stage = true;
  ft::SdmModel every = ft::train_sdm(o);
  ASSERT_GE(every.stages.size(), 2u);
  EXPECT_TRUE(every.prior_every_stage);
  EXPECT_FALSE(final_only.prior_every_stage);
  EXPECT_FALSE(every.meta("shape_prior_use").empty());
  EXPECT_EQ(every.stages.front().weights, final_only.stages.front().weights);
  EXPECT_NE(every.stages.back().weights, final_only.stages.back().weights);
  EXPECT_TRUE(ft::parse_model(ft::serialize_model(every), "every.ftlm").prior_every_stage);
}

// --train-restart: after the first stage the starts from a box begin again from
// the reference aligned to their shape, as detection mode's restart does, so the
// first stage is the same and the later ones differ; the log says how many were
// restarted, the model records it, and the held-out faces are measured.
TEST_F(SdmTrainerTest, TrainRestartRestartsTheBoxStartsAfterTheFirstStage) {
  ft::TrainOptions o = small_options();
  ft::TrainReport plain_report, restart_report;
  const ft::SdmModel plain = ft::train_sdm(o, &plain_report);
  o.train_restart = true;
  std::vector<std::string> lines;
  o.log = [&](const std::string& line) { lines.push_back(line); };
  const ft::SdmModel restarted = ft::train_sdm(o, &restart_report);
  ASSERT_EQ(restarted.stages.size(), 2u);
  EXPECT_EQ(restarted.stages.front().weights, plain.stages.front().weights);
  EXPECT_NE(restarted.stages.back().weights, plain.stages.back().weights);
  EXPECT_FALSE(restarted.meta("train_restart").empty());
  EXPECT_TRUE(plain.meta("train_restart").empty());
  const bool logged = std::any_of(lines.begin(), lines.end(), [](const std::string& l) {
    return l.find("restarted after stage 1") != std::string::npos;
  });
  EXPECT_TRUE(logged);
  EXPECT_LT(restart_report.stage_train_nme.back(), 0.5f);
  EXPECT_GT(restart_report.holdout_nme, 0.0f);
  EXPECT_LT(restart_report.holdout_nme, 0.5f);
}

// --photometric: a share of the starts sees a webcam look. The starts are the
// same (their random stream is separate), so the first stage's training error
// at the start is too, while the stages differ; the log counts the jittered
// starts and the model records the share.
TEST_F(SdmTrainerTest, PhotometricJitterChangesTheStagesNotTheStarts) {
  ft::TrainOptions o = small_options();
  ft::TrainReport plain_report, jitter_report;
  const ft::SdmModel plain = ft::train_sdm(o, &plain_report);
  o.photometric_share = 0.5f;
  std::vector<std::string> lines;
  o.log = [&](const std::string& line) { lines.push_back(line); };
  const ft::SdmModel jittered = ft::train_sdm(o, &jitter_report);
  EXPECT_EQ(jitter_report.start_train_nme, plain_report.start_train_nme);
  EXPECT_NE(jittered.stages.front().weights, plain.stages.front().weights);
  EXPECT_NE(jittered.meta("photometric").find("0.5 of the starts"), std::string::npos) << jittered.meta("photometric");
  EXPECT_TRUE(plain.meta("photometric").empty());
  const bool counted = std::any_of(lines.begin(), lines.end(), [](const std::string& l) {
    return l.find("starts with a webcam look") != std::string::npos && l.rfind("0 of", 0) != 0;
  });
  EXPECT_TRUE(counted);
  EXPECT_LT(jitter_report.holdout_nme, 0.5f);
  EXPECT_EQ(bytes_without_clock(ft::train_sdm(o)), bytes_without_clock(jittered));  // still deterministic
}

// --lead-points: a detection lead on those points, trained on the first stage's
// starts without moving them, so the cascade is the same as without; recorded,
// saved and loaded with the model, and deterministic.
TEST_F(SdmTrainerTest, TheDetectionLeadIsTrainedBesideTheCascade) {
  ft::TrainOptions o = small_options();
  const ft::SdmModel plain = ft::train_sdm(o);
  o.lead_points = {8, 30, 36, 39, 42, 45, 48, 54};
  o.lead_iod = 16.0f;
  o.lead_cell = 2;
  std::vector<std::string> lines;
  o.log = [&](const std::string& line) { lines.push_back(line); };
  const ft::SdmModel led = ft::train_sdm(o);
  EXPECT_FALSE(plain.lead.has_value());
  ASSERT_TRUE(led.lead.has_value());
  EXPECT_EQ(led.lead->points, o.lead_points);
  EXPECT_EQ(led.lead->cell, 2);
  EXPECT_EQ(led.lead->feature_size(), 8 * o.pca_dims);
  EXPECT_LT(led.lead->frame.canvas_width, plain.stages.front().frame.canvas_width);  // 16 px against 24 between the eyes
  ASSERT_EQ(led.stages.size(), plain.stages.size());
  for (size_t t = 0; t < led.stages.size(); ++t) EXPECT_EQ(led.stages[t].weights, plain.stages[t].weights) << t;
  EXPECT_NE(led.meta("detection_lead").find("points 8,30,36,39,42,45,48,54"), std::string::npos)
      << led.meta("detection_lead");
  const bool logged = std::any_of(lines.begin(), lines.end(), [](const std::string& l) {
    return l.find("placed by the detection lead") != std::string::npos;
  });
  EXPECT_TRUE(logged);
  const ft::SdmModel loaded = ft::parse_model(ft::serialize_model(led), "lead.ftlm");
  ASSERT_TRUE(loaded.lead.has_value());
  EXPECT_EQ(loaded.lead->points, o.lead_points);
  EXPECT_EQ(loaded.lead->weights, led.lead->weights);
  EXPECT_EQ(bytes_without_clock(ft::train_sdm(o)), bytes_without_clock(led));
}

// --shut-eye-starts: more starts only on faces whose annotation shows a shut
// eye. The test views' eyes are open, so the model is the same as without;
// with one view's lids closed in its .pts, the stages change.
TEST_F(SdmTrainerTest, ShutEyeStartsGoOnlyToFacesWithAShutEye) {
  ft::TrainOptions o = small_options();
  const ft::SdmModel plain = ft::train_sdm(o);
  o.shut_eye_starts = 6;
  const ft::SdmModel open_eyes = ft::train_sdm(o);
  EXPECT_EQ(open_eyes.stages.back().weights, plain.stages.back().weights);

  const fs::path edited = dir_.parent_path() / (dir_.filename().string() + "_shut");
  fs::remove_all(edited);
  fs::copy(dir_, edited);
  const std::string pts = (edited / "view_11.pts").string();
  ft::Shape shut = ft::read_pts(pts);
  for (const auto& eye : ft::kEyes)
    for (const auto& pair : eye.lids) shut[pair[0]] = shut[pair[1]] = 0.5f * (shut[pair[0]] + shut[pair[1]]);
  ft::write_pts(pts, shut);
  o.data_dir = edited.string();
  const ft::SdmModel with_starts = ft::train_sdm(o);
  o.shut_eye_starts = 0;
  const ft::SdmModel without = ft::train_sdm(o);
  fs::remove_all(edited);
  EXPECT_NE(with_starts.stages.back().weights, without.stages.back().weights);
  EXPECT_FALSE(with_starts.meta("shut_eye_starts").empty());
  EXPECT_TRUE(without.meta("shut_eye_starts").empty());
  // For the lids only: a third model, and the metadata says so.
  o.shut_eye_starts = 6;
  o.shut_eye_lids_only = true;
  o.data_dir = dir_.string();
  EXPECT_EQ(ft::train_sdm(o).stages.back().weights, plain.stages.back().weights);  // no shut eye: no extra starts
  fs::copy(dir_, edited);
  ft::write_pts(pts, shut);
  o.data_dir = edited.string();
  const ft::SdmModel lids_only = ft::train_sdm(o);
  fs::remove_all(edited);
  EXPECT_NE(lids_only.stages.back().weights, with_starts.stages.back().weights);
  EXPECT_NE(lids_only.stages.back().weights, without.stages.back().weights);
  EXPECT_NE(lids_only.meta("shut_eye_starts").find("lid points"), std::string::npos) << lids_only.meta("shut_eye_starts");
}

TEST_F(SdmTrainerTest, RefusesBadOptionsBeforeReadingAnything) {
  auto status_of = [](const ft::TrainOptions& o) {
    try {
      ft::train_sdm(o);
    } catch (const ft::Error& e) {
      return e.status();
    }
    return ft::Status::kOk;
  };
  auto with = [&](auto change) {
    ft::TrainOptions o = small_options();
    o.data_dir = "/nonexistent";  // an option error must come first
    change(o);
    return status_of(o);
  };
  EXPECT_EQ(with([](ft::TrainOptions& o) { o.stages = 0; }), ft::Status::kInvalidArgument);
  EXPECT_EQ(with([](ft::TrainOptions& o) { o.rank = 137; }), ft::Status::kInvalidArgument);
  EXPECT_EQ(with([](ft::TrainOptions& o) { o.shape_prior_noise = -0.01f; }), ft::Status::kInvalidArgument);
  EXPECT_EQ(with([](ft::TrainOptions& o) { o.shape_prior_noise = NAN; }), ft::Status::kInvalidArgument);
  EXPECT_EQ(with([](ft::TrainOptions& o) { o.prior_every_stage = true; }), ft::Status::kInvalidArgument);  // no prior
  EXPECT_EQ(with([](ft::TrainOptions& o) { o.small_starts = -1; }), ft::Status::kInvalidArgument);
  EXPECT_EQ(with([](ft::TrainOptions& o) { o.photometric_share = 1.5f; }), ft::Status::kInvalidArgument);
  EXPECT_EQ(with([](ft::TrainOptions& o) { o.photometric_share = NAN; }), ft::Status::kInvalidArgument);
  EXPECT_EQ(with([](ft::TrainOptions& o) { o.shut_eye_starts = -1; }), ft::Status::kInvalidArgument);
  EXPECT_EQ(with([](ft::TrainOptions& o) { o.shut_eye_lids_only = true; }), ft::Status::kInvalidArgument);  // no K
  EXPECT_EQ(with([](ft::TrainOptions& o) { o.small_iod_hi = 20.0f; }), ft::Status::kInvalidArgument);
  EXPECT_EQ(with([](ft::TrainOptions& o) { o.iods = {24}; }), ft::Status::kInvalidArgument);
  EXPECT_EQ(with([](ft::TrainOptions& o) { o.lead_points = {30, 8}; }), ft::Status::kInvalidArgument);  // not ascending
  EXPECT_EQ(with([](ft::TrainOptions& o) { o.lead_points = {8, 68}; }), ft::Status::kInvalidArgument);
  EXPECT_EQ(with([](ft::TrainOptions& o) { o.lead_iod = 4.0f; }), ft::Status::kInvalidArgument);
  EXPECT_EQ(with([](ft::TrainOptions& o) { o.lead_cell = 0; }), ft::Status::kInvalidArgument);
  EXPECT_EQ(with([](ft::TrainOptions& o) { o.holdout_offset = 4; }), ft::Status::kInvalidArgument);  // every 4th
  EXPECT_EQ(with([](ft::TrainOptions& o) { o.holdout_offset = -1; }), ft::Status::kInvalidArgument);
  EXPECT_EQ(with([](ft::TrainOptions& o) {
              o.holdout_every = 0;
              o.holdout_offset = 1;
            }),
            ft::Status::kInvalidArgument);
  EXPECT_EQ(with([](ft::TrainOptions&) {}), ft::Status::kNotFound);
}

TEST_F(SdmTrainerTest, NamesAnUnreadableImageOrAMalformedPtsFile) {
  const fs::path bad = dir_.parent_path() / (dir_.filename().string() + "_bad");
  fs::remove_all(bad);
  fs::copy(dir_, bad);
  auto message_of = [&]() -> std::string {
    ft::TrainOptions o = small_options();
    o.data_dir = bad.string();
    try {
      ft::train_sdm(o);
    } catch (const ft::Error& e) {
      return e.what();
    }
    return "";
  };
  std::ofstream(bad / "view_15.png", std::ios::trunc) << "not a png";
  EXPECT_NE(message_of().find("view_15.png"), std::string::npos);
  fs::copy_file(dir_ / "view_15.png", bad / "view_15.png", fs::copy_options::overwrite_existing);
  std::ofstream(bad / "view_17.pts", std::ios::trunc) << "version: 1\nn_points: 3\n{\n1 2\n3 4\n5 6\n}\n";
  EXPECT_NE(message_of().find("view_17.pts"), std::string::npos);
  fs::remove_all(bad);
}

}  // namespace

namespace {

// --cnn-detector: the box -> shape mapping is fitted to the CNN face detector's
// boxes and the model names that detector; a missing CNN model is refused.
TEST_F(SdmTrainerTest, TheBoxMappingCanBeFittedToTheCnnDetector) {
  ft::TrainOptions o = small_options();
  o.cnn_detector = std::string(FT_SOURCE_DIR) + "/models/face_detector_mnv3.onnx";
  std::vector<std::string> lines;
  o.log = [&](const std::string& line) { lines.push_back(line); };
  ft::SdmModel cnn = ft::train_sdm(o);
  EXPECT_EQ(cnn.detector_cascade, "face_detector_mnv3.onnx");
  EXPECT_TRUE(ft::is_cnn_detector_name(cnn.detector_cascade));
  bool found_line = false;
  for (const auto& l : lines) found_line |= l.find("detector face_detector_mnv3.onnx: found the face on") == 0;
  EXPECT_TRUE(found_line);
  ft::SdmModel cascade = ft::train_sdm(small_options());
  EXPECT_FALSE(ft::is_cnn_detector_name(cascade.detector_cascade));
  EXPECT_NE(ft::serialize_model(cnn), ft::serialize_model(cascade));  // another detector, another mapping
  o.cnn_detector = "/nonexistent/detector.onnx";
  EXPECT_THROW(ft::train_sdm(o), ft::Error);
}

}  // namespace

// The region cache (TrainOptions::region_cache_mb) changes the time and the memory,
// never the weights: no cache, a budget too small for every region, and one that keeps
// them all give the same model, with the webcam look and the box restarts (whose
// regions are prepared again around their new shapes) in play.
TEST_F(SdmTrainerTest, TheRegionCacheDoesNotChangeTheModel) {
  ft::TrainOptions o = small_options();
  o.photometric_share = 0.5f;
  o.train_restart = true;
  o.region_cache_mb = 0;
  const std::string none = bytes_without_clock(ft::train_sdm(o));
  o.region_cache_mb = 1;
  const std::string some = bytes_without_clock(ft::train_sdm(o));
  o.region_cache_mb = 4096;
  const std::string all = bytes_without_clock(ft::train_sdm(o));
  EXPECT_EQ(none, some);
  EXPECT_EQ(none, all);
}

// TrainOptions::confidence_skip: faces whose name holds the text train the cascade but
// not the confidence classifier. A text no face holds changes nothing; one that names
// some of the views leaves every stage's weights as they were and changes the classifier.
TEST_F(SdmTrainerTest, SkippedFacesTrainTheCascadeButNotTheClassifier) {
  const ft::SdmModel plain = ft::train_sdm(small_options());
  ft::TrainOptions o = small_options();
  o.confidence_skip = "no_such_face";
  EXPECT_EQ(bytes_without_clock(ft::train_sdm(o)), bytes_without_clock(plain));
  o.confidence_skip = "view_1";  // view_10 .. view_19: 10 of the 12 views
  const ft::SdmModel skipped = ft::train_sdm(o);
  ASSERT_EQ(skipped.stages.size(), plain.stages.size());
  for (size_t t = 0; t < plain.stages.size(); ++t) {
    EXPECT_TRUE(skipped.stages[t].weights == plain.stages[t].weights) << "stage " << t;
    EXPECT_TRUE(skipped.stages[t].bias == plain.stages[t].bias) << "stage " << t;
  }
  EXPECT_FALSE(skipped.confidence.weights == plain.confidence.weights) << "the classifier learns from fewer faces";
}

// TrainOptions::outline_skip: faces whose name holds the text train the inner points
// only. A text no face holds changes nothing. One that names some views leaves the
// first stage's updates of the inner points as they were (the same starts, the same
// joint fit) and fits the jaw and brows (0-26) without those views' starts.
TEST_F(SdmTrainerTest, SkippedOutlineFacesTrainTheInnerPointsOnly) {
  const ft::SdmModel plain = ft::train_sdm(small_options());
  ft::TrainOptions o = small_options();
  o.outline_skip = "no_such_face";
  EXPECT_EQ(bytes_without_clock(ft::train_sdm(o)), bytes_without_clock(plain));
  o.outline_skip = "view_1";  // view_10 .. view_19: 10 of the 12 views
  const ft::SdmModel skipped = ft::train_sdm(o);
  ASSERT_EQ(skipped.stages.size(), plain.stages.size());
  const Eigen::VectorXf& a = plain.stages[0].bias;
  const Eigen::VectorXf& b = skipped.stages[0].bias;
  ASSERT_EQ(a.size(), 136);
  ASSERT_EQ(b.size(), 136);
  EXPECT_TRUE(a.tail(136 - 54) == b.tail(136 - 54)) << "the inner points' updates are the joint fit's";
  EXPECT_GT((a.head(54) - b.head(54)).cwiseAbs().maxCoeff(), 1e-4f) << "the outline is fitted without the named views";
  EXPECT_NE(skipped.meta("outline_skip").find("view_1"), std::string::npos);
}

// TrainOptions::weighted_faces: the named faces' starts weigh weighted_faces_weight in the
// stages' regressions. A weight of 1, or a text no face holds, trains the same model byte
// for byte; a weight of 0.5 on some views moves every stage's fit and says so in the metadata;
// a weight that is not positive is refused.
TEST_F(SdmTrainerTest, WeightedFacesCountByTheirWeight) {
  const std::string plain = bytes_without_clock(ft::train_sdm(small_options()));
  ft::TrainOptions o = small_options();
  o.weighted_faces = "no_such_face";
  o.weighted_faces_weight = 0.5f;
  EXPECT_EQ(bytes_without_clock(ft::train_sdm(o)), plain);
  o.weighted_faces = "view_1";
  o.weighted_faces_weight = 1.0f;
  EXPECT_EQ(bytes_without_clock(ft::train_sdm(o)), plain);
  o.weighted_faces_weight = 0.5f;
  const ft::SdmModel weighted = ft::train_sdm(o);
  const ft::SdmModel unweighted = ft::train_sdm(small_options());
  ASSERT_EQ(weighted.stages.size(), unweighted.stages.size());
  EXPECT_FALSE(weighted.stages[0].bias == unweighted.stages[0].bias) << "the named views count half";
  EXPECT_NE(weighted.meta("weighted_faces").find("weigh 0.5"), std::string::npos);
  o.weighted_faces_weight = 0.0f;
  EXPECT_THROW(ft::train_sdm(o), ft::Error);
}

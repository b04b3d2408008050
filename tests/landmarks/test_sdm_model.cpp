// The .ftlm model file: round trip, and every refusal the loader promises.
#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "common/error.h"
#include "landmarks/sdm_model.h"

namespace {

ft::SdmModel small_model() {
  std::mt19937 rng(7);
  std::normal_distribution<float> g(0.0f, 1.0f);
  ft::SdmModel m;
  m.set_meta("train_data", "unit test");
  m.set_meta("stages", "2");
  m.frame.canvas_width = 100;
  m.frame.canvas_height = 110;
  for (int i = 0; i < ft::kShapePoints; ++i) {
    m.frame.reference[i] = {g(rng) * 10 + 50, g(rng) * 10 + 55};
    m.box_shape[i] = {g(rng) * 0.1f + 0.5f, g(rng) * 0.1f + 0.5f};
    m.residual_std_iod[i] = 0.01f * static_cast<float>(i + 1);
  }
  m.detector_cascade = "haarcascade_frontalface_alt2.xml";
  m.detector_min_face_px = 48;
  for (int t = 0; t < 2; ++t) {
    ft::SdmStage s;
    s.cell = 5 - t;
    s.norm = t == 0 ? ft::DescriptorNorm::kSift : ft::DescriptorNorm::kRootSift;
    s.frame = m.frame;
    s.frame.canvas_width = 60 + t;
    s.pca_mean = Eigen::VectorXf::Random(ft::kDescriptorSize);
    s.pca_basis = decltype(s.pca_basis)::Random(ft::kDescriptorSize, 6);
    s.weights = decltype(s.weights)::Random(ft::kShapePoints * 6, 5);
    s.out_basis = decltype(s.out_basis)::Random(5, 2 * ft::kShapePoints);
    s.bias = Eigen::VectorXf::Random(2 * ft::kShapePoints);
    m.stages.push_back(s);
  }
  m.confidence.weights = Eigen::VectorXf::Random(ft::kShapePoints * 6);
  m.confidence.bias = 0.25f;
  m.confidence.logistic_a = 3.0f;
  m.confidence.logistic_b = -1.0f;
  return m;
}

ft::Status status_of(const std::string& bytes, std::string* message = nullptr) {
  try {
    ft::parse_model(bytes, "test.ftlm");
  } catch (const ft::Error& e) {
    if (message) *message = e.what();
    return e.status();
  }
  return ft::Status::kOk;
}

// Rewrites the header checksum so a payload edit reaches the payload parser.
void fix_checksum(std::string& bytes) {
  uint64_t sum = ft::fnv1a64(bytes.data() + 24, bytes.size() - 24);
  std::memcpy(&bytes[16], &sum, 8);
}

TEST(SdmModel, RoundTripKeepsEveryField) {
  ft::SdmModel m = small_model();
  ft::SdmModel back = ft::parse_model(ft::serialize_model(m), "mem");
  EXPECT_EQ(back.meta("train_data"), "unit test");
  EXPECT_EQ(back.frame.canvas_width, 100);
  EXPECT_EQ(back.frame.canvas_height, 110);
  EXPECT_EQ(back.detector_cascade, m.detector_cascade);
  EXPECT_EQ(back.detector_min_face_px, 48);
  ASSERT_EQ(back.stages.size(), 2u);
  for (size_t t = 0; t < 2; ++t) {
    EXPECT_EQ(back.stages[t].cell, m.stages[t].cell);
    EXPECT_EQ(back.stages[t].norm, m.stages[t].norm);
    EXPECT_EQ(back.stages[t].frame.canvas_width, 60 + static_cast<int>(t));
    EXPECT_EQ(back.stages[t].pca_basis, m.stages[t].pca_basis);
    EXPECT_EQ(back.stages[t].weights, m.stages[t].weights);
    // The half-float copy the AVX2 update streams: every weight, within half rounding.
    ASSERT_EQ(back.stages[t].weights_half.size(), static_cast<size_t>(m.stages[t].weights.size()));
    cv::Mat halves(1, static_cast<int>(back.stages[t].weights_half.size()), CV_16F, back.stages[t].weights_half.data());
    cv::Mat floats;
    halves.convertTo(floats, CV_32F);
    for (int i = 0; i < floats.cols; ++i)
      ASSERT_NEAR(floats.at<float>(i), back.stages[t].weights.data()[i], 1e-3f) << "weight " << i;
    EXPECT_EQ(back.stages[t].out_basis, m.stages[t].out_basis);
    EXPECT_EQ(back.stages[t].bias, m.stages[t].bias);
    EXPECT_EQ(back.stages[t].pca_mean, m.stages[t].pca_mean);
    // The mean's projection is derived on load, not stored.
    ASSERT_EQ(back.stages[t].pca_offset.size(), back.stages[t].dims());
    EXPECT_LT((back.stages[t].pca_offset.transpose() - m.stages[t].pca_mean.transpose() * m.stages[t].pca_basis)
                  .cwiseAbs()
                  .maxCoeff(),
              1e-3f);
  }
  EXPECT_EQ(back.confidence.weights, m.confidence.weights);
  EXPECT_EQ(back.confidence.logistic_a, 3.0f);
  EXPECT_EQ(back.residual_std_iod, m.residual_std_iod);
  for (int i = 0; i < ft::kShapePoints; ++i) EXPECT_EQ(back.frame.reference[i], m.frame.reference[i]);
}

TEST(SdmModel, ReadsVersionOneFiles) {
  // Version 1 had no per-stage descriptor normalisation: every stage is kSift.
  ft::SdmModel m = small_model();
  m.stages[1].norm = ft::DescriptorNorm::kSift;
  std::string v1 = ft::serialize_model(m, 1);
  uint32_t version;
  std::memcpy(&version, &v1[4], 4);
  EXPECT_EQ(version, 1u);
  EXPECT_EQ(v1.size() + 4 * m.stages.size(), ft::serialize_model(m, 2).size());
  ft::SdmModel back = ft::parse_model(v1, "v1.ftlm");
  ASSERT_EQ(back.stages.size(), 2u);
  for (const auto& s : back.stages) EXPECT_EQ(s.norm, ft::DescriptorNorm::kSift);
  EXPECT_EQ(back.stages[1].weights, m.stages[1].weights);
}

TEST(SdmModel, RefusesToWriteWhatAFormatCannotHold) {
  ft::SdmModel m = small_model();  // stage 2 is kRootSift
  for (uint32_t version : {1u, 0u, ft::kModelVersion + 1}) {
    try {
      ft::serialize_model(m, version);
      ADD_FAILURE() << "wrote version " << version;
    } catch (const ft::Error& e) {
      EXPECT_EQ(e.status(), ft::Status::kUnsupported) << e.what();
    }
  }
}

ft::ShapePrior small_prior() {
  std::mt19937 rng(3);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::vector<ft::Shape> shapes(20);
  for (auto& s : shapes)
    for (int i = 0; i < ft::kShapePoints; ++i) s[i] = {10.0f * static_cast<float>(i % 9) + g(rng), 7.0f * static_cast<float>(i / 9) + g(rng)};
  return ft::ShapePrior::fit(shapes, 0.02f);
}

TEST(SdmModel, RoundTripKeepsTheShapePrior) {
  ft::SdmModel m = small_model();
  m.shape_prior = small_prior();
  ft::SdmModel back = ft::parse_model(ft::serialize_model(m), "mem");
  ASSERT_FALSE(back.shape_prior.empty());
  EXPECT_EQ(back.shape_prior.mean(), m.shape_prior.mean());
  EXPECT_EQ(back.shape_prior.modes(), m.shape_prior.modes());
  EXPECT_EQ(back.shape_prior.shrink(), m.shape_prior.shrink());
  const ft::Shape probe = m.frame.reference;
  const ft::Shape a = m.shape_prior.apply(probe), b = back.shape_prior.apply(probe);
  for (int i = 0; i < ft::kShapePoints; ++i) EXPECT_EQ(a[i], b[i]);
  // Without a prior the file says so, and an older format reads as none.
  EXPECT_TRUE(ft::parse_model(ft::serialize_model(small_model()), "mem").shape_prior.empty());
  EXPECT_TRUE(ft::parse_model(ft::serialize_model(small_model(), 2), "v2").shape_prior.empty());
  try {
    ft::serialize_model(m, 2);
    ADD_FAILURE() << "wrote a shape prior in version 2";
  } catch (const ft::Error& e) {
    EXPECT_EQ(e.status(), ft::Status::kUnsupported) << e.what();
  }
}

TEST(SdmModel, RoundTripKeepsWhereThePriorApplies) {
  ft::SdmModel m = small_model();
  m.shape_prior = small_prior();
  EXPECT_FALSE(ft::parse_model(ft::serialize_model(m), "mem").prior_every_stage);
  m.prior_every_stage = true;
  EXPECT_TRUE(ft::parse_model(ft::serialize_model(m), "mem").prior_every_stage);
  // Version 3 holds a prior but not this: refused, and its files read as final-shape only.
  try {
    ft::serialize_model(m, 3);
    ADD_FAILURE() << "wrote a prior between stages in version 3";
  } catch (const ft::Error& e) {
    EXPECT_EQ(e.status(), ft::Status::kUnsupported) << e.what();
  }
  m.prior_every_stage = false;
  ft::SdmModel v3 = ft::parse_model(ft::serialize_model(m, 3), "v3");
  EXPECT_FALSE(v3.shape_prior.empty());
  EXPECT_FALSE(v3.prior_every_stage);
}

// A detection lead: a stage on a few points (version 5).
ft::SdmStage small_lead(std::vector<int> points) {
  ft::SdmStage lead = small_model().stages[0];
  lead.points = std::move(points);
  lead.frame.canvas_width = 40;
  lead.weights = decltype(lead.weights)::Random(lead.point_count() * lead.dims(), lead.rank());
  return lead;
}

TEST(SdmModel, RoundTripKeepsTheDetectionLead) {
  ft::SdmModel m = small_model();
  EXPECT_FALSE(ft::parse_model(ft::serialize_model(m), "mem").lead.has_value());
  m.lead = small_lead({8, 30, 36, 45});
  ft::SdmModel back = ft::parse_model(ft::serialize_model(m), "mem");
  ASSERT_TRUE(back.lead.has_value());
  EXPECT_EQ(back.lead->points, m.lead->points);
  EXPECT_EQ(back.lead->feature_size(), 4 * m.lead->dims());
  EXPECT_EQ(back.lead->weights, m.lead->weights);
  EXPECT_EQ(back.lead->frame.canvas_width, 40);
  EXPECT_EQ(back.lead->weights_half.size(), static_cast<size_t>(back.lead->weights.size()));
  // Version 4 cannot hold one: refused, and its files read as none.
  try {
    ft::serialize_model(m, 4);
    ADD_FAILURE() << "wrote a detection lead in version 4";
  } catch (const ft::Error& e) {
    EXPECT_EQ(e.status(), ft::Status::kUnsupported) << e.what();
  }
  EXPECT_FALSE(ft::parse_model(ft::serialize_model(small_model(), 4), "v4").lead.has_value());
}

TEST(SdmModel, RefusesADetectionLeadWithPointsOutOfOrderOrRange) {
  for (const std::vector<int>& points : {std::vector<int>{30, 8}, std::vector<int>{8, 8}, std::vector<int>{8, 68}}) {
    ft::SdmModel m = small_model();
    m.lead = small_lead(points);
    std::string message;
    EXPECT_EQ(status_of(ft::serialize_model(m), &message), ft::Status::kBadModel) << points[0] << "," << points[1];
    EXPECT_NE(message.find("detection lead point"), std::string::npos) << message;
  }
  // A lead flag other than 0 or 1 (the last u32 of a file without a lead).
  {
    std::string bytes = ft::serialize_model(small_model());
    const uint32_t two = 2;
    std::memcpy(&bytes[bytes.size() - sizeof(uint32_t)], &two, sizeof(two));
    fix_checksum(bytes);
    std::string message;
    EXPECT_EQ(status_of(bytes, &message), ft::Status::kBadModel);
    EXPECT_NE(message.find("detection lead"), std::string::npos) << message;
  }
  // A cascade stage always describes every point.
  ft::SdmModel m = small_model();
  m.stages[0] = small_lead({8, 30});
  try {
    ft::serialize_model(m);
    ADD_FAILURE() << "wrote a cascade stage on two points";
  } catch (const ft::Error& e) {
    EXPECT_EQ(e.status(), ft::Status::kInvalidArgument) << e.what();
  }
}

TEST(SdmModel, RefusesAPriorBetweenStagesWithoutAPrior) {
  ft::SdmModel m = small_model();
  m.prior_every_stage = true;
  try {
    ft::serialize_model(m);
    ADD_FAILURE() << "wrote a prior between stages without a prior";
  } catch (const ft::Error& e) {
    EXPECT_EQ(e.status(), ft::Status::kInvalidArgument) << e.what();
  }
  // A file that says so anyway (the u32 before the detection lead's set to 1),
  // and one with an unknown value (2).
  for (uint32_t use : {1u, 2u}) {
    std::string bytes = ft::serialize_model(small_model());
    std::memcpy(&bytes[bytes.size() - 2 * sizeof(uint32_t)], &use, sizeof(use));
    fix_checksum(bytes);
    std::string msg;
    EXPECT_EQ(status_of(bytes, &msg), ft::Status::kBadModel) << use;
    EXPECT_NE(msg.find("prior"), std::string::npos) << msg;
  }
}

TEST(SdmModel, RefusesAShapePriorWithShrinkFactorsOutsideZeroToOne) {
  ft::SdmModel m = small_model();
  ft::ShapePrior p = small_prior();
  Eigen::VectorXf shrink = p.shrink();
  shrink[3] = 1.5f;
  m.shape_prior = p;
  std::string bytes = ft::serialize_model(m);
  // The shrink factors are the payload's last floats, before the u32 of where
  // the prior applies: overwrite the fourth.
  const size_t at = bytes.size() - sizeof(uint32_t) - sizeof(float) * static_cast<size_t>(shrink.size() - 3);
  std::memcpy(&bytes[at], &shrink[3], sizeof(float));
  fix_checksum(bytes);
  std::string msg;
  EXPECT_EQ(status_of(bytes, &msg), ft::Status::kBadModel);
  EXPECT_NE(msg.find("shape prior"), std::string::npos) << msg;
}

TEST(SdmModel, RefusesAnUnknownDescriptorNormalisation) {
  ft::SdmModel m = small_model();
  m.stages[0].norm = static_cast<ft::DescriptorNorm>(7);
  std::string msg;
  EXPECT_EQ(status_of(ft::serialize_model(m), &msg), ft::Status::kBadModel);
  EXPECT_NE(msg.find("descriptor normalisation = 7"), std::string::npos) << msg;
}

TEST(SdmModel, SaveAndLoadThroughAFile) {
  std::string path = (std::filesystem::temp_directory_path() / "ft_test_model.ftlm").string();
  ft::save_model(small_model(), path);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  EXPECT_EQ(ft::load_model(path).stages.size(), 2u);
  std::filesystem::remove(path);
}

TEST(SdmModel, RefusesMissingFile) {
  try {
    ft::load_model("/nonexistent/model.ftlm");
    FAIL() << "loaded a missing file";
  } catch (const ft::Error& e) {
    EXPECT_EQ(e.status(), ft::Status::kNotFound);
    EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos);
  }
}

TEST(SdmModel, RefusesTruncatedFiles) {
  std::string bytes = ft::serialize_model(small_model());
  for (size_t cut : {size_t{0}, size_t{3}, size_t{23}, size_t{24}, bytes.size() / 2, bytes.size() - 1}) {
    std::string msg;
    EXPECT_EQ(status_of(bytes.substr(0, cut), &msg), ft::Status::kBadModel) << "cut at " << cut;
    EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
  }
}

TEST(SdmModel, RefusesWrongMagic) {
  std::string bytes = ft::serialize_model(small_model());
  bytes[0] = 'X';
  std::string msg;
  EXPECT_EQ(status_of(bytes, &msg), ft::Status::kBadModel);
  EXPECT_NE(msg.find("magic"), std::string::npos) << msg;
}

TEST(SdmModel, RefusesUnknownVersion) {
  std::string bytes = ft::serialize_model(small_model());
  uint32_t v = ft::kModelVersion + 1;
  std::memcpy(&bytes[4], &v, 4);
  std::string msg;
  EXPECT_EQ(status_of(bytes, &msg), ft::Status::kBadModel);
  EXPECT_NE(msg.find("version " + std::to_string(v)), std::string::npos) << msg;
}

TEST(SdmModel, RefusesBadChecksum) {
  std::string bytes = ft::serialize_model(small_model());
  bytes[bytes.size() / 2] ^= 0x40;
  std::string msg;
  EXPECT_EQ(status_of(bytes, &msg), ft::Status::kBadModel);
  EXPECT_NE(msg.find("checksum"), std::string::npos) << msg;
}

TEST(SdmModel, RefusesWeightsBeyondTheHalfFloatRange) {
  ft::SdmModel m = small_model();
  m.stages[1].weights(3, 2) = 7.0e4f;  // finite, but no half float holds it
  std::string msg;
  EXPECT_EQ(status_of(ft::serialize_model(m), &msg), ft::Status::kBadModel);
  EXPECT_NE(msg.find("half-float range"), std::string::npos) << msg;
  EXPECT_NE(msg.find("test.ftlm"), std::string::npos) << msg;
}

TEST(SdmModel, RefusesInconsistentPayloadEvenWithAValidChecksum) {
  ft::SdmModel m = small_model();
  m.stages[0].bias(3) = std::numeric_limits<float>::quiet_NaN();
  std::string msg;
  EXPECT_EQ(status_of(ft::serialize_model(m), &msg), ft::Status::kBadModel);
  EXPECT_NE(msg.find("non-finite"), std::string::npos) << msg;

  std::string bytes = ft::serialize_model(small_model());
  bytes += "junk";
  uint64_t size = bytes.size() - 24;
  std::memcpy(&bytes[8], &size, 8);
  fix_checksum(bytes);
  EXPECT_EQ(status_of(bytes, &msg), ft::Status::kBadModel);
  EXPECT_NE(msg.find("after the last section"), std::string::npos) << msg;
}

TEST(SdmModel, ShippedModelLoadsAndIsSmall) {
  std::string path = std::string(FT_SOURCE_DIR) + "/models/" + ft::kDefaultLandmarkModel;
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  EXPECT_LE(std::filesystem::file_size(path), 12u << 20);
  ft::SdmModel m = ft::load_model(path);
  // The paper uses 4-5 stages; 3 at a finer canvas matched 4-5 coarser ones on
  // the held-out faces (docs/landmarks.md). Fewer would be a different method.
  EXPECT_GE(m.stages.size(), 3u);
  EXPECT_NE(m.meta("command").find("train"), std::string::npos);
  EXPECT_NE(m.meta("train_data").find("faces300w/train"), std::string::npos);
  for (float s : m.residual_std_iod) {
    EXPECT_GT(s, 0.0f);
    EXPECT_LT(s, 0.2f);
  }
}

}  // namespace

// Unit tests of src/output's encoders and URL parser, and src/blendshapes'
// mapping, byte by byte against the specifications (OSC 1.0, opentrack's six
// doubles, OpenSeeFace's packet layout).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "blendshapes/blendshape_estimator.h"
#include "common/error.h"
#include "output/osc_writer.h"
#include "output/packets.h"
#include "output/sender_url.h"
#include "output/unity_pose.h"

namespace ft {
namespace {

TrackState tracked_state(float yaw_deg = 0) {
  TrackState s;
  s.tracking = Tracking::kTracking;
  s.shape_registered = true;
  s.confidence = 0.9f;
  s.timestamp_us = 1000000;
  // R = R0 * Ry(yaw): q = q0 * qy, q0 = (0, 1, 0, 0).
  double h = yaw_deg * M_PI / 360.0;
  s.quaternion[0] = 0;
  s.quaternion[1] = static_cast<float>(std::cos(h));
  s.quaternion[2] = 0;
  s.quaternion[3] = static_cast<float>(std::sin(h));
  s.rotation_deg[0] = yaw_deg;
  s.translation_mm[0] = 12;
  s.translation_mm[1] = -30;
  s.translation_mm[2] = 600;
  for (int i = 0; i < kLandmarkCount; ++i) {
    s.landmarks[i][0] = 150.0f + 2.0f * static_cast<float>(i % 17);
    s.landmarks[i][1] = 100.0f + 1.5f * static_cast<float>(i / 17);
  }
  return s;
}

OutputFrame frame_of(const TrackState& s) {
  OutputFrame f;
  f.state = s;
  f.image_width = 400;
  f.image_height = 300;
  f.focal_px = 400;
  f.blendshapes.valid = true;
  f.blendshapes.values[kJawOpen] = 0.75f;
  f.blendshapes.values[kEyeBlinkLeft] = 0.25f;
  return f;
}

TEST(OscWriter, MessageMatchesTheSpecificationsLayout) {
  // "/oscillator/4/frequency" ,f 440.0 is the specification's own example.
  std::vector<uint8_t> b = OscMessage("/oscillator/4/frequency").add(440.0f).bytes();
  ASSERT_EQ(b.size(), 32u);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(b.data())), "/oscillator/4/frequency");
  EXPECT_EQ(b[23], 0);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(b.data() + 24)), ",f");
  const uint8_t expected[4] = {0x43, 0xdc, 0x00, 0x00};
  EXPECT_EQ(std::memcmp(b.data() + 28, expected, 4), 0);
}

TEST(OscWriter, StringsArePaddedToFourWithAtLeastOneNul) {
  std::vector<uint8_t> out;
  osc_append_string(out, "abcd");
  EXPECT_EQ(out.size(), 8u);
  out.clear();
  osc_append_string(out, "abc");
  EXPECT_EQ(out.size(), 4u);
  EXPECT_EQ(out[3], 0);
}

TEST(OscWriter, BundleHasHeaderTimeTagAndSizedElements) {
  OscBundle bundle;
  std::vector<uint8_t> m = OscMessage("/a").add(int32_t{7}).bytes();
  bundle.add(m);
  const auto& b = bundle.bytes();
  ASSERT_EQ(b.size(), 16u + 4u + m.size());
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(b.data())), "#bundle");
  EXPECT_EQ(b[15], 1);  // "immediately"
  EXPECT_EQ(b[19], m.size());
}

TEST(SenderUrl, AcceptsTheThreeSchemesWithDefaultPorts) {
  EXPECT_EQ(parse_sender_url("vmc://127.0.0.1").port, 39539);
  EXPECT_EQ(parse_sender_url("opentrack://localhost").port, 4242);
  EXPECT_EQ(parse_sender_url("osf://10.0.0.2").port, 11573);
  SenderUrl v6 = parse_sender_url("vmc://[::1]:9000/");
  EXPECT_EQ(v6.host, "::1");
  EXPECT_EQ(v6.port, 9000);
  EXPECT_EQ(parse_sender_url("vmc://my-pc.local:39540").host, "my-pc.local");
}

TEST(SenderUrl, RefusesBadUrlsWithAMessage) {
  for (const char* bad : {"", "vmc:/x", "http://x:1", "vmc://", "vmc://:9", "vmc://h:0", "vmc://h:65536",
                          "vmc://h:12a", "vmc://h:1/path", "vmc://u@h", "vmc://[::1", "vmc://[nothex]:1",
                          "vmc://h o", "vmc://h:", "osf://-h"}) {
    try {
      parse_sender_url(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const Error& e) {
      EXPECT_EQ(e.status(), ft::Status::kInvalidArgument) << bad;
      EXPECT_NE(std::string(e.what()).find("sender URL"), std::string::npos) << e.what();
    }
  }
}

TEST(SenderUrl, UnknownHostIsNotFound) {
  try {
    resolve(parse_sender_url("vmc://no-such-host.invalid:39539"));
    FAIL() << "resolved";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), ft::Status::kNotFound);
    EXPECT_NE(std::string(e.what()).find("cannot resolve"), std::string::npos);
  }
}

TEST(UnityPose, FacingTheCameraIsIdentityAndYawLeftIsNegativeUnityY) {
  UnityQuaternion q = unity_head_rotation(tracked_state(0));
  EXPECT_NEAR(q[3], 1.0f, 1e-6);
  UnityQuaternion left = unity_head_rotation(tracked_state(30));
  // 30 degrees about Unity's -Y (the avatar's own left in a left-handed frame).
  EXPECT_NEAR(left[1], -std::sin(15.0 * M_PI / 180.0), 1e-5);
  EXPECT_NEAR(left[3], std::cos(15.0 * M_PI / 180.0), 1e-5);
  UnityHeadInCamera cam = unity_head_in_camera(tracked_state(0));
  EXPECT_NEAR(cam.position_m[1], 0.030f, 1e-6);  // 30 mm above the optical axis: y up in Unity
  EXPECT_NEAR(cam.position_m[2], 0.600f, 1e-6);
  EXPECT_NEAR(std::fabs(cam.rotation[1]), 1.0f, 1e-5);  // facing the camera: a half turn about +Y
}

TEST(VmcPackets, EveryBundleFitsOneDatagramAndCarriesEveryName) {
  std::vector<Datagram> d = encode_vmc(frame_of(tracked_state(10)), VmcOptions{}, 1.5f);
  ASSERT_GE(d.size(), 2u);
  std::string all;
  for (const Datagram& b : d) {
    EXPECT_LE(b.size(), kMaxDatagram);
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(b.data())), "#bundle");
    all.append(reinterpret_cast<const char*>(b.data()), b.size());
  }
  for (int i = 0; i < kBlendshapeCount; ++i)
    EXPECT_NE(all.find(std::string(blendshape_name(i)) + '\0'), std::string::npos) << blendshape_name(i);
  for (const char* vrm : {"Blink_L", "Blink_R", "A", "I", "U", "E", "O", "Head", "Neck", "/VMC/Ext/OK",
                          "/VMC/Ext/Blend/Apply", "/VMC/Ext/Root/Pos"})
    EXPECT_NE(all.find(std::string(vrm) + '\0'), std::string::npos) << vrm;
  // Apply comes after every value, and OK last.
  EXPECT_GT(all.find("/VMC/Ext/Blend/Apply"), all.rfind("/VMC/Ext/Blend/Val"));
  EXPECT_GT(all.rfind("/VMC/Ext/OK"), all.find("/VMC/Ext/Blend/Apply"));
}

TEST(VmcPackets, WithoutAFaceOnlyTimeAndStatus) {
  TrackState s{};
  s.tracking = Tracking::kSearching;
  std::vector<Datagram> d = encode_vmc(frame_of(s), VmcOptions{}, 0.0f);
  ASSERT_EQ(d.size(), 1u);
  std::string all(reinterpret_cast<const char*>(d[0].data()), d[0].size());
  EXPECT_EQ(all.find("/VMC/Ext/Blend"), std::string::npos);
  size_t ok = all.find("/VMC/Ext/OK");
  ASSERT_NE(ok, std::string::npos);
  // ,iiii then 1, 3, 0, 0 (tracking status 0)
  const uint8_t* args = reinterpret_cast<const uint8_t*>(all.data()) + ok + 12 + 8;
  EXPECT_EQ(args[3], 1);
  EXPECT_EQ(args[15], 0);
}

TEST(OpentrackPacket, SixLittleEndianDoublesInCmAndDegrees) {
  Datagram d = encode_opentrack(frame_of(tracked_state(20)));
  ASSERT_EQ(d.size(), 48u);
  double v[6];
  std::memcpy(v, d.data(), 48);  // this test machine is little-endian
  EXPECT_DOUBLE_EQ(v[0], 1.2);
  EXPECT_DOUBLE_EQ(v[1], 3.0);
  EXPECT_DOUBLE_EQ(v[2], 60.0);
  EXPECT_DOUBLE_EQ(v[3], 20.0);
  TrackState lost = tracked_state();
  lost.tracking = Tracking::kSearching;
  EXPECT_TRUE(encode_opentrack(frame_of(lost)).empty());
  TrackState nan = tracked_state();
  nan.rotation_deg[1] = NAN;
  EXPECT_TRUE(encode_opentrack(frame_of(nan)).empty());
}

TEST(OsfPacket, SizeFieldsAndPointsAsOpenSeeFaceLaysThemOut) {
  OutputFrame f = frame_of(tracked_state(0));
  f.wall_time_s = 1234.5;
  Datagram d = encode_osf(f);
  ASSERT_EQ(d.size(), kOsfPacketSize);
  double time;
  std::memcpy(&time, d.data(), 8);
  EXPECT_DOUBLE_EQ(time, 1234.5);
  float res[2], eyes[2];
  std::memcpy(res, d.data() + 12, 8);
  std::memcpy(eyes, d.data() + 20, 8);
  EXPECT_EQ(res[0], 400.0f);
  EXPECT_EQ(res[1], 300.0f);
  EXPECT_FLOAT_EQ(eyes[1], 0.75f);  // left eye open = 1 - eyeBlinkLeft
  EXPECT_EQ(d[28], 1);
  // Point 58 of OpenSeeFace is iBUG 48 (a mouth corner): offset of the 2D points is 29 + 4 + 16 + 24 + 272.
  float p58[2];
  std::memcpy(p58, d.data() + 345 + 58 * 8, 8);
  EXPECT_EQ(p58[0], f.state.landmarks[48][0]);
  EXPECT_EQ(p58[1], f.state.landmarks[48][1]);
  float mouth_open;
  std::memcpy(&mouth_open, d.data() + kOsfPacketSize - 8, 4);
  EXPECT_FLOAT_EQ(mouth_open, 0.75f);
}

TEST(Blendshapes, NamesAreApplesAndTheUnobservableAreListed) {
  EXPECT_STREQ(blendshape_name(kEyeBlinkLeft), "eyeBlinkLeft");
  EXPECT_STREQ(blendshape_name(kJawOpen), "jawOpen");
  EXPECT_STREQ(blendshape_name(kTongueOut), "tongueOut");
  EXPECT_EQ(blendshape_name(kBlendshapeCount), nullptr);
  int unobservable = 0;
  for (int i = 0; i < kBlendshapeCount; ++i) unobservable += blendshape_unobservable(i) ? 1 : 0;
  EXPECT_EQ(unobservable, 17);
}

TEST(Blendshapes, NeutralReadsZeroAndTheJawOpenReadsHigh) {
  BlendshapeEstimator est(5);
  TrackState s = tracked_state();
  s.shape_registered = 0;  // the shape is still being fitted: no neutral yet
  for (int i = 0; i < 10; ++i) EXPECT_EQ(est.update(s).neutral_frames, 0);
  s.shape_registered = true;
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(est.update(s).valid);
  BlendshapeFrame rest = est.update(s);
  ASSERT_TRUE(rest.valid);
  for (float v : rest.values) EXPECT_EQ(v, 0.0f);
  s.au[kAuJawDrop] = 0.5f;
  s.au[kAuLeftEyeClosed] = 1.0f;
  BlendshapeFrame open = est.update(s);
  EXPECT_GT(open.values[kJawOpen], 0.6f);
  EXPECT_EQ(open.values[kEyeBlinkLeft], 1.0f);
  EXPECT_EQ(open.values[kEyeBlinkRight], 0.0f);
  for (int i = 0; i < kBlendshapeCount; ++i) {
    EXPECT_GE(open.values[i], 0.0f);
    EXPECT_LE(open.values[i], 1.0f);
  }
  s.tracking = Tracking::kSearching;
  EXPECT_FALSE(est.update(s).valid);
  EXPECT_TRUE(est.update(s).neutral_ready);  // the neutral survives a loss
}

// A tracked state whose 68 points are laid out like a frontal face (a
// 100-pixel inter-ocular distance), so that every landmark measure is defined.
TrackState face_state() {
  TrackState s = tracked_state();
  // Double arguments, so the integer offsets below convert without a narrowing warning.
  auto put = [&](int i, double x, double y) {
    s.landmarks[i][0] = static_cast<float>(300 + x);
    s.landmarks[i][1] = static_cast<float>(200 + y);
  };
  for (int i = 0; i <= 16; ++i) put(i, -70 + 8.75 * i, 20 + 60 * std::sin(M_PI * i / 16));
  for (int i = 0; i < 5; ++i) put(17 + i, -45 + 9 * i, -25), put(22 + i, 9 + 9 * i, -25);
  for (int i = 0; i < 6; ++i) put(36 + i, -50 + 6 * i, 0), put(42 + i, 20 + 6 * i, 0);
  put(45, 50, 0);
  for (int i = 27; i <= 35; ++i) put(i, -8 + 2 * (i - 27), 10 + 4 * (i - 27));
  put(33, 0, 45);
  for (int i = 48; i <= 54; ++i) put(i, -25 + 50 * (i - 48) / 6.0, 60 - (i == 48 || i == 54 ? 2 : 0));
  for (int i = 55; i <= 59; ++i) put(i, 25 - 50 * (i - 54) / 6.0, 72);
  for (int i = 60; i <= 67; ++i) put(i, -20 + 5 * (i - 60), i < 65 ? 63 : 65);
  put(62, 0, 64);
  put(66, 0, 65);
  return s;
}

// Feeds the same state (with an optional per-frame tweak) until the neutral is captured.
template <typename Tweak>
void capture_neutral(BlendshapeEstimator& est, TrackState s, int frames, Tweak tweak) {
  for (int i = 0; i < frames; ++i) {
    TrackState t = s;
    tweak(t, i);
    est.update(t);
  }
}

// Moves the points first..last (inclusive) by (dx, dy) pixels.
void move(TrackState& s, int first, int last, float dx, float dy) {
  for (int i = first; i <= last; ++i) s.landmarks[i][0] += dx, s.landmarks[i][1] += dy;
}

// An estimator whose neutral is the given state, captured over 5 frames.
BlendshapeEstimator rested_on(const TrackState& s) {
  BlendshapeEstimator est(5);
  capture_neutral(est, s, 5, [](TrackState&, int) {});
  return est;
}

TEST(Blendshapes, ARestingFaceThatWobblesInsideItsOwnRestBandReadsZero) {
  BlendshapeEstimator est(30);
  TrackState s = face_state();
  // The neutral window sees the lower lip side (58) jitter by a pixel.
  capture_neutral(est, s, 30, [](TrackState& t, int i) { t.landmarks[58][1] += static_cast<float>(i % 3 - 1); });
  TrackState wobble = s;
  wobble.landmarks[58][1] += 1.0f;
  BlendshapeFrame f = est.update(wobble);
  ASSERT_TRUE(f.valid);
  for (int i = 0; i < kBlendshapeCount; ++i) EXPECT_EQ(f.values[i], 0.0f) << blendshape_name(i);
  // Well beyond the band (the lip side drops 12 pixels) it reads.
  TrackState drop = s;
  move(drop, 58, 58, 0, 12);
  EXPECT_GT(est.update(drop).values[kMouthLowerDownRight], 0.3f);
}

TEST(Blendshapes, TheWanderingBrowAndLipUnitsDoNotMoveTheBrowsOrTheMouth) {
  TrackState s = face_state();
  BlendshapeEstimator est = rested_on(s);
  // Units that flip on a still face (run 1 of bench/output/blendshapes_clips.txt).
  s.au[kAuBrowLowerer] = 0.4f;
  s.au[kAuLipCornerDepressor] = 0.4f;
  s.au[kAuUpperLipRaiser] = 0.4f;
  s.au[kAuOuterBrowRaiser] = 0.4f;
  BlendshapeFrame still = est.update(s);
  for (int i = 0; i < kBlendshapeCount; ++i) EXPECT_EQ(still.values[i], 0.0f) << blendshape_name(i);
  // The brows themselves coming down 8 pixels (0.08 inter-ocular distances) do.
  move(s, 17, 26, 0, 8);
  BlendshapeFrame down = est.update(s);
  EXPECT_GT(down.values[kBrowDownLeft], 0.5f);
  EXPECT_GT(down.values[kBrowDownRight], 0.5f);
}

TEST(Blendshapes, SidewaysMeasuresFollowTheChinNotAHeadTurn) {
  TrackState s = face_state();
  BlendshapeEstimator est = rested_on(s);
  // A head turn shifts the lower face (nose base, lips, chin: all at about one
  // depth) against the eye line.
  TrackState turned = s;
  move(turned, 7, 9, 10, 0);
  move(turned, 31, 35, 10, 0);
  move(turned, 48, 67, 10, 0);
  BlendshapeFrame t = est.update(turned);
  for (int i : {kJawLeft, kJawRight, kMouthLeft, kMouthRight}) EXPECT_EQ(t.values[i], 0.0f) << blendshape_name(i);
  // The chin alone moving 8 pixels toward the subject's left is jawLeft.
  TrackState jaw = s;
  move(jaw, 8, 8, 8, 0);
  BlendshapeFrame j = est.update(jaw);
  EXPECT_GT(j.values[kJawLeft], 0.4f);
  EXPECT_EQ(j.values[kJawRight], 0.0f);
}

TEST(Blendshapes, TheNeutralFollowsAUnitThatDriftsWhileTheFaceRests) {
  TrackState s = face_state();
  BlendshapeEstimator est = rested_on(s);
  TrackState drift = s;
  drift.au[kAuLidTightener] = 0.3f;  // the unit moves, the landmarks rest
  EXPECT_GT(est.update(drift).values[kEyeSquintLeft], 0.3f);
  for (int i = 0; i < 3 * static_cast<int>(BlendshapeEstimator::kNeutralFollowFrames); ++i) est.update(drift);
  EXPECT_LT(est.update(drift).values[kEyeSquintLeft], 0.1f);
  // With the mouth wide open (landmarks far outside their bands) it does not follow.
  BlendshapeEstimator open_est = rested_on(s);
  TrackState open = drift;
  move(open, 56, 58, 0, 40);
  move(open, 65, 67, 0, 35);
  move(open, 8, 8, 0, 40);
  for (int i = 0; i < 3 * static_cast<int>(BlendshapeEstimator::kNeutralFollowFrames); ++i) open_est.update(open);
  EXPECT_GT(open_est.update(open).values[kEyeSquintLeft], 0.3f);
}

}  // namespace
}  // namespace ft

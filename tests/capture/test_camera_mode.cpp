// Mode negotiation and errno mapping of the V4L2 code, without a camera.
#include <gtest/gtest.h>

#include <linux/videodev2.h>

#include <cerrno>

#include "capture/camera_mode.h"
#include "common/error.h"

namespace {

using ft::CameraMode;
using ft::ModeRequest;

const uint32_t kYuyv = V4L2_PIX_FMT_YUYV, kMjpg = V4L2_PIX_FMT_MJPEG;

// A typical UVC webcam: YUYV is limited in frame rate at high sizes, MJPEG is not.
std::vector<CameraMode> typical_webcam() {
  return {{kYuyv, 640, 480, 30}, {kYuyv, 640, 480, 15}, {kYuyv, 1280, 720, 10}, {kYuyv, 320, 240, 30},
          {kMjpg, 640, 480, 30}, {kMjpg, 1280, 720, 30}, {kMjpg, 1920, 1080, 30}, {kMjpg, 320, 240, 30},
          {V4L2_PIX_FMT_H264, 1280, 720, 30}};
}

TEST(CameraMode, ExactRequestPrefersYuyv) {
  CameraMode m = ft::choose_mode(typical_webcam(), {640, 480, 30, ft::CameraFormat::kAny});
  EXPECT_EQ(m.fourcc, kYuyv);
  EXPECT_EQ(m.width, 640);
  EXPECT_EQ(m.height, 480);
  EXPECT_FLOAT_EQ(m.fps, 30.0f);
}

TEST(CameraMode, AnyTakesMjpegWhenYuyvIsTooSlow) {
  CameraMode m = ft::choose_mode(typical_webcam(), {1280, 720, 30, ft::CameraFormat::kAny});
  EXPECT_EQ(m.fourcc, kMjpg);
  EXPECT_EQ(m.width, 1280);
  EXPECT_FLOAT_EQ(m.fps, 30.0f);
}

TEST(CameraMode, ForcedYuyvKeepsSizeAndReportsLowerRate) {
  CameraMode m = ft::choose_mode(typical_webcam(), {1280, 720, 30, ft::CameraFormat::kYuyv});
  EXPECT_EQ(m.fourcc, kYuyv);
  EXPECT_EQ(m.width, 1280);
  EXPECT_FLOAT_EQ(m.fps, 10.0f);
}

TEST(CameraMode, UnofferedSizeGivesNearestSameAspect) {
  // 800x600 is not offered: 640x480 (4:3, area ratio 0.64) beats 1280x720 (16:9, 1.92).
  CameraMode m = ft::choose_mode(typical_webcam(), {800, 600, 30, ft::CameraFormat::kMjpeg});
  EXPECT_EQ(m.width, 640);
  EXPECT_EQ(m.height, 480);
}

TEST(CameraMode, FrameRateNearestWithinSize) {
  std::vector<CameraMode> offered = {{kYuyv, 640, 480, 60}, {kYuyv, 640, 480, 30}, {kYuyv, 640, 480, 15}};
  EXPECT_FLOAT_EQ(ft::choose_mode(offered, {640, 480, 25, ft::CameraFormat::kAny}).fps, 30.0f);
  EXPECT_FLOAT_EQ(ft::choose_mode(offered, {640, 480, 60, ft::CameraFormat::kAny}).fps, 60.0f);
  EXPECT_FLOAT_EQ(ft::choose_mode(offered, {640, 480, 10, ft::CameraFormat::kAny}).fps, 15.0f);
}

TEST(CameraMode, NoAcceptableFormatIsUnsupported) {
  std::vector<CameraMode> h264_only = {{V4L2_PIX_FMT_H264, 1280, 720, 30}};
  try {
    ft::choose_mode(h264_only, {});
    FAIL() << "expected an error";
  } catch (const ft::Error& e) {
    EXPECT_EQ(e.status(), ft::Status::kUnsupported);
    EXPECT_NE(std::string(e.what()).find("H264"), std::string::npos) << e.what();
  }
  std::vector<CameraMode> yuyv_only = {{kYuyv, 640, 480, 30}};
  EXPECT_THROW(ft::choose_mode(yuyv_only, {640, 480, 30, ft::CameraFormat::kMjpeg}), ft::Error);
}

TEST(CameraMode, ErrnoMapsToDocumentedStatus) {
  EXPECT_EQ(ft::status_for_errno(ENOENT), ft::Status::kNotFound);
  EXPECT_EQ(ft::status_for_errno(ENXIO), ft::Status::kNotFound);
  EXPECT_EQ(ft::status_for_errno(EACCES), ft::Status::kPermission);
  EXPECT_EQ(ft::status_for_errno(EPERM), ft::Status::kPermission);
  EXPECT_EQ(ft::status_for_errno(EBUSY), ft::Status::kBusy);
  EXPECT_EQ(ft::status_for_errno(ENODEV), ft::Status::kDeviceGone);
  EXPECT_EQ(ft::status_for_errno(EIO), ft::Status::kDevice);
  std::string m = ft::describe_device_errno(EACCES, "/dev/video3", "opening");
  EXPECT_NE(m.find("/dev/video3"), std::string::npos);
  EXPECT_NE(m.find("video' group"), std::string::npos) << m;
  EXPECT_NE(ft::describe_device_errno(EBUSY, "/dev/video0", "opening").find("another program"), std::string::npos);
}

TEST(CameraMode, JpegFourccCountsAsMjpeg) {
  std::vector<CameraMode> offered = {{V4L2_PIX_FMT_JPEG, 640, 480, 30}, {kYuyv, 640, 480, 15}};
  CameraMode m = ft::choose_mode(offered, {640, 480, 30, ft::CameraFormat::kMjpeg});
  EXPECT_EQ(m.fourcc, static_cast<uint32_t>(V4L2_PIX_FMT_JPEG));
  EXPECT_EQ(ft::camera_format_of(V4L2_PIX_FMT_JPEG), ft::CameraFormat::kMjpeg);
  EXPECT_EQ(ft::choose_mode(offered, {640, 480, 30, ft::CameraFormat::kAny}).fourcc,
            static_cast<uint32_t>(V4L2_PIX_FMT_JPEG));  // YUYV only reaches 15 fps here
}

TEST(CameraMode, FourccNames) {
  EXPECT_EQ(ft::fourcc_name(kYuyv), "YUYV");
  EXPECT_EQ(ft::fourcc_name(kMjpg), "MJPG");
  EXPECT_EQ(ft::camera_format_of(kMjpg), ft::CameraFormat::kMjpeg);
  EXPECT_EQ(ft::camera_format_of(V4L2_PIX_FMT_H264), ft::CameraFormat::kAny);
}

}  // namespace

// V4L2 fault paths on a machine without a camera: each failure gives the
// documented status and a message naming the device, and leaks no fd.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "capture/v4l2_camera.h"
#include "common/error.h"
#include "facetrack.h"
#include "process_probe.h"

namespace {

using ft_test::open_fd_count;

ft_status camera_open_status(const char* device, std::string* message = nullptr) {
  ft_tracker* t = nullptr;
  EXPECT_EQ(ft_create(nullptr, &t), FT_OK) << ft_last_error();
  ft_camera_config c;
  ft_camera_config_init(&c);
  c.device = device;
  ft_status s = ft_camera_open(t, &c);
  if (message) *message = ft_tracker_error(t);
  ft_destroy(t);
  return s;
}

std::string temp_file(const char* content) {
  char name[] = "/tmp/ft_v4l2_test_XXXXXX";
  int fd = mkstemp(name);
  EXPECT_GE(fd, 0);
  EXPECT_EQ(write(fd, content, strlen(content)), static_cast<ssize_t>(strlen(content)));
  close(fd);
  return name;
}

TEST(V4l2Faults, MissingDeviceIsNotFound) {
  std::string message;
  EXPECT_EQ(camera_open_status("/dev/video_facetrack_missing", &message), FT_ERR_NOT_FOUND);
  EXPECT_NE(message.find("/dev/video_facetrack_missing"), std::string::npos) << message;
  EXPECT_NE(message.find("no such camera"), std::string::npos) << message;
}

TEST(V4l2Faults, MissingIndexIsNotFound) {
  ft_tracker* t = nullptr;
  ASSERT_EQ(ft_create(nullptr, &t), FT_OK);
  ft_camera_config c;
  ft_camera_config_init(&c);
  c.index = 4000;
  EXPECT_EQ(ft_camera_open(t, &c), FT_ERR_NOT_FOUND);
  EXPECT_NE(std::string(ft_tracker_error(t)).find("/dev/video4000"), std::string::npos) << ft_tracker_error(t);
  // After a failed open the tracker is still usable for pushed frames.
  unsigned char px[16 * 16] = {};
  ft_frame f;
  ft_frame_init(&f);
  f.data = px;
  f.width = f.height = f.stride = 16;
  f.format = FT_PIXEL_GRAY8;
  EXPECT_EQ(ft_push_frame(t, &f), FT_OK) << ft_tracker_error(t);
  ft_destroy(t);
}

TEST(V4l2Faults, NonV4l2NodeIsDeviceError) {
  std::string message;
  EXPECT_EQ(camera_open_status("/dev/null", &message), FT_ERR_DEVICE);
  EXPECT_NE(message.find("not a V4L2 device"), std::string::npos) << message;
  std::string file = temp_file("not a camera");
  EXPECT_EQ(camera_open_status(file.c_str(), &message), FT_ERR_DEVICE);
  unlink(file.c_str());
}

TEST(V4l2Faults, PermissionDenied) {
  std::string file = temp_file("x");
  ASSERT_EQ(chmod(file.c_str(), 0600), 0);
  if (geteuid() != 0) {
    ASSERT_EQ(chmod(file.c_str(), 0), 0);
    std::string message;
    EXPECT_EQ(camera_open_status(file.c_str(), &message), FT_ERR_PERMISSION);
    EXPECT_NE(message.find("video' group"), std::string::npos) << message;
  } else {
    // root ignores file modes: open the root-only file as "nobody" in a child.
    pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      if (setgid(65534) != 0 || setuid(65534) != 0) _exit(100);
      std::string message;
      ft_status s = camera_open_status(file.c_str(), &message);
      bool hint = message.find("video' group") != std::string::npos;
      _exit(s == FT_ERR_PERMISSION && hint ? 0 : 1);
    }
    int wstatus = 0;
    ASSERT_EQ(waitpid(pid, &wstatus, 0), pid);
    ASSERT_TRUE(WIFEXITED(wstatus));
    EXPECT_EQ(WEXITSTATUS(wstatus), 0) << "child could not drop privileges (100) or got another status (1)";
  }
  unlink(file.c_str());
}

TEST(V4l2Faults, CppCameraThrowsStatusAndGrabBeforeOpenIsWrongState) {
  ft::V4l2Options o;
  o.path = "/dev/video_facetrack_missing";
  ft::V4l2Camera cam(o);
  try {
    cam.open();
    FAIL() << "open succeeded";
  } catch (const ft::Error& e) {
    EXPECT_EQ(e.status(), ft::Status::kNotFound);
  }
  ft::CapturedFrame f;
  try {
    cam.grab(f, 10);
    FAIL() << "grab succeeded";
  } catch (const ft::Error& e) {
    EXPECT_EQ(e.status(), ft::Status::kWrongState);
  }
  cam.close();  // twice is fine
  cam.close();
}

TEST(V4l2Faults, FailedOpensLeakNoFd) {
  std::string file = temp_file("x");
  int before = open_fd_count();
  ASSERT_GT(before, 0);
  // One tracker (creating one loads the models); the camera opens are what is repeated.
  ft_tracker* t = nullptr;
  ASSERT_EQ(ft_create(nullptr, &t), FT_OK) << ft_last_error();
  auto open_status = [&](const char* device) {
    ft_camera_config c;
    ft_camera_config_init(&c);
    c.device = device;
    return ft_camera_open(t, &c);
  };
  int with_tracker = open_fd_count();
  for (int i = 0; i < 300; ++i) {
    EXPECT_EQ(open_status("/dev/video_facetrack_missing"), FT_ERR_NOT_FOUND);
    EXPECT_EQ(open_status("/dev/null"), FT_ERR_DEVICE);  // opened, then refused
    EXPECT_EQ(open_status(file.c_str()), FT_ERR_DEVICE);
  }
  EXPECT_EQ(open_fd_count(), with_tracker);
  ft_destroy(t);
  EXPECT_EQ(open_fd_count(), before);
  unlink(file.c_str());
}

TEST(V4l2Faults, ConfigChecks) {
  ft_tracker* t = nullptr;
  ASSERT_EQ(ft_create(nullptr, &t), FT_OK);
  auto status_with = [&](auto edit) {
    ft_camera_config c;
    ft_camera_config_init(&c);
    c.device = "/dev/video_facetrack_missing";
    edit(c);
    return ft_camera_open(t, &c);
  };
  EXPECT_EQ(status_with([](ft_camera_config& c) { c.width = 0; }), FT_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(status_with([](ft_camera_config& c) { c.fps = -5; }), FT_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(status_with([](ft_camera_config& c) { c.format = 9; }), FT_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(status_with([](ft_camera_config& c) { c.auto_exposure = 2; }), FT_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(status_with([](ft_camera_config& c) { c.timeout_ms = 0; }), FT_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(ft_tracker_error(t)).find("timeout_ms"), std::string::npos);
  EXPECT_EQ(status_with([](ft_camera_config& c) { c.device = nullptr; c.index = -1; }), FT_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(status_with([](ft_camera_config& c) { c.struct_size = 4; }), FT_ERR_STRUCT_SIZE);
  EXPECT_EQ(status_with([](ft_camera_config&) {}), FT_ERR_NOT_FOUND);
  EXPECT_EQ(ft_camera_open(nullptr, nullptr), FT_ERR_NULL_POINTER);
  ft_destroy(t);
}

TEST(V4l2Faults, CloseAndInfoWithoutCameraAreWrongState) {
  ft_tracker* t = nullptr;
  ASSERT_EQ(ft_create(nullptr, &t), FT_OK);
  EXPECT_EQ(ft_camera_close(t), FT_ERR_WRONG_STATE);
  ft_camera_info info;
  info.struct_size = sizeof(info);
  EXPECT_EQ(ft_camera_get_info(t, &info), FT_ERR_WRONG_STATE);
  EXPECT_EQ(ft_camera_get_info(t, nullptr), FT_ERR_NULL_POINTER);
  EXPECT_EQ(ft_camera_get_info(nullptr, &info), FT_ERR_NULL_POINTER);
  ft_camera_config c;
  ft_camera_config_init(&c);
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_EQ(c.fps, 30);
  EXPECT_EQ(c.reconnect_interval_ms, 1000);
  EXPECT_EQ(c.timeout_ms, 2000);
  EXPECT_EQ(c.exposure, -1);
  ft_camera_config_init(nullptr);  // no crash
  ft_destroy(t);
}

}  // namespace

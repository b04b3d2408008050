// The OS sinks on a machine that may lack them: each failure has the
// documented status and a message naming what is missing, and a failed sink
// leaves the tracker and other mice working.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <string>

#include "common/error.h"
#include "facetrack.h"
#include "mouse/hid_sink.h"
#include "mouse/uinput_sink.h"
#include "mouse_script.h"

namespace ft {
namespace {

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

template <typename Open>
Error open_failure(Open open) {
  try {
    open();
  } catch (const Error& e) {
    return e;
  }
  return Error(ft::Status::kOk, "opened");
}

TEST(MouseSinks, MissingUinputNodeSaysToLoadTheModule) {
  Error e = open_failure([] { UinputSink("/dev/uinput-not-here", MouseMode::kRelative, 1920, 1080); });
  EXPECT_EQ(e.status(), ft::Status::kNotFound);
  EXPECT_TRUE(contains(e.what(), "modprobe uinput")) << e.what();
}

TEST(MouseSinks, ANodeThatIsNotUinputIsADeviceError) {
  Error e = open_failure([] { UinputSink("/dev/null", MouseMode::kAbsolute, 1920, 1080); });
  EXPECT_EQ(e.status(), ft::Status::kDevice);
  EXPECT_TRUE(contains(e.what(), "not a usable uinput device")) << e.what();
}

TEST(MouseSinks, PermissionDeniedSaysHowToGrantAccess) {
  Error e = uinput_open_error(EACCES, "/dev/uinput");
  EXPECT_EQ(e.status(), ft::Status::kPermission);
  EXPECT_TRUE(contains(e.what(), "udev rule")) << e.what();
  EXPECT_TRUE(contains(e.what(), "group input")) << e.what();
}

TEST(MouseSinks, UinputOnThisMachine) {
  if (::access("/dev/uinput", F_OK) == 0) GTEST_SKIP() << "/dev/uinput exists here: the missing-module path is not reachable";
  ft_mouse_config c;
  ft_mouse_config_init(&c);
  c.sink = FT_MOUSE_SINK_UINPUT;
  ft_mouse* m = nullptr;
  EXPECT_EQ(ft_mouse_create(nullptr, &c, &m), FT_ERR_NOT_FOUND);
  EXPECT_EQ(m, nullptr);
  EXPECT_TRUE(contains(ft_last_error(), "/dev/uinput does not exist")) << ft_last_error();
  EXPECT_TRUE(contains(ft_last_error(), "modprobe uinput")) << ft_last_error();
}

TEST(MouseSinks, HidByIdWithNoSuchDeviceIsNotFound) {
  Error e = open_failure([] { HidSink("", 0x1209, 0x0001); });
  EXPECT_EQ(e.status(), ft::Status::kNotFound);
  EXPECT_TRUE(contains(e.what(), "no HID device with id 1209:0001")) << e.what();
}

TEST(MouseSinks, HidByMissingPathIsNotFound) {
  Error e = open_failure([] { HidSink("/dev/hidraw-not-here", 0, 0); });
  EXPECT_EQ(e.status(), ft::Status::kNotFound);
  EXPECT_TRUE(contains(e.what(), "does not exist")) << e.what();
}

TEST(MouseSinks, HidPathThatIsNotHidIsADeviceError) {
  Error e = open_failure([] { HidSink("/dev/null", 0, 0); });
  EXPECT_EQ(e.status(), ft::Status::kDevice);
  EXPECT_TRUE(contains(e.what(), "not a HID device")) << e.what();
}

TEST(MouseSinks, AFailedSinkLeavesTheTrackerAndAPollMouseWorking) {
  ft_tracker* t = nullptr;
  ASSERT_EQ(ft_create(nullptr, &t), FT_OK) << ft_last_error();
  ft_mouse_config c;
  ft_mouse_config_init(&c);
  c.sink = FT_MOUSE_SINK_HID;
  c.hid_vendor_id = 0x1209;
  c.hid_product_id = 0x0001;
  ft_mouse* hid = nullptr;
  EXPECT_EQ(ft_mouse_create(t, &c, &hid), FT_ERR_NOT_FOUND);
  EXPECT_TRUE(contains(ft_tracker_error(t), "1209:0001")) << ft_tracker_error(t);

  test::BlankFrame blank;
  EXPECT_EQ(ft_push_frame(t, &blank.frame), FT_OK) << ft_tracker_error(t);

  ft_mouse_config poll;
  ft_mouse_config_init(&poll);
  ft_mouse* m = nullptr;
  ASSERT_EQ(ft_mouse_create(t, &poll, &m), FT_OK) << ft_last_error();
  ft_state s;
  s.struct_size = sizeof(s);
  ASSERT_EQ(ft_get_state(t, &s), FT_OK);
  ft_mouse_event e;
  e.struct_size = sizeof(e);
  EXPECT_EQ(ft_mouse_update(m, &s, &e), FT_OK) << ft_mouse_error(m);
  EXPECT_EQ(e.frozen, 1);  // no face in a blank frame
  ft_mouse_destroy(m);
  ft_destroy(t);
}

}  // namespace
}  // namespace ft

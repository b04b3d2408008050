// Output encoding: the HID boot-report bytes for every button and motion
// combination, splitting and clamping of large motions, and the uinput event
// sequence of motion, clicks and drags.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>

#include "mouse/hid_report.h"
#include "mouse/uinput_sink.h"

namespace ft {
namespace {

TEST(MouseReports, BootReportBytesForEveryButtonCombination) {
  for (uint32_t buttons = 0; buttons < 8; ++buttons) {
    BootReport r = boot_report(buttons, 0, 0);
    EXPECT_EQ(r[0], buttons);
    EXPECT_EQ(r[1], 0);
    EXPECT_EQ(r[2], 0);
  }
  EXPECT_EQ(boot_report(kMouseButtonLeft, 0, 0)[0], 0x01);
  EXPECT_EQ(boot_report(kMouseButtonRight, 0, 0)[0], 0x02);
  EXPECT_EQ(boot_report(kMouseButtonMiddle, 0, 0)[0], 0x04);
  EXPECT_EQ(boot_report(0xF8u | kMouseButtonLeft, 0, 0)[0], 0x01) << "bits 3-7 must stay zero";
}

TEST(MouseReports, MotionIsTwosComplementAndClampedPerReport) {
  EXPECT_EQ(boot_report(0, 5, -3), (BootReport{0x00, 0x05, 0xFD}));
  EXPECT_EQ(boot_report(kMouseButtonRight, -1, 1), (BootReport{0x02, 0xFF, 0x01}));
  EXPECT_EQ(boot_report(0, 127, -127), (BootReport{0x00, 0x7F, 0x81}));
  EXPECT_EQ(boot_report(0, 500, -500), (BootReport{0x00, 0x7F, 0x81}));
}

TEST(MouseReports, LargeMotionIsSplitOverReportsWithTheSameButtons) {
  PointerStep s;
  s.dx = 300;
  s.dy = -50;
  s.buttons = kMouseButtonLeft;
  std::vector<BootReport> r = boot_reports({s});
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0], (BootReport{0x01, 127, static_cast<uint8_t>(-50)}));
  EXPECT_EQ(r[1], (BootReport{0x01, 127, 0}));
  EXPECT_EQ(r[2], (BootReport{0x01, 46, 0}));
}

TEST(MouseReports, AWildMotionIsClampedToABoundedNumberOfReports) {
  PointerStep s;
  s.dx = -100000;
  std::vector<BootReport> r = boot_reports({s});
  ASSERT_EQ(r.size(), static_cast<size_t>(kMaxReportsPerStep));
  for (const BootReport& b : r) EXPECT_EQ(b[1], 0x81);  // -127 each
}

TEST(MouseReports, AClickMovesFirstThenPressesAndReleases) {
  PointerFrame f;
  f.dx = 4;
  f.dy = -2;
  f.click_buttons = kMouseButtonRight;
  f.click_count = 1;
  std::vector<BootReport> r = boot_reports(expand_steps(f));
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0], (BootReport{0x00, 4, 0xFE}));
  EXPECT_EQ(r[1], (BootReport{0x02, 0, 0}));
  EXPECT_EQ(r[2], (BootReport{0x00, 0, 0}));
}

TEST(MouseReports, DoubleClickAndDragSteps) {
  PointerFrame dbl;
  dbl.click_buttons = kMouseButtonLeft;
  dbl.click_count = 2;
  std::vector<BootReport> r = boot_reports(expand_steps(dbl));
  ASSERT_EQ(r.size(), 5u);
  EXPECT_EQ(r[1][0], 1);
  EXPECT_EQ(r[2][0], 0);
  EXPECT_EQ(r[3][0], 1);
  EXPECT_EQ(r[4][0], 0);

  PointerFrame drag;
  drag.held_after = kMouseButtonLeft;
  std::vector<PointerStep> steps = expand_steps(drag);
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[1].buttons, static_cast<uint32_t>(kMouseButtonLeft));
}

TEST(MouseReports, UinputRelativeEventsForMotionAndClick) {
  PointerFrame f;
  f.dx = 3;
  f.dy = -7;
  f.click_buttons = kMouseButtonLeft;
  f.click_count = 1;
  std::vector<input_event> e = uinput_events(expand_steps(f), MouseMode::kRelative);
  struct Want {
    uint16_t type, code;
    int value;
  };
  std::vector<Want> want = {{EV_REL, REL_X, 3},     {EV_REL, REL_Y, -7},   {EV_SYN, SYN_REPORT, 0},
                            {EV_KEY, BTN_LEFT, 1},  {EV_SYN, SYN_REPORT, 0},
                            {EV_KEY, BTN_LEFT, 0},  {EV_SYN, SYN_REPORT, 0}};
  ASSERT_EQ(e.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(e[i].type, want[i].type) << i;
    EXPECT_EQ(e[i].code, want[i].code) << i;
    EXPECT_EQ(e[i].value, want[i].value) << i;
  }
}

TEST(MouseReports, UinputIdleRelativeFrameWritesNothing) {
  EXPECT_TRUE(uinput_events(expand_steps(PointerFrame{}), MouseMode::kRelative).empty());
}

TEST(MouseReports, UinputAbsoluteEventsStateThePosition) {
  PointerFrame f;
  f.x = 100;
  f.y = 200;
  f.held_before = f.held_after = kMouseButtonLeft;  // mid-drag: no key change
  std::vector<input_event> e = uinput_events(expand_steps(f), MouseMode::kAbsolute);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].type, EV_ABS);
  EXPECT_EQ(e[0].code, ABS_X);
  EXPECT_EQ(e[0].value, 100);
  EXPECT_EQ(e[1].code, ABS_Y);
  EXPECT_EQ(e[1].value, 200);
  EXPECT_EQ(e[2].type, EV_SYN);
}

}  // namespace
}  // namespace ft

namespace ft {
namespace {

std::vector<input_event> read_events(int fd) {
  std::vector<input_event> out(64);
  ssize_t n = ::read(fd, out.data(), out.size() * sizeof(input_event));
  out.resize(n > 0 ? static_cast<size_t>(n) / sizeof(input_event) : 0);
  return out;
}

bool same_events(const std::vector<input_event>& a, const std::vector<input_event>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].type != b[i].type || a[i].code != b[i].code || a[i].value != b[i].value) return false;
  return true;
}

TEST(MouseReports, UinputSinkWritesTheEventsAndReleasesADragOnClose) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  ::fcntl(fds[0], F_SETFL, O_NONBLOCK);
  PointerFrame click;
  click.dx = -5;
  click.click_buttons = kMouseButtonRight;
  click.click_count = 1;
  PointerFrame drag;
  drag.held_after = kMouseButtonLeft;
  {
    UinputSink sink(fds[1], MouseMode::kRelative);
    sink.emit(click);
    EXPECT_TRUE(same_events(read_events(fds[0]), uinput_events(expand_steps(click), MouseMode::kRelative)));
    sink.emit(drag);
    read_events(fds[0]);
  }  // closing with the left button down releases it
  std::vector<input_event> release = read_events(fds[0]);
  ASSERT_EQ(release.size(), 2u);
  EXPECT_EQ(release[0].type, EV_KEY);
  EXPECT_EQ(release[0].code, BTN_LEFT);
  EXPECT_EQ(release[0].value, 0);
  EXPECT_EQ(release[1].type, EV_SYN);
  ::close(fds[0]);
}

TEST(MouseReports, UinputSinkThatStopsAcceptingThrowsADeviceError) {
  std::signal(SIGPIPE, SIG_IGN);  // the write fails with EPIPE instead of killing the test
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  ::close(fds[0]);
  UinputSink sink(fds[1], MouseMode::kRelative);
  PointerFrame f;
  f.dx = 1;
  try {
    sink.emit(f);
    FAIL() << "a write to a dead device succeeded";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), ft::Status::kDevice);
    EXPECT_NE(std::string(e.what()).find("writing to"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ft

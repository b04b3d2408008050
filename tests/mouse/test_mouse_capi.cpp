// The head-mouse C API: defaults, refused configs and arguments, struct_size
// both ways, the callback, and automatic updates from a camera-driven tracker
// (and none from pushed frames).
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cmath>
#include <string>
#include <vector>

#include "capi/handle.h"
#include "facetrack.h"
#include "mouse_script.h"

namespace {

ft_mouse* make_mouse(ft_tracker* tracker = nullptr) {
  ft_mouse* m = nullptr;
  EXPECT_EQ(ft_mouse_create(tracker, nullptr, &m), FT_OK) << ft_last_error();
  return m;
}

ft_state tracked(int64_t t_us, float yaw) {
  ft_state s{};
  s.struct_size = sizeof(s);
  s.timestamp_us = t_us;
  s.tracking = FT_TRACKING_TRACKING;
  s.confidence = 1.0f;
  s.rotation_deg[0] = yaw;
  s.quaternion[0] = 1.0f;
  return s;
}

TEST(MouseCapi, ConfigInitSetsTheDocumentedDefaults) {
  ft_mouse_config c;
  ft_mouse_config_init(&c);
  EXPECT_EQ(c.struct_size, sizeof(ft_mouse_config));
  EXPECT_EQ(c.sink, FT_MOUSE_SINK_POLL);
  EXPECT_EQ(c.screen_width, 1920);
  EXPECT_FLOAT_EQ(c.dead_zone_deg, 2.0f);
  EXPECT_EQ(c.long_blink_ms, 700);
  EXPECT_EQ(c.wink_ms, 250);
  EXPECT_FLOAT_EQ(c.eye_closed_on, FT_EYE_CLOSED_AT);
  EXPECT_EQ(c.wink_right_action, FT_ACTION_RIGHT_CLICK);
  EXPECT_EQ(c.mouth_open_action, FT_ACTION_PAUSE_TOGGLE);
  ft_mouse_config_init(nullptr);  // no crash
}

TEST(MouseCapi, BadConfigValuesAreRefusedByName) {
  struct Case {
    const char* field;
    void (*spoil)(ft_mouse_config&);
  };
  const Case cases[] = {
      {"sink", [](ft_mouse_config& c) { c.sink = 7; }},
      {"mode", [](ft_mouse_config& c) { c.mode = -1; }},
      {"exponent", [](ft_mouse_config& c) { c.exponent = NAN; }},
      {"range_deg", [](ft_mouse_config& c) { c.range_deg = 0.0f; }},
      {"smoothing", [](ft_mouse_config& c) { c.smoothing = 1.5f; }},
      {"screen_width", [](ft_mouse_config& c) { c.screen_width = 0; }},
      {"wink_left_action", [](ft_mouse_config& c) { c.wink_left_action = 99; }},
      {"eye_closed_off", [](ft_mouse_config& c) { c.eye_closed_off = 0.8f; }},
      {"HID sink needs", [](ft_mouse_config& c) { c.sink = FT_MOUSE_SINK_HID; }},
  };
  for (const Case& k : cases) {
    ft_mouse_config c;
    ft_mouse_config_init(&c);
    k.spoil(c);
    ft_mouse* m = nullptr;
    EXPECT_EQ(ft_mouse_create(nullptr, &c, &m), FT_ERR_INVALID_ARGUMENT) << k.field;
    EXPECT_EQ(m, nullptr);
    EXPECT_NE(std::string(ft_last_error()).find(k.field), std::string::npos) << ft_last_error();
  }
}

TEST(MouseCapi, NullAndUndersizedArguments) {
  EXPECT_EQ(ft_mouse_create(nullptr, nullptr, nullptr), FT_ERR_NULL_POINTER);
  ft_mouse_config small;
  ft_mouse_config_init(&small);
  small.struct_size = 8;
  ft_mouse* m = nullptr;
  EXPECT_EQ(ft_mouse_create(nullptr, &small, &m), FT_ERR_STRUCT_SIZE);
  EXPECT_EQ(ft_mouse_update(nullptr, nullptr, nullptr), FT_ERR_NULL_POINTER);
  EXPECT_EQ(ft_mouse_recenter(nullptr), FT_ERR_NULL_POINTER);
  EXPECT_EQ(ft_mouse_set_callback(nullptr, nullptr, nullptr), FT_ERR_NULL_POINTER);
  ft_mouse_destroy(nullptr);

  m = make_mouse();
  EXPECT_EQ(ft_mouse_update(m, nullptr, nullptr), FT_ERR_NULL_POINTER);
  ft_state s = tracked(1, 0);
  s.struct_size = 4;
  EXPECT_EQ(ft_mouse_update(m, &s, nullptr), FT_ERR_STRUCT_SIZE);
  EXPECT_NE(std::string(ft_mouse_error(m)).find("ft_state"), std::string::npos);
  s.struct_size = static_cast<uint32_t>(offsetof(ft_state, detected));  // a 0.0 caller's state
  EXPECT_EQ(ft_mouse_update(m, &s, nullptr), FT_OK) << ft_mouse_error(m);
  s = tracked(1, NAN);
  ft_mouse_event untouched;
  untouched.struct_size = sizeof(untouched);
  untouched.dx = 12345;
  EXPECT_EQ(ft_mouse_update(m, &s, &untouched), FT_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(untouched.dx, 12345) << "outputs are left untouched on error";
  ft_mouse_destroy(m);
}

TEST(MouseCapi, EventWritesOnlyWhatTheCallersStructCovers) {
  ft_mouse* m = make_mouse();
  ft_state s = tracked(1000, 0);
  for (int i = 0; i < 10; ++i, s.timestamp_us += 40000)  // the neutral pose takes 0.3 s
    ASSERT_EQ(ft_mouse_update(m, &s, nullptr), FT_OK);   // out may be NULL
  std::vector<unsigned char> buffer(sizeof(ft_mouse_event) + 16, 0xAB);
  auto* e = reinterpret_cast<ft_mouse_event*>(buffer.data());
  e->struct_size = static_cast<uint32_t>(buffer.size());
  s = tracked(s.timestamp_us, -20.0f);
  ASSERT_EQ(ft_mouse_update(m, &s, e), FT_OK);
  EXPECT_GT(e->dx, 0);
  EXPECT_EQ(e->struct_size, buffer.size());
  for (size_t i = sizeof(ft_mouse_event); i < buffer.size(); ++i) EXPECT_EQ(buffer[i], 0xAB);
  ft_mouse_destroy(m);
}

struct Counter {
  std::atomic<int> calls{0};
  std::atomic<int> frozen{0};
};

void count_event(const ft_mouse_event* e, void* user) {
  auto* c = static_cast<Counter*>(user);
  c->calls++;
  c->frozen += e->frozen;
}

TEST(MouseCapi, CallbackSeesEveryUpdateUntilRemoved) {
  ft_mouse* m = make_mouse();
  Counter counter;
  ASSERT_EQ(ft_mouse_set_callback(m, count_event, &counter), FT_OK);
  ft_state s = tracked(1000, 0);
  ft_mouse_update(m, &s, nullptr);
  s.tracking = FT_TRACKING_SEARCHING;
  ft_mouse_update(m, &s, nullptr);
  EXPECT_EQ(counter.calls, 2);
  EXPECT_EQ(counter.frozen, 1);
  ASSERT_EQ(ft_mouse_set_callback(m, nullptr, nullptr), FT_OK);
  ft_mouse_update(m, &s, nullptr);
  EXPECT_EQ(counter.calls, 2);
  ft_mouse_destroy(m);
}

void push_gray(ft_tracker* t) {
  ft::test::BlankFrame blank;
  ASSERT_EQ(ft_push_frame(t, &blank.frame), FT_OK) << ft_tracker_error(t);
}

TEST(MouseCapi, ACameraDrivenTrackerUpdatesTheMouseAfterEveryFrame) {
  ft_tracker* t = nullptr;
  ASSERT_EQ(ft_create(nullptr, &t), FT_OK);
  ft_mouse* m = make_mouse(t);
  Counter counter;
  ft_mouse_set_callback(m, count_event, &counter);
  push_gray(t);
  EXPECT_EQ(counter.calls, 0) << "pushed frames are the app's to feed to ft_mouse_update";
  t->impl->set_camera_status(ft::CameraStatus::kStreaming);  // what the camera thread sets
  for (int i = 0; i < 3; ++i) push_gray(t);
  EXPECT_EQ(counter.calls, 3);
  ft_mouse_destroy(m);
  push_gray(t);  // the observer is gone with the mouse
  EXPECT_EQ(counter.calls, 3);
  ft_destroy(t);
}

TEST(MouseCapi, DestroyingTheTrackerFirstDetachesTheMouse) {
  ft_tracker* t = nullptr;
  ASSERT_EQ(ft_create(nullptr, &t), FT_OK);
  ft_mouse* m = make_mouse(t);
  ft_destroy(t);
  ft_state s = tracked(1000, 0);
  EXPECT_EQ(ft_mouse_update(m, &s, nullptr), FT_OK) << "still usable with replayed states";
  ft_mouse_destroy(m);  // must not touch the freed tracker
}

}  // namespace

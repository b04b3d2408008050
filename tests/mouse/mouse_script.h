// Scripted state sequences for the head-mouse tests: a face at 25 fps whose
// pose and animation units a test sets frame by frame.
#pragma once

#include <cstring>
#include <vector>

#include "common/error.h"
#include "facetrack.h"
#include "mouse/head_mouse.h"
#include "mouse/mouse_config.h"
#include "common/track_state.h"

namespace ft::test {

constexpr int64_t kFrameUs = 40000;  // 25 fps, the bundled videos' rate

inline TrackState face_state(int64_t t_us, float yaw, float pitch) {
  TrackState s;
  s.timestamp_us = t_us;
  s.tracking = Tracking::kTracking;
  s.confidence = 0.9f;
  s.rotation_deg[0] = yaw;
  s.rotation_deg[1] = pitch;
  s.quaternion[0] = 1.0f;  // a measured pose (its exact value is not read by the mouse)
  return s;
}

// Drives a HeadMouse through states one frame apart and collects the events.
class Script {
 public:
  explicit Script(const MouseConfig& c) : mouse_(c, nullptr) {}
  // One frame with the face at (yaw, pitch) and the animation units in `au`.
  MouseEvent frame(float yaw, float pitch, const std::vector<std::pair<int, float>>& au = {}) {
    TrackState s = face_state(t_, yaw, pitch);
    for (auto [index, value] : au) s.au[index] = value;
    s.eyelid_mm[0] = eyelid_mm_[0];
    s.eyelid_mm[1] = eyelid_mm_[1];
    return push(s);
  }
  // Holds still long enough for the neutral pose to be taken (0.3 s window).
  MouseEvent settle(float yaw, float pitch) { return hold(10, yaw, pitch); }
  MouseEvent lost() {
    TrackState s;
    s.timestamp_us = t_;
    s.tracking = Tracking::kSearching;
    return push(s);
  }
  MouseEvent push(const TrackState& s) {
    t_ += kFrameUs;
    events_.push_back(mouse_.update(s));
    return events_.back();
  }
  // n frames of the same face; returns the summed motion and every click.
  MouseEvent hold(int n, float yaw, float pitch, const std::vector<std::pair<int, float>>& au = {}) {
    MouseEvent sum{};
    for (int i = 0; i < n; ++i) {
      MouseEvent e = frame(yaw, pitch, au);
      sum.dx += e.dx;
      sum.dy += e.dy;
      sum.clicks |= e.clicks;
      sum.x = e.x;
      sum.y = e.y;
      sum.buttons = e.buttons;
      sum.paused = e.paused;
      if (e.gesture != MouseAction::kNone) sum.gesture = e.gesture;
    }
    return sum;
  }
  int count_gestures(MouseAction action) const {
    int n = 0;
    for (const auto& e : events_) n += e.gesture == action ? 1 : 0;
    return n;
  }
  HeadMouse& mouse() { return mouse_; }
  // The fitted lid openings of the following frames (0: the state carries none).
  void set_eyelids(float left_mm, float right_mm) {
    eyelid_mm_[0] = left_mm;
    eyelid_mm_[1] = right_mm;
  }

 private:
  HeadMouse mouse_;
  float eyelid_mm_[2] = {0.0f, 0.0f};
  int64_t t_ = 1000000;
  std::vector<MouseEvent> events_;
};

// A blank 64x48 gray frame (no face in it) for pushing through a tracker.
struct BlankFrame {
  std::vector<unsigned char> pixels = std::vector<unsigned char>(64 * 48, 100);
  ft_frame frame{};
  BlankFrame() {
    ft_frame_init(&frame);
    frame.data = pixels.data();
    frame.width = 64;
    frame.height = 48;
    frame.stride = 64;
    frame.format = FT_PIXEL_GRAY8;
  }
  BlankFrame(const BlankFrame&) = delete;
  BlankFrame& operator=(const BlankFrame&) = delete;
};

// Frames that a closure of `ms` milliseconds covers at 25 fps.
inline int frames_for_ms(int ms) { return (ms + static_cast<int>(kFrameUs / 1000) - 1) / static_cast<int>(kFrameUs / 1000); }

}  // namespace ft::test

// ft::HeadMouse - a pointer driven by head pose, with clicks from the face.
//
// Represents: one head mouse: PointerMapper (pose -> motion) + GestureDetector
// (eyes, mouth, dwell -> gestures) + the configured action of each gesture
// (click, double click, drag toggle, pause toggle, recentre) + an optional
// output sink. Each update() takes one TrackState and yields one MouseEvent.
// The pointer freezes while tracking is lost, confidence is below
// min_confidence or the state carries no pose (zero quaternion), and is held still while the pause toggle is on or an eye /
// mouth gesture is in progress. Face gestures count only while the head is not
// steering the pointer fast (relative mode: the pose commands under a quarter
// of max_speed_px_s). While paused only the pause and recentre actions are
// carried out, so the face cannot click by accident.
// Requires: a config accepted by check_mouse_config().
// Promises: a state with non-finite pose or units is refused with
// Status::kInvalidArgument before anything changes; a sink failure is thrown as
// its ft::Error after the mouse's own state has advanced. Buttons held by a
// drag are released by release_buttons() and by the destructor (via the sink).
// Thread safety: update(), recenter(), set_callback() and release_buttons()
// may be called from different threads (e.g. the camera thread and the app's):
// they are serialised by an internal mutex. The callback runs on the thread
// calling update(), outside that mutex, so it may call recenter().
#pragma once

#include <functional>
#include <memory>
#include <mutex>

#include "common/track_state.h"
#include "mouse/mouse_config.h"
#include "mouse/gesture_detector.h"
#include "mouse/mouse_sink.h"
#include "mouse/pointer_mapper.h"

namespace ft {

class HeadMouse {
 public:
  // sink may be null (poll / callback output only).
  HeadMouse(const MouseConfig& config, std::unique_ptr<MouseSink> sink);
  // Checks the config and opens the sink it names.
  static std::unique_ptr<HeadMouse> open(const MouseConfig& config);

  MouseEvent update(const TrackState& state);
  void recenter();
  // Called with every event on the thread calling update(); empty = none.
  using EventCallback = std::function<void(const MouseEvent&)>;
  void set_callback(EventCallback callback);
  void release_buttons();

 private:
  struct Outcome {
    PointerFrame frame;
    MouseAction action = MouseAction::kNone;
  };
  double step_seconds(int64_t timestamp_us);
  MouseAction action_for(Gesture g) const;
  void apply(MouseAction action, Outcome& out);
  MouseEvent to_event(const Outcome& out, bool frozen) const;

  MouseConfig config_;
  std::unique_ptr<MouseSink> sink_;
  PointerMapper pointer_;
  GestureDetector gestures_;
  uint32_t held_ = 0;
  bool paused_ = false;
  bool has_timestamp_ = false;
  int64_t last_timestamp_us_ = 0;

  std::mutex mutex_;
  EventCallback callback_;  // guarded by mutex_
};

}  // namespace ft

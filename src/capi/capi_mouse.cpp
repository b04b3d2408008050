// Exported head-mouse functions: argument checks, then ft::HeadMouse, all
// inside the exception firewall. A mouse given a tracker registers an internal
// observer on it, so a camera driving the tracker updates the mouse after each
// frame (states of pushed frames are left to ft_mouse_update: the app decides).
#include <memory>
#include <mutex>
#include <string>

#include "capi/firewall.h"
#include "capi/handle.h"
#include "capi/mouse_map.h"
#include "capi/state_map.h"
#include "capi/struct_size.h"
#include "common/error.h"
#include "mouse/head_mouse.h"
#include "mouse/mouse_config.h"

using ft::Error;
using ft::guarded;

struct ft_mouse {
  std::unique_ptr<ft::HeadMouse> impl;
  std::string last_error;  // calls made by the app's thread

  std::mutex attach_mutex;  // guards tracker, observer_id, camera_error
  ft::Tracker* tracker = nullptr;  // null when none was given or it was destroyed first
  int observer_id = 0;
  std::string camera_error;  // a failure of an automatic update on the camera thread
};

namespace {

void require_mouse(const ft_mouse* mouse) {
  if (mouse == nullptr || !mouse->impl) throw Error(ft::Status::kNullPointer, "mouse handle is NULL");
}

void update_from_camera(ft_mouse* mouse, const ft::TrackState& state) {
  if (state.camera_status == ft::CameraStatus::kNone) return;  // a pushed frame: ft_mouse_update's job
  std::string error;
  if (guarded(&error, [&] { mouse->impl->update(state); }) != FT_OK) {
    std::lock_guard<std::mutex> lock(mouse->attach_mutex);
    mouse->camera_error = "automatic update from the camera: " + error;
  }
}

void detach_from_tracker(ft_mouse* mouse) {
  {
    std::lock_guard<std::mutex> lock(mouse->attach_mutex);
    mouse->tracker = nullptr;
  }
  std::string ignored;  // the tracker is going away: a failing release has no one to report to
  guarded(&ignored, [&] { mouse->impl->release_buttons(); });
}

void attach_to_tracker(ft_mouse* mouse, ft_tracker* tracker) {
  ft::Tracker* t = tracker->impl.get();
  mouse->tracker = t;
  mouse->observer_id = t->add_observer([mouse](const ft::TrackState& s) { update_from_camera(mouse, s); },
                                       [mouse] { detach_from_tracker(mouse); });
}

}  // namespace

extern "C" {

FT_API void ft_mouse_config_init(ft_mouse_config* config) {
  if (config == nullptr) return;
  *config = ft::public_mouse_config(ft::default_mouse_config());  // the defaults live with the mouse
}

FT_API ft_status ft_mouse_create(ft_tracker* tracker, const ft_mouse_config* config, ft_mouse** out) {
  std::string* err = tracker ? &tracker->last_error : nullptr;
  return guarded(err, [&] {
    if (out == nullptr) throw Error(ft::Status::kNullPointer, "ft_mouse_create: out is NULL");
    if (tracker != nullptr && !tracker->impl) throw Error(ft::Status::kNullPointer, "tracker handle is not valid");
    ft_mouse_config full = ft::public_mouse_config(ft::default_mouse_config());
    if (config != nullptr) {
      ft::require_struct_size(config, "ft_mouse_config");
      ft::read_struct_prefix(*config, full);
    }
    auto mouse = std::make_unique<ft_mouse>();
    mouse->impl = ft::HeadMouse::open(ft::core_mouse_config(full));
    if (tracker != nullptr) attach_to_tracker(mouse.get(), tracker);
    *out = mouse.release();
  });
}

FT_API void ft_mouse_destroy(ft_mouse* mouse) {
  if (mouse == nullptr) return;
  guarded(nullptr, [&] {
    ft::Tracker* tracker;
    {
      std::lock_guard<std::mutex> lock(mouse->attach_mutex);
      tracker = mouse->tracker;
    }
    // Waits for an automatic update in flight; none starts after it returns.
    if (tracker != nullptr) tracker->remove_observer(mouse->observer_id);
    delete mouse;
  });
}

FT_API const char* ft_mouse_error(ft_mouse* mouse) {
  if (mouse == nullptr) return "mouse handle is NULL";
  std::lock_guard<std::mutex> lock(mouse->attach_mutex);
  if (!mouse->camera_error.empty()) {
    mouse->last_error.swap(mouse->camera_error);
    mouse->camera_error.clear();
  }
  return mouse->last_error.c_str();
}

FT_API ft_status ft_mouse_recenter(ft_mouse* mouse) {
  std::string* err = mouse ? &mouse->last_error : nullptr;
  return guarded(err, [&] {
    require_mouse(mouse);
    mouse->impl->recenter();
  });
}

FT_API ft_status ft_mouse_update(ft_mouse* mouse, const ft_state* state, ft_mouse_event* out) {
  std::string* err = mouse ? &mouse->last_error : nullptr;
  return guarded(err, [&] {
    require_mouse(mouse);
    ft::require_struct_size(state, "ft_state", ft::kOldestStateSize);
    if (out != nullptr) ft::require_struct_size(out, "ft_mouse_event");
    ft_state full{};
    ft::read_struct_prefix(*state, full);
    ft_mouse_event event = ft::public_mouse_event(mouse->impl->update(ft::core_state(full)));
    if (out != nullptr) ft::write_struct_prefix(event, *out);
  });
}

FT_API ft_status ft_mouse_set_callback(ft_mouse* mouse, ft_mouse_callback callback, void* user_data) {
  std::string* err = mouse ? &mouse->last_error : nullptr;
  return guarded(err, [&] {
    require_mouse(mouse);
    mouse->impl->set_callback(ft::field_map::c_callback<ft::MouseEvent>(callback, user_data, ft::public_mouse_event));
  });
}

}  // extern "C"

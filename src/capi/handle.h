// The definition behind the opaque ft_tracker handle.
//
// Represents: one tracker as the C ABI sees it: the C++ Tracker plus the
// handle's last error message. Other src/capi files (camera, mouse) include this
// to reach the tracker behind a handle.
// Thread safety: as the functions using it state (rule 6).
#pragma once

#include <memory>
#include <mutex>
#include <string>

#include "common/error.h"
#include "output/sender_hub.h"
#include "tracker/camera_pipeline.h"
#include "tracker/frame_worker.h"
#include "tracker/tracker.h"

struct ft_tracker {
  std::unique_ptr<ft::Tracker> impl;
  std::string last_error;
  // Senders (ft_sender_add), created with the first one; destroyed before impl
  // (its observer is removed first) and after the workers that publish.
  std::unique_ptr<ft::SenderHub> senders;
  int sender_observer = 0;
  std::mutex senders_mutex;  // guards the senders pointer against ft_get_stats from other threads
  // Declared after impl so they are destroyed first: their threads stop before
  // the tracker goes. async: FT_THREADING_ASYNC; camera: while one is open.
  std::unique_ptr<ft::FrameWorker> async;
  std::unique_ptr<ft::CameraPipeline> camera;
  std::mutex camera_mutex;  // guards the camera pointer against ft_camera_get_info from other threads

  // The senders' observer goes first: no frame reaches the hub once it is gone.
  ~ft_tracker() {
    if (senders && impl) impl->remove_observer(sender_observer);
  }

  // Runs fn(Tracker&) while no worker thread processes a frame (reset,
  // push_landmarks, ...); directly when there is no worker.
  template <typename Fn>
  void exclusive(Fn&& fn) {
    if (camera) camera->worker().exclusive(fn);
    else if (async) async->exclusive(fn);
    else fn(*impl);
  }
};

namespace ft {

// Every exported function on a handle starts with this check.
inline void require_handle(const ft_tracker* tracker) {
  if (tracker == nullptr || !tracker->impl) throw Error(ft::Status::kNullPointer, "tracker handle is NULL");
}

}  // namespace ft

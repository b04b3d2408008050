// Internal entry point behind ft_camera_open: starts the capture + processing
// threads of a tracker handle on any FrameSource. ft_camera_open passes a
// V4L2 camera; tests pass a ft::FakeCamera to drive the real threads without a
// device.
// Requires: an open source. Throws ft::Error(ft::Status::kWrongState) when a camera
// is already open. Thread safety: the thread that owns the handle.
#pragma once

#include <memory>

#include "capture/frame_source.h"
#include "facetrack.h"
#include "tracker/camera_pipeline.h"

namespace ft {

void start_camera(ft_tracker& tracker, std::unique_ptr<FrameSource> source, CameraTiming timing);

}  // namespace ft

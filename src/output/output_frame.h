// ft::OutputFrame - what a sender encodes for one published state.
//
// Represents: the state, its blendshapes and the camera it was seen with
// (image size, focal length in pixels), copied on the processing thread and
// handed to the sender thread.
// Thread safety: a plain value.
#pragma once

#include "blendshapes/blendshape_estimator.h"
#include "common/track_state.h"

namespace ft {

struct OutputFrame {
  TrackState state;
  BlendshapeFrame blendshapes;
  int image_width = 0, image_height = 0;
  double focal_px = 0;          // the tracker's camera; image width when it was left 0
  double interpupillary_mm = 63;  // the tracker's metric scale (TrackerConfig)
  double wall_time_s = 0;       // system clock when the state was published (OSF's time field)
};

}  // namespace ft

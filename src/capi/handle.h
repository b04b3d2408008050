// The definition behind the opaque ft_tracker handle.
//
// Represents: one tracker as the C ABI sees it: the C++ Tracker plus the
// handle's last error message. Other src/capi files (camera, mouse) include this
// to reach the tracker behind a handle.
// Thread safety: as the functions using it state (rule 6).
#pragma once

#include <memory>
#include <string>

#include "tracker/tracker.h"

struct ft_tracker {
  std::unique_ptr<ft::Tracker> impl;
  std::string last_error;
};

// Defaults and checks of ft_mouse_config.
//
// default_mouse_config() is what ft_mouse_config_init() writes;
// check_mouse_config() refuses, with Status::kInvalidArgument and a message
// naming the field, every value the head mouse could not use (non-finite,
// out of range, unknown enum, off-threshold above on-threshold, ...).
// Thread safety: pure functions.
#pragma once

#include "facetrack.h"

namespace ft {

ft_mouse_config default_mouse_config();
void check_mouse_config(const ft_mouse_config& config);
const char* mouse_action_name(int action);

}  // namespace ft

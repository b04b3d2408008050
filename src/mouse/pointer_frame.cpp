#include "mouse/pointer_frame.h"

namespace ft {

std::vector<PointerStep> expand_steps(const PointerFrame& frame) {
  std::vector<PointerStep> steps;
  steps.push_back({frame.dx, frame.dy, frame.x, frame.y, frame.held_before});
  uint32_t held = frame.held_before;
  for (int i = 0; i < frame.click_count && frame.click_buttons != 0; ++i) {
    steps.push_back({0, 0, frame.x, frame.y, held | frame.click_buttons});
    // A click on a button that is held (a left click during a drag) ends with
    // that button up: the click is its release.
    held &= ~frame.click_buttons;
    steps.push_back({0, 0, frame.x, frame.y, held});
  }
  if (held != frame.held_after) steps.push_back({0, 0, frame.x, frame.y, frame.held_after});
  return steps;
}

}  // namespace ft

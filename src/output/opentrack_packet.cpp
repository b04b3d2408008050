// opentrack's "UDP over network" input, see packets.h.
#include <cmath>
#include <cstring>

#include "output/packets.h"

namespace ft {

Datagram encode_opentrack(const OutputFrame& frame) {
  const TrackState& s = frame.state;
  if (s.tracking != Tracking::kTracking) return {};
  // Position in cm with y up (camera frame's y is down); angles as
  // the C ABI defines them (yaw > 0 turning to the subject's own left,
  // pitch > 0 up, roll > 0 toward the right shoulder).
  const double values[6] = {s.translation_mm[0] / 10.0, -s.translation_mm[1] / 10.0, s.translation_mm[2] / 10.0,
                            s.rotation_deg[0],          s.rotation_deg[1],           s.rotation_deg[2]};
  Datagram out(sizeof(values));
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(values[i])) return {};  // never NaN on the wire
    uint64_t bits;
    std::memcpy(&bits, &values[i], sizeof(bits));
    for (int b = 0; b < 8; ++b) out[static_cast<size_t>(8 * i + b)] = static_cast<uint8_t>(bits >> (8 * b));
  }
  return out;
}

}  // namespace ft

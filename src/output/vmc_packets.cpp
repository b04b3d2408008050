// VMC protocol frames (OSC over UDP), see packets.h.
#include <array>

#include "blendshapes/blendshape_set.h"
#include "output/osc_writer.h"
#include "output/packets.h"
#include "output/unity_pose.h"

namespace ft {

namespace {

OscMessage bone(const char* address, const char* name, const std::array<float, 3>& p, const UnityQuaternion& q) {
  OscMessage m(address);
  m.add(name);
  for (float v : p) m.add(v);
  for (float v : q) m.add(v);
  return m;
}

OscMessage blend(const char* name, float value) {
  OscMessage m("/VMC/Ext/Blend/Val");
  m.add(name).add(value);
  return m;
}

// Packs messages into bundles of at most kMaxDatagram bytes, in order.
std::vector<Datagram> pack(const std::vector<OscMessage>& messages) {
  std::vector<Datagram> out;
  OscBundle bundle;
  for (const OscMessage& m : messages) {
    Datagram bytes = m.bytes();
    if (!bundle.empty() && bundle.size_with(bytes) > kMaxDatagram) {
      out.push_back(bundle.bytes());
      bundle = OscBundle();
    }
    bundle.add(bytes);
  }
  if (!bundle.empty()) out.push_back(bundle.bytes());
  return out;
}

// /VMC/Ext/OK: loaded, calibration state (3 = calibrated), calibration mode
// (0 = normal), tracking status (1 = tracking).
OscMessage available(bool tracking) {
  OscMessage m("/VMC/Ext/OK");
  m.add(int32_t{1}).add(int32_t{3}).add(int32_t{0}).add(int32_t{tracking ? 1 : 0});
  return m;
}

}  // namespace

std::vector<Datagram> encode_vmc(const OutputFrame& frame, const VmcOptions& options, float time_s) {
  std::vector<OscMessage> messages;
  messages.push_back(OscMessage("/VMC/Ext/T").add(time_s));
  const bool tracking = frame.state.tracking == Tracking::kTracking;
  if (tracking) {
    const std::array<float, 3> origin{0, 0, 0};
    const UnityQuaternion identity{0, 0, 0, 1};
    messages.push_back(bone("/VMC/Ext/Root/Pos", "root", origin, identity));
    UnityQuaternion half = half_rotation(unity_head_rotation(frame.state));
    messages.push_back(bone("/VMC/Ext/Bone/Pos", "Neck", origin, half));
    messages.push_back(bone("/VMC/Ext/Bone/Pos", "Head", origin, half));
    UnityHeadInCamera head = unity_head_in_camera(frame.state);
    messages.push_back(bone("/VMC/Ext/Tra/Pos", "facetrack_head", head.position_m, head.rotation));
    if (frame.blendshapes.valid) {
      const BlendshapeValues& bs = frame.blendshapes.values;
      if (options.arkit_names)
        for (int i = 0; i < kBlendshapeCount; ++i) messages.push_back(blend(blendshape_name(i), bs[i]));
      if (options.vrm_names)
        for (const VrmExpression& e : vrm_expressions(bs)) messages.push_back(blend(e.name, e.value));
      messages.push_back(OscMessage("/VMC/Ext/Blend/Apply"));
    }
  }
  messages.push_back(available(tracking));
  return pack(messages);
}

}  // namespace ft

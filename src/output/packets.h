// The three wire formats facetrack sends: VMC (OSC bundles), opentrack's
// "UDP over network" input and OpenSeeFace's tracking packet.
//
// Each encoder turns one OutputFrame into the datagrams to send (none when
// the frame has nothing the protocol can carry, e.g. opentrack without a pose).
// Field meanings, units and conversions: docs/output.md.
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <vector>

#include "output/output_frame.h"

namespace ft {

using Datagram = std::vector<uint8_t>;

// Largest datagram any encoder emits: under a 1500-byte Ethernet MTU less
// the IPv4 and UDP headers, so nothing is fragmented.
constexpr size_t kMaxDatagram = 1472;

struct VmcOptions {
  bool arkit_names = true;  // the 52 ARKit coefficients ("perfect sync")
  bool vrm_names = true;    // Blink_L, Blink_R, A, I, U, E, O
};

// One VMC frame: /VMC/Ext/T, /VMC/Ext/Root/Pos, /VMC/Ext/Bone/Pos (Neck,
// Head), /VMC/Ext/Tra/Pos (the head in the camera's Unity world), every
// /VMC/Ext/Blend/Val, /VMC/Ext/Blend/Apply and /VMC/Ext/OK, packed in order
// into as few bundles as fit in kMaxDatagram each. Without a tracked face only
// /VMC/Ext/T and /VMC/Ext/OK (tracking status 0) are sent.
std::vector<Datagram> encode_vmc(const OutputFrame& frame, const VmcOptions& options, float time_s);

// 48 bytes: x, y, z (cm), yaw, pitch, roll (degrees) as little-endian
// doubles. Empty without a tracked pose or when any value is not finite.
Datagram encode_opentrack(const OutputFrame& frame);

// OpenSeeFace's 1785-byte per-face packet (little-endian). Empty without a
// tracked face (OpenSeeFace sends nothing then either).
constexpr size_t kOsfPacketSize = 1785;
Datagram encode_osf(const OutputFrame& frame);

}  // namespace ft

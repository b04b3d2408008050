#include "blendshapes/blendshape_set.h"

#include <algorithm>

namespace ft {

namespace {

constexpr const char* kNames[kBlendshapeCount] = {
    "eyeBlinkLeft", "eyeLookDownLeft", "eyeLookInLeft", "eyeLookOutLeft", "eyeLookUpLeft", "eyeSquintLeft",
    "eyeWideLeft", "eyeBlinkRight", "eyeLookDownRight", "eyeLookInRight", "eyeLookOutRight", "eyeLookUpRight",
    "eyeSquintRight", "eyeWideRight", "jawForward", "jawLeft", "jawRight", "jawOpen", "mouthClose",
    "mouthFunnel", "mouthPucker", "mouthLeft", "mouthRight", "mouthSmileLeft", "mouthSmileRight",
    "mouthFrownLeft", "mouthFrownRight", "mouthDimpleLeft", "mouthDimpleRight", "mouthStretchLeft",
    "mouthStretchRight", "mouthRollLower", "mouthRollUpper", "mouthShrugLower", "mouthShrugUpper",
    "mouthPressLeft", "mouthPressRight", "mouthLowerDownLeft", "mouthLowerDownRight", "mouthUpperUpLeft",
    "mouthUpperUpRight", "browDownLeft", "browDownRight", "browInnerUp", "browOuterUpLeft", "browOuterUpRight",
    "cheekPuff", "cheekSquintLeft", "cheekSquintRight", "noseSneerLeft", "noseSneerRight", "tongueOut"};

float clamp01(float v) { return std::clamp(v, 0.0f, 1.0f); }

}  // namespace

const char* blendshape_name(int index) {
  if (index < 0 || index >= kBlendshapeCount) return nullptr;
  return kNames[index];
}

bool blendshape_unobservable(int index) {
  switch (index) {
    case kEyeLookDownLeft: case kEyeLookInLeft: case kEyeLookOutLeft: case kEyeLookUpLeft:
    case kEyeLookDownRight: case kEyeLookInRight: case kEyeLookOutRight: case kEyeLookUpRight:
    case kJawForward: case kMouthDimpleLeft: case kMouthDimpleRight: case kMouthShrugLower:
    case kMouthShrugUpper: case kCheekPuff: case kCheekSquintLeft: case kCheekSquintRight: case kTongueOut:
      return true;
    default:
      return false;
  }
}

std::array<VrmExpression, 7> vrm_expressions(const BlendshapeValues& bs) {
  // Vowels from the mouth shape: A open jaw, I spread lips, U rounded closed,
  // E spread half open, O rounded open. Each takes what the ARKit set says
  // about opening (jawOpen), spreading (stretch / smile) and rounding (pucker
  // / funnel).
  float open = bs[kJawOpen];
  float spread = 0.5f * (bs[kMouthStretchLeft] + bs[kMouthStretchRight] + bs[kMouthSmileLeft] + bs[kMouthSmileRight]);
  float round = std::max(bs[kMouthPucker], bs[kMouthFunnel]);
  spread = clamp01(spread);
  return {{{"Blink_L", bs[kEyeBlinkLeft]},
           {"Blink_R", bs[kEyeBlinkRight]},
           {"A", clamp01(open * (1.0f - round) * (1.0f - 0.5f * spread))},
           {"I", clamp01(spread * (1.0f - open))},
           {"U", clamp01(round * (1.0f - open))},
           {"E", clamp01(spread * open * 2.0f * (1.0f - round))},
           {"O", clamp01(round * open * 2.0f)}}};
}

}  // namespace ft

// The 52 ARKit blendshape coefficients: their indices and Apple's names.
//
// Represents: the fixed coefficient set avatar apps expect ("perfect sync"),
// in Apple's ARFaceAnchor order (eyes, jaw, mouth, brows, cheeks, nose,
// tongue). Left/right are the subject's own, as in ARKit.
// Promises: indices and names never change (the C ABI exposes them).
// Thread safety: constant data.
#pragma once

#include <array>

namespace ft {

enum BlendshapeIndex : int {
  kEyeBlinkLeft, kEyeLookDownLeft, kEyeLookInLeft, kEyeLookOutLeft, kEyeLookUpLeft, kEyeSquintLeft, kEyeWideLeft,
  kEyeBlinkRight, kEyeLookDownRight, kEyeLookInRight, kEyeLookOutRight, kEyeLookUpRight, kEyeSquintRight,
  kEyeWideRight,
  kJawForward, kJawLeft, kJawRight, kJawOpen,
  kMouthClose, kMouthFunnel, kMouthPucker, kMouthLeft, kMouthRight, kMouthSmileLeft, kMouthSmileRight,
  kMouthFrownLeft, kMouthFrownRight, kMouthDimpleLeft, kMouthDimpleRight, kMouthStretchLeft, kMouthStretchRight,
  kMouthRollLower, kMouthRollUpper, kMouthShrugLower, kMouthShrugUpper, kMouthPressLeft, kMouthPressRight,
  kMouthLowerDownLeft, kMouthLowerDownRight, kMouthUpperUpLeft, kMouthUpperUpRight,
  kBrowDownLeft, kBrowDownRight, kBrowInnerUp, kBrowOuterUpLeft, kBrowOuterUpRight,
  kCheekPuff, kCheekSquintLeft, kCheekSquintRight,
  kNoseSneerLeft, kNoseSneerRight,
  kTongueOut,
  kBlendshapeCount
};

using BlendshapeValues = std::array<float, kBlendshapeCount>;

// Apple's name of coefficient i ("eyeBlinkLeft", ...); nullptr out of range.
const char* blendshape_name(int index);

// True for the coefficients 68 landmarks cannot observe (gaze, jaw forward,
// dimples, shrugs, cheek puff / squint, tongue): they are always 0.
bool blendshape_unobservable(int index);

// The VRM 0.x preset expressions derived from the ARKit set, for avatars
// without perfect sync: Blink_L, Blink_R, A, I, U, E, O.
struct VrmExpression {
  const char* name;
  float value;
};
std::array<VrmExpression, 7> vrm_expressions(const BlendshapeValues& bs);

}  // namespace ft

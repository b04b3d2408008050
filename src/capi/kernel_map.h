// The C ABI's animation-unit indices, motion models and jaw conventions as the kernel's.
//
// Represents: the one place FT_AU_* and ft_motion_model meet the kernel's
// kAu* constants (kernel/animation_units.h), ft::MotionModel and ft::JawConvention. Each has the
// numeric value of its public counterpart, checked here at compile time, so
// ft_state.au is the kernel's array in the same order and a motion model or a
// jaw convention maps by a cast.
// Thread safety: pure functions.
#pragma once

#include "facetrack.h"
#include "kernel/animation_units.h"
#include "kernel/face_kernel.h"

namespace ft {

#define FT_AU_SAME(index, code) static_assert((index) == (code), #code)
FT_AU_SAME(kAuUpperLipRaiser, FT_AU_UPPER_LIP_RAISER);
FT_AU_SAME(kAuJawDrop, FT_AU_JAW_DROP);
FT_AU_SAME(kAuLipStretcher, FT_AU_LIP_STRETCHER);
FT_AU_SAME(kAuBrowLowerer, FT_AU_BROW_LOWERER);
FT_AU_SAME(kAuLipCornerDepressor, FT_AU_LIP_CORNER_DEPRESSOR);
FT_AU_SAME(kAuOuterBrowRaiser, FT_AU_OUTER_BROW_RAISER);
FT_AU_SAME(kAuEyesClosed, FT_AU_EYES_CLOSED);
FT_AU_SAME(kAuLidTightener, FT_AU_LID_TIGHTENER);
FT_AU_SAME(kAuNoseWrinkler, FT_AU_NOSE_WRINKLER);
FT_AU_SAME(kAuLipPresser, FT_AU_LIP_PRESSER);
FT_AU_SAME(kAuUpperLidRaiser, FT_AU_UPPER_LID_RAISER);
FT_AU_SAME(kAuLeftEyeClosed, FT_AU_LEFT_EYE_CLOSED);
FT_AU_SAME(kAuRightEyeClosed, FT_AU_RIGHT_EYE_CLOSED);
FT_AU_SAME(kAuCount, FT_AU_COUNT);
#undef FT_AU_SAME

static_assert(static_cast<int32_t>(MotionModel::kZeroOrder) == FT_MOTION_ZERO_ORDER, "FT_MOTION_ZERO_ORDER");
static_assert(static_cast<int32_t>(MotionModel::kConstantVelocity) == FT_MOTION_CONSTANT_VELOCITY,
              "FT_MOTION_CONSTANT_VELOCITY");

static_assert(static_cast<int32_t>(JawConvention::kOutline) == FT_JAW_OUTLINE, "FT_JAW_OUTLINE");
static_assert(static_cast<int32_t>(JawConvention::kSurface) == FT_JAW_SURFACE, "FT_JAW_SURFACE");

inline JawConvention core_jaw_convention(int32_t jaw) { return static_cast<JawConvention>(jaw); }

inline MotionModel core_motion_model(int32_t model) { return static_cast<MotionModel>(model); }
inline int32_t public_motion_model(MotionModel model) { return static_cast<int32_t>(model); }

}  // namespace ft

// The kernel's animation units: indices into KernelResult::au / au_std (and
// SyntheticFrame::au), and their number.
//
// Represents: which measured coefficient sits where. Values 0 = neutral, about
// 1 = full extent; the three eye closures are measured on the lid landmarks
// (EyeClosureMeter), the others are Candide-3 animation-unit coefficients.
// The order is the public ft_state.au order, checked at compile time in
// src/capi/kernel_map.h, so the C ABI copies the array as it is.
// Thread safety: constants.
#pragma once

namespace ft {

constexpr int kAuUpperLipRaiser = 0;      // Candide AUV0,  FACS AU10
constexpr int kAuJawDrop = 1;             // Candide AUV11, FACS AU26/27
constexpr int kAuLipStretcher = 2;        // Candide AUV2,  FACS AU20
constexpr int kAuBrowLowerer = 3;         // Candide AUV3,  FACS AU4
constexpr int kAuLipCornerDepressor = 4;  // Candide AUV14, FACS AU13/15
constexpr int kAuOuterBrowRaiser = 5;     // Candide AUV5,  FACS AU2
constexpr int kAuEyesClosed = 6;          // mean of the two eyes' closures
constexpr int kAuLidTightener = 7;        // Candide AUV7,  FACS AU7
constexpr int kAuNoseWrinkler = 8;        // Candide AUV8,  FACS AU9
constexpr int kAuLipPresser = 9;          // Candide AUV9,  FACS AU23/24
constexpr int kAuUpperLidRaiser = 10;     // Candide AUV10, FACS AU5
constexpr int kAuLeftEyeClosed = 11;      // subject's left eye (iBUG 42-47 lids)
constexpr int kAuRightEyeClosed = 12;     // subject's right eye (iBUG 36-41 lids)
constexpr int kAuCount = 13;

}  // namespace ft

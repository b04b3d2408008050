#include "face3d/correspondence.h"

namespace ft {

namespace {

constexpr LandmarkVertex V(int a) { return {a, a, 0.0, false}; }
constexpr LandmarkVertex B(int a, int b, double w) { return {a, b, w, false}; }
constexpr LandmarkVertex J(int a, int b, double w) { return {a, b, w, true}; }

// Subject's right is -X in Candide-3 (vertices 34-66 mirror 1-33), and it is
// where iBUG starts (image left when the subject faces the camera).
constexpr std::array<LandmarkVertex, kLandmarkCount> kTable = {{
    // 0-8: jaw, subject's right ear level down to the chin (arc-length blends)
    J(62, 62, 0.0), J(62, 61, 0.405), J(62, 61, 0.810), J(61, 63, 0.240), J(61, 63, 0.690),
    J(63, 65, 0.146), J(63, 65, 0.595), J(65, 10, 0.090), J(10, 10, 0.0),
    // 9-16: jaw, chin up to the subject's left ear level
    J(10, 32, 0.910), J(32, 30, 0.405), J(32, 30, 0.854), J(30, 28, 0.310), J(30, 28, 0.760),
    J(28, 29, 0.190), J(28, 29, 0.595), J(29, 29, 0.0),
    // 17-21: right eyebrow, outer to inner; 22-26: left eyebrow, inner to outer
    V(48), B(48, 49, 0.5), V(49), B(49, 50, 0.5), V(50),
    V(17), B(17, 16, 0.5), V(16), B(16, 15, 0.5), V(15),
    // 27-30: nose bridge (sellion) down to the tip; 31-35: nose base, right to left
    V(4), V(94), B(94, 5, 0.5), V(5),
    V(112), B(112, 6, 0.5), V(6), B(6, 111, 0.5), V(111),
    // 36-41: right eye: outer corner, upper lid (outer, inner), inner corner, lower lid (inner, outer)
    V(53), V(98), V(106), V(56), V(108), V(100),
    // 42-47: left eye: inner corner, upper lid (inner, outer), outer corner, lower lid (outer, inner)
    V(23), V(105), V(97), V(20), V(99), V(107),
    // 48-59: outer lip from the right corner, over the upper lip, back under the lower lip.
    // The outer corners sit 37.5 % of the way from Candide's lip corner
    // (64/31) to its inner corner (89/88): the model's corner vertices gave a
    // mouth ~4 px wider than annotated; the weight was picked together with
    // the far corner's slide (KernelConfig::mouth_corner_far_slide) on the
    // even half of the 300-W training faces and checked on the odd half
    // (docs/kernel.md, Table 3; the test faces were not used to pick it).
    B(64, 89, 0.375), V(80), V(66), V(7), V(33), V(79), B(31, 88, 0.375), V(85), B(85, 8, 0.5), V(8), B(8, 86, 0.5), V(86),
    // 60-67: inner lip from the right corner, upper then lower
    V(89), V(82), V(87), V(81), V(88), V(83), V(40), V(84),
}};

constexpr std::array<int, 4> kLeftPupil = {{67, 68, 71, 72}};
constexpr std::array<int, 4> kRightPupil = {{69, 70, 73, 74}};

}  // namespace

const std::array<LandmarkVertex, kLandmarkCount>& ibug68_to_candide3() { return kTable; }
const std::array<int, 4>& left_pupil_vertices() { return kLeftPupil; }
const std::array<int, 4>& right_pupil_vertices() { return kRightPupil; }

}  // namespace ft

#pragma once
// The costs of DESIGN §5 on decoded, un-normalised motion (one window, the network's layout:
// channels x frames, channel c of frame t at c * frames + t), with their gradients. Lengths
// are in centimetres and turning in degrees inside the costs, so that the four terms have
// comparable sizes with unit weights.
//
//  foot:       at frames t with contact label 1 (t + 1 < frames, both real), the foot joint's
//              world displacement from t to t+1, in local terms
//              e = l[t+1] + v[t] - turn(w[t]) l[t] (x, z) and l[t+1] - l[t] (y), squared.
//  floor:      min(y, 0)^2 of the four foot joints on real frames (the floor is y = 0).
//  bone:       (|l_j - l_parent(j)| - L_j)^2 over the profile's bones and real frames.
//  trajectory: (vx, vz, w) against the target's, squared, on real frames.
// Each cost is the mean of its squared terms, times its weight; the total is their sum.
#include <vector>

#include "strider/motion/features.h"

namespace strider::synth {

struct ConstraintWeights {
  double foot = 1, floor = 1, bone = 1, trajectory = 1;
};

// What the motion should satisfy, per window.
struct ConstraintTargets {
  std::vector<float> contacts;      // 4 x frames: left ankle, left toe, right ankle, right toe
  std::vector<float> trajectory;    // 3 x frames: root vx, vz (m/frame), turning (rad/frame)
  std::vector<float> mask;          // frames: 1 on real frames
};

struct ConstraintCosts {
  double foot = 0, floor = 0, bone = 0, trajectory = 0;
  double total() const { return foot + floor + bone + trajectory; }
  double bone_length_error_cm = 0;  // mean |length - L| over bones and real frames (unweighted)
};

// The costs of motion `v` (profile.channels() x frames). `bone_lengths` has one entry per
// profile joint (metres; the first, the hips', unused). Accumulates the gradient of the total
// with respect to v into `dv` when not null (same layout).
template <class T>
ConstraintCosts constraint_costs(const T* v, int frames, const SkeletonProfile& profile, const std::vector<double>& bone_lengths,
                                 const ConstraintTargets& targets, const ConstraintWeights& weights, T* dv);

// Bone lengths (metres) between each profile joint and its profile parent in the first frame
// of `skeleton` (0 for the hips).
std::vector<double> profile_bone_lengths(const BvhDocument& skeleton, const SkeletonProfile& profile);

}  // namespace strider::synth

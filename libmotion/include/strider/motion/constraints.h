#pragma once
// The costs of docs/design.md §5 on decoded, un-normalised motion (one window, the network's
// layout: channels x frames, channel c of frame t at c * frames + t), with their gradients. Lengths
// are in centimetres and turning in degrees inside the costs, so that the four terms have
// comparable sizes with unit weights.
//
//  foot:       at frames t with contact weight u > 0 (t + 1 < frames, both real), the foot
//              joint's world displacement from t to t+1, in local terms
//              e = l[t+1] + v[t] - turn(w[t]) l[t] (x, z) and l[t+1] - l[t] (y), squared and
//              weighted by u; the mean is over the weights (sum u e^2 / sum u).
//  floor:      min(y, 0)^2 of the four foot joints on real frames (the floor is y = 0).
//  bone:       (|l_j - l_parent(j)| - L_j)^2 over the profile's bones and real frames.
//  trajectory: (vx, vz, w) against the target's, squared, on real frames.
// Each cost is the mean of its squared terms, times its weight; the total is their sum.
#include <cmath>
#include <vector>

#include "strider/motion/features.h"

namespace strider::motion {

struct ConstraintWeights {
  double foot = 1, floor = 1, bone = 1, trajectory = 1;
};

// What the motion should satisfy, per window.
struct ConstraintTargets {
  // 4 x frames: left ankle, left toe, right ankle, right toe. Labels (0 or 1), or the weights
  // in [0, 1] of faded_contacts: the foot cost weighs each step by it (clamped to [0, 1]).
  std::vector<float> contacts;
  std::vector<float> trajectory;  // 3 x frames: root vx, vz (m/frame), turning (rad/frame)
  std::vector<float> mask;        // frames: 1 on real frames
};

struct ConstraintCosts {
  double foot = 0, floor = 0, bone = 0, trajectory = 0;
  double total() const { return foot + floor + bone + trajectory; }
  double bone_length_error_cm = 0;  // mean |length - L| over bones and real frames (unweighted)
};
// The mean of each cost (and of the bone-length error) over several windows.
ConstraintCosts mean_costs(const std::vector<ConstraintCosts>& each);

// Contact weights from contact labels (k x frames, label > 0.5 planted; `mask` 1 on real
// frames): 1 inside a run of planted real frames, easing in and out over `fade_frames` frames at
// each contact change (sin^2 of (d + 1) / (fade_frames + 1) quarter turns, d the frames to the
// nearer change: 0.25, 0.75 for 2), 0 elsewhere. A run's end at the window's first or last real
// frame is no change and stays at 1. With fade_frames 0 the labels come back as 0 and 1.
// Why: a foot pinned at full weight up to its last contact frame is released all at once, and
// its speed snaps from still to a swing in one frame where mocap's ramps over several.
std::vector<float> faded_contacts(const std::vector<float>& labels, const std::vector<float>& mask,
                                  int frames, int fade_frames);

// How far a joint moves in the world from frame t to t+1 (metres, in the local frame of t+1):
// for the joint whose local x channel is c, with the root channels from `root` (vx, vz,
// turning), (l[t+1] + v[t] - turn(w[t]) l[t]) in x and z and l[t+1] - l[t] in y. Zero for a
// planted foot; the foot cost's residual and the relabelling's speed test.
template <class T>
motion::vec3 foot_step(const T* v, int frames, int c, int root, int t) {
  auto at = [&](int ch, int f) { return double(v[std::size_t(ch) * frames + f]); };
  const double w = at(root + 2, t), cw = std::cos(w), sw = std::sin(w);
  const double x0 = at(c, t), z0 = at(c + 2, t);
  return {at(c, t + 1) + at(root, t) - (cw * x0 + sw * z0), at(c + 1, t + 1) - at(c + 1, t),
          at(c + 2, t + 1) + at(root + 1, t) - (-sw * x0 + cw * z0)};
}

// The costs of motion `v` (profile.channels() x frames). `bone_lengths` has one entry per
// profile joint (metres; the first, the hips', unused). Accumulates the gradient of the total
// with respect to v into `dv` when not null (same layout).
template <class T>
ConstraintCosts constraint_costs(const T* v, int frames, const motion::SkeletonProfile& profile,
                                 const std::vector<double>& bone_lengths,
                                 const ConstraintTargets& targets, const ConstraintWeights& weights,
                                 T* dv);

// Bone lengths (metres in the features' frame: scaled by profile.body_scale) between each
// profile point and its profile parent in the first frame of `skeleton` (0 for the hips).
std::vector<double> profile_bone_lengths(const motion::BvhDocument& skeleton,
                                         const motion::SkeletonProfile& profile);

}  // namespace strider::motion

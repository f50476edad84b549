#pragma once
// Positions -> BVH (docs/design.md §7): the rotations and root translation of a target skeleton
// that put its profile joints on given world positions, frame by frame, in the target's own channel
// layout, so the result imports like any file of that skeleton.
//
// Per frame, parents before children: the node nearest the root that has position channels, on
// the path from the root to the profile's first joint (the hips), gets the translation that
// puts the hips on their target; every profile joint with profile children gets the world
// rotation that turns the directions to those children (through any joints in between, at
// their source rotation) onto the target directions: the smallest such turn of the source
// rotation when there is one child (so the source's twist is kept), the best-fit rotation
// (Kabsch) when there are several. A leg (the hip point whose one child is the knee whose one
// child is an ankle of profile.contacts) aims its thigh instead at the knee that lets the shin,
// at its own length, end on the ankle's target, in the plane the targets bend the knee in, so
// that targets whose lengths do not match the skeleton's (a repaired or synthesised motion)
// still put the feet where they plant them; near full extension, where a tiny mismatch would
// swing such a knee far, it moves at most twice what the ankle would otherwise miss. Every
// other channel keeps the source's value. Angles are
// written continuous with the previous frame's. Positions say nothing about the twist of a
// bone with one child: it is the source frame's (a rest frame gives the smallest turn from
// rest, which unlike turning from the previous frame does not drift over a long take).
#include <vector>

#include "strider/motion/profile.h"

namespace strider::motion {

struct IkResult {
  BvhDocument motion;
  double mean_error_m = 0, max_error_m = 0;  // profile joints' distance to their targets
};

// `skeleton` gives the joint tree, OFFSETs, channel layout and source values: output frame f
// starts from its frame min(f, frame_count - 1) (one rest frame is enough). `targets` holds
// frames x J positions of the profile's points in the features' frame (metres, Y up, scaled by
// profile.body_scale: profile_positions of profile.h), J = profile.joints.size(). Points
// without a joint of their own (SkeletonProfile::is_virtual) are not fitted; the errors are
// in metres of the file's own scale.
// The result has `frames` frames of `frame_time` seconds. Throws std::runtime_error if the
// skeleton does not fit the profile, or std::invalid_argument for a bad target count.
IkResult fit_positions(const BvhDocument& skeleton, const SkeletonProfile& profile,
                       const std::vector<vec3>& targets, int frames, double frame_time);

}  // namespace strider::motion

#pragma once
// Retargeting (docs/design.md §12): one take's motion on another humanoid skeleton, written with
// the target's hierarchy, offsets, names, channel layout, unit and up axis.
//
// Both skeletons are seen through their humanoid mappings (humanoid.h). Source world coordinates
// are turned onto the target's up axis (up_axis_rotation, edit.h) and scaled to its unit.
// Per frame, parents first, every mapped target bone gets the world rotation of its source bone
// (the change from the source's rest, carried over), first turned so that the target's rest
// bone direction (towards the next mapped bone) lies on the source's rest direction and the
// rest's body axis least parallel to it (up the spine, or across the shoulders) on the
// source's, so the turn about the bone is fixed too, and then
// swung onto the source's current direction of that bone, so that zero-length and unmapped
// joints between mapped bones, T-, A- or any rest poses do not bend the result. The Hips get
// the rotation that best fits the two hip sockets and the spine (Kabsch). The Hips' world
// position is the source's scaled by the ratio of the legs' hip-to-ankle lengths; the joint
// that carries it is the Hips, or the nearest ancestor with position channels. Unmapped target
// joints (fingers, twist, helpers, a floor root) stay at rest (zero rotation, OFFSET position),
// except unmapped joints between mapped bones that the source has by the same name (CMU's
// LHipJoint, Neck), which turn as the source's do. Last, two-bone leg IK puts each ankle on the
// source's ankle (scaled like the hips) in every frame, so planted feet stay planted.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "strider/motion/humanoid.h"

namespace strider::motion {

struct RetargetResult {
  BvhDocument motion;          // the target skeleton with the source's frames and frame time
  HumanoidMap source, target;  // the mappings used
  double leg_ratio = 1;        // target over source hip-to-ankle length (metres)
};

// Retargets `source` onto `target`'s skeleton (its motion is not used; its rest pose is).
// `source_map` / `target_map`, when given, are user mappings (apply_mapping) instead of
// detection; `*_name` name the files (or the mapping files) in errors. Throws HumanoidError
// if either skeleton is not a humanoid or a mapping does not fit, std::invalid_argument if the
// source has no frames.
RetargetResult retarget(const BvhDocument& source, const std::string& source_name,
                        const BvhDocument& target, const std::string& target_name,
                        const std::optional<nlohmann::json>& source_map = std::nullopt,
                        const std::optional<nlohmann::json>& target_map = std::nullopt);

}  // namespace strider::motion

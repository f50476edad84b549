#pragma once
// Forward kinematics over a BVH document: local and world transforms of every node (joints and
// End Sites), for one frame or all frames. Units are the file's; rotations follow rotation.h.
#include <vector>

#include "strider/motion/bvh.h"

namespace strider::motion {

struct Transform {
  quat rotation;
  vec3 translation;
};

// The local transform of node `j` in the frame whose values are `row` (channel_count values):
// translation = OFFSET with each position channel replacing the component it names; rotation =
// the rotation channels composed in file order (degrees in the row).
Transform local_transform(const BvhJoint& joint, const double* row);

// Channel indices (within the joint) of its rotation channels, in file order.
std::vector<int> rotation_channels(const BvhJoint& joint);
// Writes the local rotation q into the joint's rotation channels of `row` (degrees, in the
// joint's own order), picking among the equivalent angle triples the one closest to the
// joint's angles in `near_row` (zeros when null; may be `row` itself) so curves stay
// continuous. Returns false, leaving the row as it was, unless the joint has exactly three
// rotation channels.
bool set_local_rotation(const BvhJoint& joint, double* row, quat q, const double* near_row);
// Writes the components of `translation` that the joint has position channels for.
void set_local_translation(const BvhJoint& joint, double* row, vec3 translation);

// World transforms of all nodes: frames x nodes, row-major (node index = document order).
struct WorldMotion {
  int frames = 0;
  int nodes = 0;
  std::vector<quat> rotations;
  std::vector<vec3> positions;
  const vec3* positions_at(int frame) const {
    return positions.data() + static_cast<std::size_t>(frame) * nodes;
  }
  const quat* rotations_at(int frame) const {
    return rotations.data() + static_cast<std::size_t>(frame) * nodes;
  }
};

// World transforms of every node in frame `frame`, into arrays of doc.joints.size() entries.
void forward_kinematics_frame(const BvhDocument& doc, int frame, quat* rotations, vec3* positions);
// World transforms of every node in every frame.
WorldMotion forward_kinematics(const BvhDocument& doc);
// World positions of the rest pose (OFFSETs only, no channels), one per node.
std::vector<vec3> rest_positions(const BvhDocument& doc);

}  // namespace strider::motion

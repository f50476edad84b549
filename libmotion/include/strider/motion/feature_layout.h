#pragma once
// The channel layout of the features (features.h, docs/design.md §3): which of a frame's values
// are the points, the root motion and the contacts, for a profile of J points.
#include <stdexcept>
#include <string>

namespace strider::motion {

// The network's view of a frame for J joints, built from named blocks with a running offset:
//   positions   3 (J + 1)  local x, y, z of the reference point, then of each profile joint (m)
//   root        3          root velocity along local x and z (m/frame), turning about +Y
//                          (rad/frame)
//   contacts    4          left ankle, left toe, right ankle, right toe (0 or 1)
// The root and contact blocks together are the 7 trajectory channels (the regressor's input).
struct FeatureLayout {
  static constexpr int kRootChannels = 3, kContactChannels = 4;
  static constexpr int kTrajectoryChannels = kRootChannels + kContactChannels;
  int joints = 0;                             // J
  int positions = 0, root = 0, contacts = 0;  // the first channel of each block
  int channels = 0;                           // all of them: 3 (J + 1) + 7 (73 for J = 21)

  explicit FeatureLayout(int joint_count) : joints(joint_count) {
    int offset = 0;
    auto block = [&](int size) {
      const int start = offset;
      offset += size;
      return start;
    };
    positions = block(3 * (joints + 1));
    root = block(kRootChannels);
    contacts = block(kContactChannels);
    channels = offset;
    if (joints < 1 || channels != 3 * (joints + 1) + kTrajectoryChannels)
      throw std::logic_error("feature layout: bad joint count " + std::to_string(joint_count));
  }
  // The layout of `channel_count` channels; throws std::invalid_argument unless it is
  // 3 (J + 1) + 7 for some J >= 1.
  static FeatureLayout of_channels(int channel_count) {
    const int rest = channel_count - kTrajectoryChannels;
    if (rest < 6 || rest % 3 != 0)
      throw std::invalid_argument(std::to_string(channel_count) +
                                  " channels are not a feature layout (3 (J + 1) + 7)");
    return FeatureLayout(rest / 3 - 1);
  }
  int point(int p) const { return positions + 3 * p; }  // x of point p: 0 reference, j + 1 joint j
  int position(int j) const { return point(j + 1); }    // x of profile joint j
  int root_vx() const { return root; }
  int root_vz() const { return root + 1; }
  int turning() const { return root + 2; }
  int contact(int k) const { return contacts + k; }  // k: left ankle, left toe, right ankle, toe
  int trajectory() const { return root; }            // first of the 7 trajectory channels
};

}  // namespace strider::motion

// A take made ready for drawing: positions in metres, the path node, bones, planted feet.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>

#include "strider/common/text.h"
#include "strider/motion/edit.h"
#include "strider/motion/info.h"
#include "strider/motion/kinematics.h"
#include "strider/motion/profile.h"
#include "strider/render/render.h"

namespace strider::render {

namespace {

std::optional<motion::SkeletonProfile> fitting_profile(const motion::BvhDocument& doc,
                                                       const std::string& label,
                                                       const std::string& profiles_dir) {
  if (profiles_dir.empty()) return std::nullopt;
  try {
    return profile_for_doc(doc, label, {"", profiles_dir});
  } catch (const std::runtime_error&) {
    return std::nullopt;  // not a humanoid (or no profile can be read): no feet, guess units
  }
}

// World positions of every node in file units, frames x nodes; a take without frames gives its
// rest pose as its one frame.
std::vector<motion::vec3> node_positions(const motion::BvhDocument& doc, int& frames) {
  if (doc.frame_count == 0) {
    frames = 1;
    return rest_positions(doc);
  }
  frames = doc.frame_count;
  return forward_kinematics(doc).positions;
}

// Median over frames of the vertical extent of all nodes (as info.h's summary measures height).
double median_height(const FigureTrack& t) {
  std::vector<double> extents;
  for (int f = 0; f < t.frames; ++f) {
    double lo = INFINITY, hi = -INFINITY;
    for (int n = 0; n < t.nodes; ++n) {
      lo = std::min(lo, t.at(f)[n].y);
      hi = std::max(hi, t.at(f)[n].y);
    }
    extents.push_back(hi - lo);
  }
  std::nth_element(extents.begin(), extents.begin() + std::ptrdiff_t(extents.size() / 2),
                   extents.end());
  return extents.empty() ? 0 : extents[extents.size() / 2];
}

// The first node whose ground position moves by more than 1 cm over the take: Bandai files
// keep their ROOT at the origin and move the hips, so the root is not always what travels.
int first_moving_node(const FigureTrack& t) {
  for (int n = 0; n < t.nodes; ++n)
    for (int f = 1; f < t.frames; ++f) {
      const motion::vec3 d = t.at(f)[n] - t.at(0)[n];
      if (std::hypot(d.x, d.z) > 0.01) return n;
    }
  return 0;
}

int find_head(const motion::BvhDocument& doc) {
  for (std::size_t j = 0; j < doc.joints.size(); ++j) {
    if (!doc.joints[j].end_site && ascii_lowercase(doc.joints[j].name) == "head") return int(j);
  }
  return -1;
}

// A parent-to-child line is a bone unless its length changes by more than 10 cm over the take
// or it is longer than half the figure: then it is a translation (a static ROOT to the moving
// hips), and drawing it would draw a line across the floor.
std::vector<std::uint8_t> find_bones(const FigureTrack& t) {
  std::vector<std::uint8_t> bone(std::size_t(t.nodes), 0);
  for (int n = 0; n < t.nodes; ++n) {
    const int p = t.parents[std::size_t(n)];
    if (p < 0) continue;
    double lo = INFINITY, hi = 0;
    for (int f = 0; f < t.frames; ++f) {
      const double len = length(t.at(f)[n] - t.at(f)[p]);
      lo = std::min(lo, len);
      hi = std::max(hi, len);
    }
    bone[std::size_t(n)] = hi - lo <= 0.10 && hi <= 0.5 * std::max(t.height_m, 0.5);
  }
  return bone;
}

// Planted by the features' rule (motion::is_planted); speed by forward difference, backward on
// the last frame.
void find_planted(FigureTrack& t, const motion::FeatureOptions& c) {
  t.planted.assign(std::size_t(t.frames) * t.feet.size(), 0);
  for (int f = 0; f < t.frames; ++f)
    for (std::size_t k = 0; k < t.feet.size(); ++k) {
      const int n = t.feet[k];
      const int a = f + 1 < t.frames ? f : std::max(f - 1, 0), b = std::min(a + 1, t.frames - 1);
      const double speed = a == b ? 0 : length(t.at(b)[n] - t.at(a)[n]) / t.frame_time;
      t.planted[std::size_t(f) * t.feet.size() + k] =
          motion::is_planted(int(k), speed, t.at(f)[n].y, c);
    }
}

}  // namespace

FigureTrack make_track(const Take& take, const std::string& profiles_dir,
                       const motion::FeatureOptions& contact) {
  const motion::BvhDocument& doc = take.doc;
  FigureTrack t;
  t.label = take.label;
  t.frame_time = doc.frame_time;
  t.nodes = int(doc.joints.size());
  for (const auto& j : doc.joints) t.parents.push_back(j.parent);
  t.positions = node_positions(doc, t.frames);

  const auto profile = fitting_profile(doc, take.label, profiles_dir);
  if (profile && !(profile->up == motion::SignedAxis{1, 1})) {
    const motion::quat up = motion::up_axis_rotation(profile->up, {1, 1});
    for (motion::vec3& p : t.positions) p = rotate(up, p);
  }
  const double height_units = median_height(t);
  t.metres_per_unit =
      profile ? profile->metres_per_unit : motion::guess_length_unit(height_units).metres;
  for (motion::vec3& p : t.positions) p = p * t.metres_per_unit;
  t.height_m = height_units * t.metres_per_unit;

  t.head = find_head(doc);
  t.bone = find_bones(t);
  if (profile) {
    t.profile = profile->name;
    const auto map = map_profile(*profile, doc, take.label);
    t.path_node = map[0];
    for (int c : profile->contacts) t.feet.push_back(map[std::size_t(c)]);
  } else {
    t.path_node = first_moving_node(t);
  }
  find_planted(t, contact);
  return t;
}

int FigureTrack::frame_at(double time) const {
  return std::clamp(int(std::lround(time / frame_time)), 0, frames - 1);
}

bool FigureTrack::ended_at(double time) const { return time > duration() + frame_time / 2; }

}  // namespace strider::render

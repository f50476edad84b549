#include "strider/motion/prep.h"

#include <omp.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <map>
#include <regex>
#include <set>
#include <stdexcept>

#include "strider/common/fileio.h"
#include "strider/common/random.h"
#include "strider/common/text.h"
#include "strider/motion/edit.h"
#include "strider/motion/humanoid.h"
#include "strider/motion/kinematics.h"

namespace strider::motion {

namespace {
// The label regex in libstdc++'s polynomial mode (a breadth-first matcher): matching time grows
// with the name's length times the pattern's size, never exponentially, so nested repeats such
// as "(a+)+$" cannot hang on a long file name. The price: no back-references.
#ifndef __GLIBCXX__
#error "label regexes need libstdc++'s std::regex_constants::__polynomial"
#endif
std::regex compile_label_regex(const std::string& pattern, const std::string& where) {
  try {
    return std::regex(pattern, std::regex::ECMAScript | std::regex_constants::__polynomial);
  } catch (const std::regex_error& e) {
    if (e.code() == std::regex_constants::error_complexity)
      throw settings::SettingsError(where +
                                    ": label_regex: back-references (\\1 ...) are not "
                                    "supported: the matcher must stay linear in the name");
    throw settings::SettingsError(where + ": label_regex: " + e.what());
  }
}

// Throws SettingsError naming `where` unless `regex` compiles and has the groups named.
void check_label_rule(const std::string& regex, int content_group, int style_group,
                      const std::string& where) {
  const std::size_t groups = compile_label_regex(regex, where).mark_count();
  if (std::size_t(content_group) > groups || std::size_t(style_group) > groups)
    throw settings::SettingsError(
        where + ": content_group and style_group must be groups of label_regex (it has " +
        std::to_string(groups) + ")");
}

const settings::Schema<LabelRule>& label_rule_settings() {
  static const auto schema = [] {
    settings::Schema<LabelRule> s("a label rule");
    s.text("label_regex", &LabelRule::label_regex, "Regex on the file name")
        .integer("content_group", &LabelRule::content_group, 0, 99,
                 "Group with the content (0: none)")
        .integer("style_group", &LabelRule::style_group, 0, 99, "Group with the style (0: none)")
        .rule([](const LabelRule& r, const std::string& where) {
          check_label_rule(r.label_regex, r.content_group, r.style_group, where);
        });
    return s;
  }();
  return schema;
}

}  // namespace

const settings::Schema<PrepConfig>& prep_settings() {
  static const auto schema = [] {
    settings::Schema<PrepConfig> s("the prep config");
    s.number("fps", &PrepConfig::fps, 1, 1000, "Frame rate the takes are resampled to")
        .integer("window", &PrepConfig::window, 2, 100000, "Frames per window (even)")
        .integer("stride", &PrepConfig::stride, 1, 100000, "Frames between window starts")
        .flag("mirror", &PrepConfig::mirror, "Also add every window mirrored left to right")
        .integer("proportion_copies", &PrepConfig::proportion_copies, 0, 16,
                 "Also add this many copies of every take with its bone lengths varied")
        .number("proportion_jitter", &PrepConfig::proportion_jitter, 0, 1,
                "Spread of the varied bone lengths (0.12: each bone x 1/1.12 to 1.12)")
        .number("placement_jitter_deg", &PrepConfig::placement_jitter_deg, 0, 30,
                "Varied copies also turn the place of every torso point, hip socket, shoulder "
                "and toe on its parent by up to this angle (degrees; 0: as they are)")
        .number("hips_shift_m", &PrepConfig::hips_shift_m, 0, 0.3,
                "Varied copies also move the hips joint along the pelvis, towards the spine or "
                "away, by up to this (m, canonical body; 0: as it is)")
        .number("shoulder_jitter", &PrepConfig::shoulder_jitter, 0, 3,
                "Varied copies also scale the bones from the chest to the clavicle and from the "
                "clavicle to the shoulder by up to 1 + this, or its inverse (0: as "
                "proportion_jitter makes them)")
        .number("arm_swing_deg", &PrepConfig::arm_swing_deg, 0, 90,
                "Varied copies also swing their upper arms on slow seeded courses, by up to "
                "this angle per rotation channel (degrees; 0: as they are)")
        .number("leg_swing_deg", &PrepConfig::leg_swing_deg, 0, 90,
                "Varied copies also swing their upper legs on slow seeded courses, by up to "
                "this angle per rotation channel (degrees; 0: as they are)")
        .number("joint_swing_deg", &PrepConfig::joint_swing_deg, 0, 90,
                "Varied copies also swing their clavicles, elbows, knees and ankles on slow "
                "seeded courses, by up to this angle per rotation channel (degrees; 0: as they "
                "are)")
        .number("torso_swing_deg", &PrepConfig::torso_swing_deg, 0, 90,
                "Varied copies also swing their spine, chest and neck on slow seeded courses, by "
                "up to this angle per rotation channel (degrees; 0: as they are)")
        .number("swing_shortest_period_s", &PrepConfig::swing_shortest_period_s,
                kShortestSwingPeriodS, kLongestSwingPeriodS,
                "The swings' periods are drawn from this to 4 s (s; 1: slow courses only, "
                "shorter ones also swing a limb out and back as a punch or a kick does)")
        .number("speed_jitter", &PrepConfig::speed_jitter, 0, 1,
                "Varied copies also play their take faster or slower, by up to 1 + this or its "
                "inverse (0: at the take's own speed)")
        .number("canonical_leg_length_m", &PrepConfig::canonical_leg_length_m, 0, 10,
                "Every body is scaled so its legs (hip to ankle) have this length (m; 0: as "
                "they are)")
        .number(
            "reference_sigma_frames", [](auto& c) -> auto& { return c.features.reference_sigma; },
            0, 1000, "Gaussian smoothing (frames) of the reference point")
        .number(
            "facing_sigma_frames", [](auto& c) -> auto& { return c.features.facing_sigma; }, 0,
            1000, "Gaussian smoothing (frames) of the facing direction")
        .number(
            "contact_speed_m_s", [](auto& c) -> auto& { return c.features.contact_speed; }, 0, 100,
            "A foot joint slower than this (m/s) ...")
        .number(
            "contact_height_ankle_m",
            [](auto& c) -> auto& { return c.features.contact_height_ankle; }, 0, 10,
            "... and an ankle lower than this (m) is planted")
        .number(
            "contact_height_toe_m", [](auto& c) -> auto& { return c.features.contact_height_toe; },
            0, 10, "... and a toe lower than this (m)")
        .text("label_regex", &PrepConfig::label_regex,
              "Regex on the file name whose groups give the content and style labels")
        .integer("content_group", &PrepConfig::content_group, 0, 99,
                 "Group of label_regex with the content (0: none)")
        .integer("style_group", &PrepConfig::style_group, 0, 99,
                 "Group of label_regex with the style (0: none)")
        .list("more_labels", &PrepConfig::more_labels, label_rule_settings(),
              "Further {label_regex, content_group, style_group} rules, tried in order when "
              "label_regex does not match")
        .rule([](const PrepConfig& c, const std::string& where) {
          if (c.window % 2 != 0)
            throw settings::SettingsError(where + ": window must be even, got " +
                                          std::to_string(c.window));
          check_label_rule(c.label_regex, c.content_group, c.style_group, where);
        });
    return s;
  }();
  return schema;
}

std::vector<std::string> collect_bvh_files(const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  for (const auto& in : inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      std::vector<std::string> found;
      for (const auto& e : fs::recursive_directory_iterator(in))
        if (e.is_regular_file() && e.path().extension() == ".bvh")
          found.push_back(e.path().string());
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::exists(in, ec)) {
      files.push_back(in);
    } else {
      throw std::runtime_error(in + ": no such file or directory");
    }
  }
  return files;
}

namespace {
bool is_json_path(const std::string& name) {
  return name.size() > 5 && name.compare(name.size() - 5, 5, ".json") == 0;
}
}  // namespace

SkeletonProfile resolve_profile(const std::string& name_or_path, const std::string& profiles_dir) {
  const bool is_path = name_or_path.find('/') != std::string::npos || is_json_path(name_or_path);
  return load_profile(is_path ? name_or_path : profiles_dir + "/" + name_or_path + ".json");
}

SkeletonProfile detect_profile(const BvhDocument& doc, const std::string& source,
                               const std::string& profiles_dir) {
  namespace fs = std::filesystem;
  std::vector<std::string> paths;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(profiles_dir, ec))
    if (e.path().extension() == ".json") paths.push_back(e.path().string());
  if (ec)
    throw std::runtime_error(profiles_dir + ": cannot list the skeleton profiles: " + ec.message());
  std::sort(paths.begin(), paths.end());
  std::string why;
  for (const auto& p : paths) {
    const auto profile = load_profile(p);
    try {
      map_profile(profile, doc, source);
      return profile;
    } catch (const std::runtime_error& e) {
      why += std::string("\n  ") + e.what();
    }
  }
  throw std::runtime_error(source + ": fits no skeleton profile in " + profiles_dir +
                           " (use --skeleton FILE.json):" + why);
}

namespace {

bool has_joints(const SkeletonProfile& profile, const BvhDocument& doc) {
  try {
    map_profile(profile, doc, "");
    return true;
  } catch (const std::runtime_error&) {
    return false;
  }
}

// canonical_leg_length_m / the legs' length of `doc` as `profile` maps it; 1 for 0.
double body_scale_of(const BvhDocument& doc, const SkeletonProfile& profile,
                     const std::vector<int>& joint_map, double canonical_leg_length_m) {
  return canonical_leg_length_m > 0 ? canonical_leg_length_m / leg_length_m(doc, profile, joint_map)
                                    : 1.0;
}

}  // namespace

SkeletonProfile profile_for_doc(const BvhDocument& doc, const std::string& source,
                                const SkeletonChoice& choice) {
  SkeletonProfile profile;
  bool measured = false;  // unit and up axis from the document, not from the profile
  if (!choice.name_or_file.empty()) {
    const std::string& given = choice.name_or_file;
    const auto file =
        is_json_path(given) ? read_json_object(given, "the skeleton profile") : nlohmann::json();
    if (file.contains("bones")) {  // a humanoid mapping, else a profile
      profile = humanoid_profile(apply_mapping(doc, file, given), doc, source);
    } else {
      profile = file.is_object() ? profile_from_json(file, given)
                                 : resolve_profile(given, choice.profiles_dir);
      map_profile(profile, doc, source);
    }
  } else {
    std::optional<HumanoidMap> map;
    std::string why;
    try {
      map = detect_humanoid(doc, source);
    } catch (const HumanoidError& e) {
      why = e.what();
    }
    if (choice.preferred && has_joints(*choice.preferred, doc)) {
      profile = *choice.preferred;
      measured = true;
    } else {
      try {
        profile = detect_profile(doc, source, choice.profiles_dir);
        measured = true;
      } catch (const std::runtime_error& e) {
        if (!map) throw HumanoidError(why + "; and " + e.what());
        profile = humanoid_profile(*map, doc, source);
      }
    }
    if (measured && map) {
      profile.up = map->up;
      profile.metres_per_unit = map->metres_per_unit;
    }
  }
  profile.body_scale = 1;
  if (choice.canonical_leg_length_m > 0)
    profile.body_scale = body_scale_of(doc, profile, map_profile(profile, doc, source),
                                       choice.canonical_leg_length_m);
  return profile;
}

namespace {

// The draws of one augmentation for copy `copy` of take `take`: a SplitMix64 stream seeded from
// the augmentation's own tag and (take, copy), so each copy is the same on every machine.
SplitMix64 copy_stream(std::uint64_t tag, int take, int copy) {
  return SplitMix64(tag ^ (std::uint64_t(std::uint32_t(take)) << 20) ^
                    std::uint64_t(std::uint32_t(copy)));
}

// A factor log-uniform in [1 / (1 + spread), 1 + spread].
double log_uniform_factor(SplitMix64& rng, double spread) {
  const double span = std::log1p(spread);
  return std::exp(rng.uniform(-span, span));
}

}  // namespace

std::vector<double> bone_length_factors(const SkeletonProfile& profile, double spread, int take,
                                        int copy) {
  if (!(spread >= 0 && spread <= 1))
    throw std::invalid_argument("the bone-length spread must be in [0, 1]");
  const std::size_t n = profile.joints.size();
  SplitMix64 rng = copy_stream(0x70726f706f727469ULL, take, copy);
  std::vector<double> factors(n, 1.0);
  std::vector<int> partner(n, -1);
  for (const auto& [a, b] : profile_mirror_pairs(profile)) {
    partner[std::size_t(a)] = b;
    partner[std::size_t(b)] = a;
  }
  for (std::size_t j = 1; j < n; ++j) {
    const double f = log_uniform_factor(rng, spread);  // drawn for every point: a fixed stream
    // The second of a left/right pair takes the first's factor.
    factors[j] = partner[j] >= 0 && std::size_t(partner[j]) < j ? factors[std::size_t(partner[j])] : f;
  }
  return factors;
}

std::array<double, 2> shoulder_factors(double spread, int take, int copy) {
  if (!(spread >= 0 && spread <= 3))
    throw std::invalid_argument("the shoulder spread must be in [0, 3]");
  SplitMix64 rng = copy_stream(0x73686f756c646572ULL, take, copy);
  // A braced list is evaluated left to right: inner first.
  return {log_uniform_factor(rng, spread), log_uniform_factor(rng, spread)};
}

BvhDocument with_bone_lengths(const BvhDocument& doc, const SkeletonProfile& profile,
                              const std::vector<int>& joint_map, const std::vector<double>& factors) {
  const std::size_t n = profile.joints.size();
  if (factors.size() != n || joint_map.size() != n)
    throw std::invalid_argument("with_bone_lengths: " + std::to_string(factors.size()) +
                                " factors and " + std::to_string(joint_map.size()) +
                                " mapped joints for " + std::to_string(n) + " points");
  for (double f : factors)
    if (!std::isfinite(f) || f <= 0)
      throw std::invalid_argument("with_bone_lengths: a factor is not finite and positive");
  std::vector<double> node(doc.joints.size(), 1.0);
  for (std::size_t j = 1; j < n; ++j) {
    const int stop = joint_map[std::size_t(profile.parents[j])];
    for (int a = joint_map[j]; a >= 0 && a != stop; a = doc.joints[std::size_t(a)].parent)
      node[std::size_t(a)] = factors[j];
  }
  BvhDocument out = doc;
  scale_joint_lengths(out, node);
  // The hips' own translation (its chain from the root) follows the legs.
  const double legs = leg_length_m(out, profile, joint_map) / leg_length_m(doc, profile, joint_map);
  std::vector<double> root(doc.joints.size(), 1.0);
  for (int a = joint_map[0]; a >= 0; a = doc.joints[std::size_t(a)].parent)
    root[std::size_t(a)] = legs;
  scale_joint_lengths(out, root);
  return out;
}

namespace {

// A joint's translation channels: their row slots by axis (x, y, z; -1 where none) and their
// count. A joint with one or two cannot be moved in any direction without mixing axes.
int translation_slots(const BvhJoint& joint, std::array<int, 3>& slot) {
  int n = 0;
  slot = {-1, -1, -1};
  for (std::size_t c = 0; c < joint.channels.size(); ++c)
    if (is_position(joint.channels[c])) {
      ++n;
      slot[std::size_t(axis_of(joint.channels[c]))] = joint.first_channel + int(c);
    }
  return n;
}

// Adds v to a joint's three translation channels in one row.
void add_translation(double* row, const std::array<int, 3>& slot, vec3 v) {
  row[slot[0]] += v.x;
  row[slot[1]] += v.y;
  row[slot[2]] += v.z;
}

}  // namespace

std::vector<quat> placement_turns(const BvhDocument& doc, const SkeletonProfile& profile,
                                  const std::vector<int>& joint_map, double degrees, int take,
                                  int copy) {
  if (!(degrees >= 0 && degrees <= 30))
    throw std::invalid_argument("the placement jitter must be in [0, 30] degrees");
  const std::size_t n = profile.joints.size();
  if (joint_map.size() != n)
    throw std::invalid_argument("placement_turns: one mapped joint per point");
  std::vector<quat> turns(n);
  if (degrees == 0 || n != kSharedPoints) return turns;
  SplitMix64 rng = copy_stream(0x706c6163656d656eULL, take, copy);
  // Every rotation zero, each OFFSET is in the root's frame.
  const std::vector<vec3> rest = rest_positions(doc);
  std::vector<int> partner(n, -1);
  for (const auto& [a, b] : profile_mirror_pairs(profile)) {
    partner[std::size_t(a)] = b;
    partner[std::size_t(b)] = a;
  }
  // The points whose place differs most between rigs: the spine's joints and head, where a
  // clavicle, a shoulder and a hip socket sit, and the toe. The limbs' own joints (elbow, wrist,
  // knee, ankle) are not turned: that would bend the limb in every frame.
  static constexpr std::array<int, 12> kPlaced = {1, 2, 3, 4, 5, 6, 9, 10, 13, 16, 17, 20};
  const double limit = degrees * std::acos(-1.0) / 180;
  std::vector<vec3> axis(n);
  std::vector<double> angle(n, 0);
  for (std::size_t j = 1; j < n; ++j) {
    // Drawn for every point, placed or not: a fixed stream.
    vec3 a{rng.normal(), rng.normal(), rng.normal()};
    const double turn = rng.uniform(-limit, limit);
    const double len = length(a);
    axis[j] = len > 1e-12 ? a * (1 / len) : vec3{1, 0, 0};
    angle[j] = turn;
  }
  for (int j : kPlaced) {
    const auto u = std::size_t(j);
    if (profile.is_virtual(j) || joint_map[u] < 0) continue;
    vec3 a = axis[u];
    double turn = angle[u];
    const int q = partner[u];
    if (q >= 0 && q < j && !profile.is_virtual(q) && joint_map[std::size_t(q)] >= 0) {
      // The second of a left/right pair: the first's turn mirrored across the plane between
      // them (a reflection M turns a rotation about a into one about -M a, by the same angle).
      const vec3 across = rest[std::size_t(joint_map[u])] - rest[std::size_t(joint_map[std::size_t(q)])];
      const double d = length(across);
      if (d > 1e-12) {
        const vec3 m = across * (1 / d), b = axis[std::size_t(q)];
        a = m * (2 * dot(b, m)) - b;
        turn = angle[std::size_t(q)];
      }
    }
    turns[u] = {std::cos(turn / 2), a.x * std::sin(turn / 2), a.y * std::sin(turn / 2),
                a.z * std::sin(turn / 2)};
  }
  return turns;
}

BvhDocument with_placements(const BvhDocument& doc, const SkeletonProfile& profile,
                            const std::vector<int>& joint_map, const std::vector<quat>& turns) {
  if (turns.size() != profile.joints.size() || joint_map.size() != turns.size())
    throw std::invalid_argument("with_placements: one turn and one mapped joint per point");
  BvhDocument out = doc;
  for (std::size_t j = 1; j < turns.size(); ++j) {
    const quat& q = turns[j];
    if (q.w == 1 || joint_map[j] < 0 || profile.is_virtual(int(j))) continue;
    BvhJoint& joint = out.joints[std::size_t(joint_map[j])];
    std::array<int, 3> slot{};
    const int translations = translation_slots(joint, slot);
    if (translations != 0 && translations != 3) continue;
    joint.offset = rotate(q, joint.offset);
    if (translations == 3)
      for (int f = 0; f < out.frame_count; ++f) {
        double* row = out.frame(f);
        const vec3 v{row[slot[0]], row[slot[1]], row[slot[2]]};
        add_translation(row, slot, rotate(q, v) - v);
      }
  }
  return out;
}

double hips_shift_draw(double metres, int take, int copy) {
  if (!(metres >= 0 && metres <= 0.3))
    throw std::invalid_argument("the hips shift must be in [0, 0.3] m");
  SplitMix64 rng = copy_stream(0x6869707368696674ULL, take, copy);
  return rng.uniform(-metres, metres);
}

double speed_factor_draw(double spread, int take, int copy) {
  if (!(spread >= 0 && spread <= 1))
    throw std::invalid_argument("the speed spread must be in [0, 1]");
  SplitMix64 rng = copy_stream(0x7370656564666163ULL, take, copy);
  return log_uniform_factor(rng, spread);
}

BvhDocument copy_source(const BvhDocument& raw, const PrepConfig& config, int take, int copy) {
  if (copy < 1 || config.speed_jitter <= 0) return resample(raw, config.fps);
  BvhDocument played = raw;
  played.frame_time /= speed_factor_draw(config.speed_jitter, take, copy);
  return resample(played, config.fps);
}

BvhDocument with_hips_shift(const BvhDocument& doc, const SkeletonProfile& profile,
                            const std::vector<int>& joint_map, double metres) {
  if (joint_map.size() != profile.joints.size() || profile.joints.size() < 2)
    throw std::invalid_argument("with_hips_shift: one mapped joint per point");
  if (!std::isfinite(metres)) throw std::invalid_argument("with_hips_shift: a shift that is not finite");
  const int hips = joint_map[0];
  if (metres == 0 || hips < 0 || profile.is_virtual(0)) return doc;
  // The pelvis's up: from the hips joint to the first point up the spine (spine, chest, neck,
  // head: a CMU LowerBack sits on the hips) that is apart from it in the rest pose (every
  // rotation zero: the hips joint's frame is the root's).
  const std::vector<vec3> rest = rest_positions(doc);
  vec3 up{0, 0, 0};
  for (std::size_t j = 1; j < std::min<std::size_t>(5, joint_map.size()) && length(up) < 1e-9; ++j)
    if (joint_map[j] >= 0 && profile.parents[j] == int(j) - 1)
      up = rest[std::size_t(joint_map[j])] - rest[std::size_t(hips)];
  const double scale = profile.metres_per_unit * profile.body_scale;
  if (!(length(up) > 1e-12) || !(scale > 0)) return doc;
  const vec3 shift = up * (metres / scale / length(up));
  std::array<int, 3> own{};
  if (translation_slots(doc.joints[std::size_t(hips)], own) != 3) return doc;  // cannot move it
  std::vector<std::pair<std::size_t, std::array<int, 3>>> children;  // node, its slots
  for (std::size_t k = 0; k < doc.joints.size(); ++k)
    if (doc.joints[k].parent == hips) {
      std::array<int, 3> slot{};
      const int translations = translation_slots(doc.joints[k], slot);
      if (translations != 0 && translations != 3) return doc;
      children.emplace_back(k, slot);
    }
  // The hips joint moves by `shift` in its own frame (by its rotation times `shift` in its
  // parent's), and every child's place on it moves back by as much, so that no other joint
  // moves in the world.
  BvhDocument out = doc;
  const BvhJoint& joint = doc.joints[std::size_t(hips)];
  for (int f = 0; f < out.frame_count; ++f) {
    double* row = out.frame(f);
    add_translation(row, own, rotate(local_transform(joint, row).rotation, shift));
    for (const auto& [k, slot] : children)
      if (slot[0] >= 0) add_translation(row, slot, -shift);
  }
  for (const auto& [k, slot] : children) out.joints[k].offset = out.joints[k].offset - shift;
  return out;
}

namespace {

// Adds to each rotation channel of point `point`'s joint a seeded course c + a sin(2 pi t / T +
// phi) within `degrees`, T in [shortest_period_s, kLongestSwingPeriodS) (with_limb_swing),
// drawing its three courses from `rng` whether or not the point can turn, so the stream stays
// fixed.
void swing_point(BvhDocument& out, const SkeletonProfile& profile,
                 const std::vector<int>& joint_map, int point, double degrees,
                 double shortest_period_s, SplitMix64& rng) {
  std::array<double, 4> course[3];
  for (auto& c : course)
    c = {rng.uniform(-degrees / 2, degrees / 2), rng.uniform(0, degrees / 2),
         rng.uniform(shortest_period_s, kLongestSwingPeriodS), rng.uniform(0, 2 * kPi)};
  if (degrees == 0 || profile.is_virtual(point)) return;
  const BvhJoint& joint = out.joints[std::size_t(joint_map[std::size_t(point)])];
  const auto channels = rotation_channels(joint);
  if (channels.size() != 3) return;
  for (int f = 0; f < out.frame_count; ++f) {
    const double t = f * out.frame_time;
    for (std::size_t k = 0; k < 3; ++k) {
      const auto& [c, a, period, phase] = course[k];
      out.frame(f)[joint.first_channel + channels[k]] += c + a * std::sin(2 * kPi * t / period + phase);
    }
  }
}

// `what` names the caller in the joint map's error.
void check_swing(const char* what, const SkeletonProfile& profile,
                 const std::vector<int>& joint_map, std::initializer_list<double> angles,
                 double shortest_period_s) {
  for (double degrees : angles)
    if (!(degrees >= 0 && degrees <= 90))
      throw std::invalid_argument("the limb swing must be in [0, 90] degrees");
  if (!(shortest_period_s >= kShortestSwingPeriodS && shortest_period_s <= kLongestSwingPeriodS))
    throw std::invalid_argument("the swing's shortest period must be in [0.25, 4] s");
  if (joint_map.size() != profile.joints.size())
    throw std::invalid_argument(std::string(what) + ": the joint map does not fit the profile");
}

// The first point whose parent is `point` (-1: none).
int first_child(const SkeletonProfile& profile, int point) {
  for (std::size_t j = 0; j < profile.parents.size(); ++j)
    if (profile.parents[j] == point) return int(j);
  return -1;
}

}  // namespace

BvhDocument with_limb_swing(const BvhDocument& doc, const SkeletonProfile& profile,
                            const std::vector<int>& joint_map, double arm_degrees,
                            double leg_degrees, int take, int copy, double shortest_period_s) {
  check_swing("with_limb_swing", profile, joint_map, {arm_degrees, leg_degrees},
              shortest_period_s);
  SplitMix64 rng = copy_stream(0x6c696d6273776e67ULL, take, copy);
  BvhDocument out = doc;
  for (const auto& [point, degrees] :
       {std::pair{profile.left_shoulder, arm_degrees}, std::pair{profile.right_shoulder, arm_degrees},
        std::pair{profile.left_hip, leg_degrees}, std::pair{profile.right_hip, leg_degrees}})
    swing_point(out, profile, joint_map, point, degrees, shortest_period_s, rng);
  return out;
}

BvhDocument with_joint_swing(const BvhDocument& doc, const SkeletonProfile& profile,
                             const std::vector<int>& joint_map, double degrees, int take,
                             int copy, double shortest_period_s) {
  check_swing("with_joint_swing", profile, joint_map, {degrees}, shortest_period_s);
  SplitMix64 rng = copy_stream(0x6a6f696e7473776eULL, take, copy);
  BvhDocument out = doc;
  for (int shoulder : {profile.left_shoulder, profile.right_shoulder}) {
    const int clavicle = profile.parents[std::size_t(shoulder)];
    const int elbow = first_child(profile, shoulder);
    for (int point : {clavicle, elbow})
      if (point > 0) swing_point(out, profile, joint_map, point, degrees, shortest_period_s, rng);
  }
  for (int hip : {profile.left_hip, profile.right_hip}) {
    const int knee = first_child(profile, hip);
    const int ankle = knee >= 0 ? first_child(profile, knee) : -1;
    for (int point : {knee, ankle})
      if (point > 0) swing_point(out, profile, joint_map, point, degrees, shortest_period_s, rng);
  }
  return out;
}

BvhDocument with_torso_swing(const BvhDocument& doc, const SkeletonProfile& profile,
                             const std::vector<int>& joint_map, double degrees, int take,
                             int copy, double shortest_period_s) {
  check_swing("with_torso_swing", profile, joint_map, {degrees}, shortest_period_s);
  SplitMix64 rng = copy_stream(0x746f72736f73776eULL, take, copy);
  BvhDocument out = doc;
  const int left_clavicle = profile.parents[std::size_t(profile.left_shoulder)];
  const int right_clavicle = profile.parents[std::size_t(profile.right_shoulder)];
  const int chest = profile.parents[std::size_t(left_clavicle)];
  std::vector<int> torso;
  for (int point = chest; point > 0; point = profile.parents[std::size_t(point)])
    torso.insert(torso.begin(), point);
  for (int j = 0; j < int(profile.parents.size()); ++j)
    if (profile.parents[std::size_t(j)] == chest && j != left_clavicle && j != right_clavicle)
      torso.push_back(j);
  for (int point : torso)
    swing_point(out, profile, joint_map, point, degrees, shortest_period_s, rng);
  return out;
}

BvhDocument varied_take(const BvhDocument& doc, const SkeletonProfile& profile,
                        const std::vector<int>& joint_map, const PrepConfig& config, int take,
                        int copy) {
  auto factors = bone_length_factors(profile, config.proportion_jitter, take, copy);
  if (config.shoulder_jitter > 0) {
    // Each shoulder joint's bone hangs from its clavicle's, which hangs from the chest.
    const auto [inner, outer] = shoulder_factors(config.shoulder_jitter, take, copy);
    for (int shoulder : {profile.left_shoulder, profile.right_shoulder}) {
      factors[std::size_t(shoulder)] *= outer;
      factors[std::size_t(profile.parents[std::size_t(shoulder)])] *= inner;
    }
  }
  BvhDocument varied = with_bone_lengths(doc, profile, joint_map, factors);
  if (config.placement_jitter_deg > 0)
    varied = with_placements(
        varied, profile, joint_map,
        placement_turns(varied, profile, joint_map, config.placement_jitter_deg, take, copy));
  if (config.hips_shift_m > 0)
    varied = with_hips_shift(varied, profile, joint_map,
                             hips_shift_draw(config.hips_shift_m, take, copy));
  if (config.arm_swing_deg > 0 || config.leg_swing_deg > 0)
    varied = with_limb_swing(varied, profile, joint_map, config.arm_swing_deg,
                             config.leg_swing_deg, take, copy, config.swing_shortest_period_s);
  if (config.joint_swing_deg > 0)
    varied = with_joint_swing(varied, profile, joint_map, config.joint_swing_deg, take, copy,
                              config.swing_shortest_period_s);
  if (config.torso_swing_deg > 0)
    varied = with_torso_swing(varied, profile, joint_map, config.torso_swing_deg, take, copy,
                              config.swing_shortest_period_s);
  return varied;
}

namespace {

struct TakeResult {
  SkeletonProfile profile;
  std::vector<Window> windows;
  std::vector<ClipLabel> labels;
  std::string error;
};

struct CompiledRule {
  std::regex regex;
  int content_group = 0, style_group = 0;
};

// The label of a take's file name: the first rule that matches.
void label_take(const std::string& file, const std::vector<CompiledRule>& rules, ClipLabel& label) {
  std::smatch m;
  const std::string name = std::filesystem::path(file).filename().string();
  for (const auto& rule : rules) {
    if (!std::regex_match(name, m, rule.regex)) continue;
    // Lowercased: one style named in two sets' cases (m21's OLD, Xia's old) is one style.
    if (rule.content_group > 0) label.content = ascii_lowercase(m[std::size_t(rule.content_group)].str());
    if (rule.style_group > 0) label.style = ascii_lowercase(m[std::size_t(rule.style_group)].str());
    break;
  }
}

TakeResult prepare_take(const std::string& file, int index, const SkeletonChoice& choice,
                        const PrepConfig& config, const std::vector<CompiledRule>& rules) {
  TakeResult r;
  try {
    const BvhDocument raw = read_bvh_file(file);
    const BvhDocument doc = copy_source(raw, config, index, 0);
    if (doc.frame_count < 2) throw std::runtime_error(file + ": needs at least two frames");
    r.profile = profile_for_doc(doc, file, choice);
    const auto pairs = profile_mirror_pairs(r.profile);
    const auto joint_map = map_profile(r.profile, doc, file);
    ClipLabel label;
    label.file = file;
    label_take(file, rules, label);
    // Copy 0 is the take itself; copies 1.. have their bone lengths varied, and their own body
    // scale (the varied legs are scaled back to the canonical length).
    for (int copy = 0; copy <= config.proportion_copies; ++copy) {
      SkeletonProfile profile = r.profile;
      BvhDocument varied;
      if (copy > 0) {
        if (config.speed_jitter > 0) {
          const BvhDocument played = copy_source(raw, config, index, copy);
          if (played.frame_count < 2) continue;  // too short at this speed for features
          varied = varied_take(played, r.profile, joint_map, config, index, copy);
        } else {
          varied = varied_take(doc, r.profile, joint_map, config, index, copy);
        }
        // The take's own mapping, not one detected anew: a varied copy may no longer read as
        // upright, or place the torso's points on other joints, and the windows of one take
        // must all be measured on the same joints.
        profile.body_scale =
            body_scale_of(varied, profile, joint_map, choice.canonical_leg_length_m);
      }
      Features f = compute_features(copy > 0 ? varied : doc, profile, joint_map, config.features);
      label.proportions = copy;
      for (int pass = 0; pass < (config.mirror ? 2 : 1); ++pass) {
        if (pass == 1) mirror_features(f, pairs);
        for (auto& w : make_windows(f, index, config.window, config.stride)) {
          label.start = w.start;
          label.mirrored = pass == 1;
          r.labels.push_back(label);
          r.windows.push_back(std::move(w));
        }
      }
    }
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  return r;
}

}  // namespace

namespace {

// Takes [first, last) of `files`, with their per-take moments; statistics from those moments.
// The profile and rest skeleton kept are those of files[0], whatever the range, so that shards
// merge into what one run gives.
ClipSet prepare_range(const std::vector<std::string>& files, std::size_t first, std::size_t last,
                      const SkeletonChoice& given, const PrepConfig& config,
                      const std::function<void(int, int)>& progress) {
  if (files.empty()) throw std::runtime_error("no BVH files to prepare");
  std::vector<CompiledRule> labels = {{compile_label_regex(config.label_regex, "the prep config"),
                                       config.content_group, config.style_group}};
  for (const auto& r : config.more_labels)
    labels.push_back(
        {compile_label_regex(r.label_regex, "the prep config"), r.content_group, r.style_group});
  SkeletonChoice choice = given;
  choice.canonical_leg_length_m = config.canonical_leg_length_m;
  const int n = int(last - first);
  std::vector<TakeResult> results(static_cast<std::size_t>(n));
  std::vector<Moments> moments(static_cast<std::size_t>(n));
  int done = 0;
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < n; ++i) {
    const std::size_t take = first + std::size_t(i);
    auto& r = results[std::size_t(i)];
    r = prepare_take(files[take], int(take), choice, config, labels);
    if (r.error.empty()) moments[std::size_t(i)] = window_moments(r.windows, 0, r.windows.size());
#pragma omp atomic
    ++done;
    if (progress && omp_get_thread_num() == 0) {
      int now;
#pragma omp atomic read
      now = done;
      progress(now, n);
    }
  }
  if (progress) progress(n, n);
  for (const auto& r : results)
    if (!r.error.empty()) throw std::runtime_error(r.error);
  const SkeletonProfile profile =
      first == 0 ? results[0].profile
                 : profile_for_doc(resample(read_bvh_file(files[0]), config.fps), files[0], choice);
  for (std::size_t i = 0; i < results.size(); ++i)
    if (results[i].profile.channels() != profile.channels())
      throw std::runtime_error(files[first + i] + ": profile '" + results[i].profile.name +
                               "' gives " + std::to_string(results[i].profile.channels()) +
                               " channels, " + files[0] + " " + std::to_string(profile.channels()));
  ClipSet clips;
  clips.profile = profile.name;
  clips.profile_definition = profile_to_json(profile);
  BvhDocument rest = trim(read_bvh_file(files[0]), 0, 1);
  rest.frame_time = 1 / config.fps;
  clips.skeleton = write_bvh(rest);
  clips.fps = config.fps;
  clips.window = config.window;
  clips.stride = config.stride;
  clips.channels = profile.channels();
  clips.config = prep_settings().to_json(config);
  for (auto& r : results) {
    for (std::size_t k = 0; k < r.windows.size(); ++k) {
      clips.windows.push_back(std::move(r.windows[k]));
      clips.labels.push_back(std::move(r.labels[k]));
    }
  }
  // Take by take, so that shards merge into exactly these statistics (merge_shards).
  clips.take_moments = std::move(moments);
  clips.stats = normalisation_of(clips.take_moments);
  return clips;
}

}  // namespace

ClipSet prepare_clips(const std::vector<std::string>& files, const SkeletonChoice& choice,
                      const PrepConfig& config, const std::function<void(int, int)>& progress) {
  return prepare_range(files, 0, files.size(), choice, config, progress);
}

ShardSpec parse_shard(const std::string& text) {
  ShardSpec s;
  const auto slash = text.find('/');
  auto whole = [](const std::string& t, int& out) {
    if (t.empty() || t.size() > 6 || t.find_first_not_of("0123456789") != std::string::npos)
      return false;
    out = std::stoi(t);
    return true;
  };
  if (slash == std::string::npos || !whole(text.substr(0, slash), s.index) ||
      !whole(text.substr(slash + 1), s.count) || s.count < 1 || s.count > 100000 ||
      s.index >= s.count)
    throw std::invalid_argument("'" + text + "' is not a shard K/N with 0 <= K < N <= 100000");
  return s;
}

ClipSet prepare_shard(const std::vector<std::string>& files, const SkeletonChoice& choice,
                      const PrepConfig& config, ShardSpec shard,
                      const std::function<void(int, int)>& progress) {
  const std::size_t n = files.size(), k = std::size_t(shard.index), N = std::size_t(shard.count);
  const std::size_t first = k * n / N, last = (k + 1) * n / N;
  if (first == last)
    throw std::runtime_error("shard " + std::to_string(shard.index) + "/" +
                             std::to_string(shard.count) + " has no takes: there are only " +
                             std::to_string(n) + " takes for " + std::to_string(shard.count) +
                             " shards");
  ClipSet clips = prepare_range(files, first, last, choice, config, progress);
  clips.shard = {shard.index, shard.count, int(first), int(n)};
  return clips;
}

ClipSet merge_shards(std::vector<ClipSet> shards, const std::vector<std::string>& names) {
  if (shards.empty()) throw std::runtime_error("no shards to merge");
  std::vector<std::size_t> order(shards.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (shards[i].shard.count == 0)
      throw std::runtime_error(names.at(i) +
                               ": is a whole clip set, not a shard (motion-prep --shard K/N)");
    order[i] = i;
  }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return shards[a].shard.index < shards[b].shard.index;
  });
  const ClipSet& head = shards[order[0]];
  const int count = head.shard.count, takes = head.shard.takes;
  if (int(shards.size()) != count || head.shard.index != 0) {
    std::string have;
    for (std::size_t i : order) {
      have += ' ';
      have += std::to_string(shards[i].shard.index);
    }
    throw std::runtime_error("the shards given are" + have + " of " + std::to_string(count) +
                             ": each of 0 to " + std::to_string(count - 1) +
                             " is needed exactly once");
  }
  ClipSet all;
  int next_take = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    ClipSet& s = shards[order[k]];
    const std::string& name = names.at(order[k]);
    if (s.shard.index != int(k))
      throw std::runtime_error(name + ": shard " + std::to_string(s.shard.index) +
                               " is given twice");
    const auto differs = [&](const char* what) {
      return std::runtime_error(name + ": shard " + std::to_string(s.shard.index) +
                                " is not of the same preparation as " + names.at(order[0]) + " (" +
                                what + " differs)");
    };
    if (s.shard.count != count || s.shard.takes != takes) throw differs("the shard count");
    if (s.config != head.config) throw differs("the prep config");
    if (s.profile != head.profile || s.profile_definition != head.profile_definition)
      throw differs("the skeleton profile");
    if (s.skeleton != head.skeleton) throw differs("the first take's skeleton");
    if (s.fps != head.fps || s.window != head.window || s.stride != head.stride ||
        s.channels != head.channels)
      throw differs("the frame rate, window or channels");
    if (s.shard.first_take != next_take) throw differs("the list of takes");
    next_take += int(s.take_moments.size());
    if (k == 0) {
      all.profile = s.profile;
      all.profile_definition = s.profile_definition;
      all.skeleton = s.skeleton;
      all.fps = s.fps;
      all.window = s.window;
      all.stride = s.stride;
      all.channels = s.channels;
      all.config = s.config;
    }
    std::move(s.windows.begin(), s.windows.end(), std::back_inserter(all.windows));
    std::move(s.labels.begin(), s.labels.end(), std::back_inserter(all.labels));
    std::move(s.take_moments.begin(), s.take_moments.end(), std::back_inserter(all.take_moments));
  }
  if (next_take != takes)
    throw std::runtime_error(names.at(order.back()) + ": the shards hold " +
                             std::to_string(next_take) + " takes, not the " +
                             std::to_string(takes) + " their headers name");
  all.stats = normalisation_of(all.take_moments);
  return all;
}

std::string clip_statistics(const ClipSet& clips) {
  std::string out;
  char line[256];
  std::set<std::string> takes;
  for (const auto& l : clips.labels) takes.insert(l.file);
  double real = 0;
  for (const auto& w : clips.windows)
    for (float m : w.mask) real += m;
  const double total = double(clips.windows.size()) * clips.window;
  std::snprintf(line, sizeof line,
                "%zu takes, %zu windows of %d frames at %g fps, %.1f %% padding, profile %s\n",
                takes.size(), clips.windows.size(), clips.window, clips.fps,
                total > 0 ? 100 * (1 - real / total) : 0.0, clips.profile.c_str());
  out += line;
  out += "channel      mean        std\n";
  for (int c = 0; c < clips.channels; ++c) {
    std::snprintf(line, sizeof line, "%7d %10.5f %10.5f\n", c, clips.stats.mean[std::size_t(c)],
                  clips.stats.std[std::size_t(c)]);
    out += line;
  }
  // Contact shares per content label (real frames of unmirrored windows).
  const int first_contact = clips.channels - 4;
  std::map<std::string, std::array<double, 5>> share;  // 4 contact sums + frame count
  for (std::size_t i = 0; i < clips.windows.size(); ++i) {
    if (clips.labels[i].mirrored) continue;
    auto& s = share[clips.labels[i].content.empty() ? "(unlabelled)" : clips.labels[i].content];
    const Window& w = clips.windows[i];
    for (int t = 0; t < w.frames; ++t) {
      if (w.mask[std::size_t(t)] == 0) continue;
      for (int k = 0; k < 4; ++k)
        s[std::size_t(k)] += w.values[std::size_t(first_contact + k) * w.frames + t];
      s[4] += 1;
    }
  }
  out += "contact share   L ankle  L toe  R ankle  R toe\n";
  for (const auto& [content, s] : share) {
    std::snprintf(line, sizeof line, "%-15s %7.2f %6.2f %8.2f %6.2f\n", content.c_str(),
                  s[0] / s[4], s[1] / s[4], s[2] / s[4], s[3] / s[4]);
    out += line;
  }
  return out;
}

}  // namespace strider::motion

namespace strider::motion {

int export_window_bvh(const ClipSet& clips, const std::string& dir) {
  namespace fs = std::filesystem;
  auto name_of = [&](const ClipLabel& l) {
    return (fs::path(dir) / (fs::path(l.file).stem().string() + "_" + std::to_string(l.start) +
                             (l.proportions > 0 ? "_p" + std::to_string(l.proportions) : "") +
                             (l.mirrored ? "_mirrored" : "") + ".bvh"))
        .string();
  };
  // No window may land on one of the takes it comes from (DIR holding the takes, a take named
  // like a window): checked for all windows before the first is written.
  std::set<std::pair<dev_t, ino_t>> takes;
  for (const auto& l : clips.labels) {
    struct stat st {};
    if (::stat(l.file.c_str(), &st) == 0) takes.insert({st.st_dev, st.st_ino});
  }
  for (const auto& l : clips.labels) {
    struct stat st {};
    const std::string target = name_of(l);
    if (::stat(target.c_str(), &st) == 0 && takes.count({st.st_dev, st.st_ino}))
      throw UsageError(target +
                       ": is also an input of this run; writing it would destroy the "
                       "input: choose another --export-bvh directory");
  }
  create_output_directory(dir);
  const SkeletonProfile own = profile_from_json(clips.profile_definition, "the clip set's profile");
  PrepConfig config;
  prep_settings().read(config, nlohmann::json::parse(clips.config.dump()),
                       "the clip set's prep config");
  // The resampled take and its varied copies (by copy number); windows of a take are adjacent.
  std::string cached;
  BvhDocument raw;
  std::map<int, BvhDocument> copies;
  int written = 0;
  for (std::size_t i = 0; i < clips.labels.size(); ++i) {
    const ClipLabel& l = clips.labels[i];
    if (cached != l.file || copies.empty()) {
      copies.clear();
      raw = read_bvh_file(l.file);
      copies.emplace(0, copy_source(raw, config, clips.windows[i].source, 0));
      cached = l.file;
    }
    if (copies.count(l.proportions) == 0) {  // the varied copy the window was made from
      SkeletonChoice choice;
      choice.preferred = &own;
      const SkeletonProfile profile = profile_for_doc(copies.at(0), l.file, choice);
      const int take = clips.windows[i].source;
      const BvhDocument played = copy_source(raw, config, take, l.proportions);
      copies.emplace(l.proportions,
                     varied_take(played, profile, map_profile(profile, played, l.file), config,
                                 take, l.proportions));
    }
    const BvhDocument& doc = copies.at(l.proportions);
    int real = 0;
    for (float m : clips.windows[i].mask) real += m > 0;
    const int end = std::min(doc.frame_count, l.start + real);
    BvhDocument part = trim(doc, l.start, end);
    if (l.mirrored) part = mirror(part);
    write_bvh_file(part, name_of(l));
    ++written;
  }
  return written;
}

}  // namespace strider::motion

// Profiles from the humanoid mapping (features.h humanoid_profile, prep.h profile_for_doc):
// the shared order from any skeleton, points a skeleton lacks, the canonical body scale.
#include <catch2/catch.hpp>

#include "strider/motion/bvh.h"
#include "strider/motion/edit.h"
#include "strider/motion/features.h"
#include "strider/motion/ik.h"
#include "strider/motion/prep.h"
#include "support/test_data.h"

using namespace strider;
using namespace strider::motion;

namespace {

const std::string kProfiles = std::string(STRIDER_SOURCE_DIR) + "/configs/skeletons";

BvhDocument walk() {
  return trim(read_bvh_file(test::golden("dataset-2_walk_normal_013.bvh").string()), 0, 60);
}

}  // namespace

TEST_CASE("profiles: a full mapping gives the configs' profile, point for point",
          "[profile][data]") {
  const auto doc = walk();
  const auto p = humanoid_profile(detect_humanoid(doc, "walk"), doc, "walk");
  const auto bandai = load_profile(kProfiles + "/bandai.json");
  CHECK(p.joints == bandai.joints);
  CHECK(p.parents == bandai.parents);
  CHECK(p.contacts == bandai.contacts);
  CHECK(p.anchors.empty());
  CHECK(profile_mirror_pairs(p) == profile_mirror_pairs(bandai));
  const auto f = compute_features(doc, p, map_profile(p, doc, "walk"));
  const auto g = compute_features(doc, bandai, map_profile(bandai, doc, "walk"));
  CHECK(f.values == g.values);
}

TEST_CASE("profiles: roles a skeleton lacks are points fixed to the joint above",
          "[profile][data]") {
  const auto doc = walk();
  HumanoidMap map = detect_humanoid(doc, "walk");
  for (HumanBone b : {HumanBone::LeftToes, HumanBone::RightToes, HumanBone::LeftShoulder,
                      HumanBone::RightShoulder, HumanBone::Neck, HumanBone::Chest})
    map[b].clear();
  const auto p = humanoid_profile(map, doc, "walk");
  REQUIRE(p.joints.size() == kSharedPoints);
  for (int j = 0; j < int(kSharedPoints); ++j) {
    INFO(p.joints[std::size_t(j)]);
    const bool lacking = j == 2 || j == 3 || j == 5 || j == 9 || j == 16 || j == 20;
    CHECK(p.is_virtual(j) == lacking);
  }
  CHECK(p.joints[16] == "(LeftToes)");
  CHECK(p.anchor(16) == "Foot_L");     // a toe moves with its ankle
  CHECK(p.anchor(5) == "Shoulder_L");  // a clavicle with the joint the arm hangs from
  // The profile reads back from its JSON.
  const auto q = profile_from_json(profile_to_json(p), "json");
  CHECK(q.joints == p.joints);
  CHECK(q.anchors == p.anchors);
  for (std::size_t j = 0; j < kSharedPoints; ++j)
    CHECK(length(q.offsets[j] - p.offsets[j]) == Approx(0).margin(1e-12));
  // In the first frame the toe is ahead of and below the ankle by the typical shares of the
  // leg length (0.11 and 0.09), and it stays on the foot: a constant distance from the ankle.
  const auto map_p = map_profile(p, doc, "walk");
  const auto x = profile_positions(doc, p, map_p, 1);
  const double leg = leg_length_m(doc, p, map_p);
  const vec3 toe = x[16] - x[15];
  CHECK(toe.z == Approx(0.11 * leg).epsilon(1e-9));  // the walk faces +z in its first frame
  CHECK(toe.y == Approx(-0.09 * leg).epsilon(1e-9));
  for (int t = 1; t < doc.frame_count; ++t)
    CHECK(length(x[std::size_t(t) * kSharedPoints + 16] - x[std::size_t(t) * kSharedPoints + 15]) ==
          Approx(length(toe)).epsilon(1e-9));
  // IK fits the real points and leaves the virtual ones alone: the take onto itself.
  const auto fit = fit_positions(doc, p, x, doc.frame_count, doc.frame_time);
  CHECK(fit.max_error_m < 1e-6);
}

TEST_CASE("profiles: bodies are scaled to the canonical leg length", "[profile][data]") {
  const auto doc = walk();
  const auto p = profile_for_doc(doc, "walk", {"", kProfiles, nullptr, 0.801});
  CHECK(p.name == "bandai");
  const double leg = leg_length_m(doc, p, map_profile(p, doc, "walk"));
  CHECK(leg == Approx(kCanonicalLegLength).margin(1e-12));  // the default is this leg
  CHECK(p.body_scale == Approx(0.801 / leg).epsilon(1e-12));
  // Twice the size in the file: the same features.
  BvhDocument big = doc;
  scale_lengths(big, 2);
  const auto q = profile_for_doc(big, "big", {"", kProfiles, nullptr, 0.801});
  CHECK(q.body_scale == Approx(p.body_scale / 2).epsilon(1e-12));
  const auto a = compute_features(doc, p, map_profile(p, doc, "walk"));
  const auto b = compute_features(big, q, map_profile(q, big, "big"));
  REQUIRE(a.values.size() == b.values.size());
  for (std::size_t i = 0; i < a.values.size(); ++i)
    REQUIRE(b.values[i] == Approx(a.values[i]).margin(1e-9));
  // Without a canonical length the body is as it is.
  CHECK(profile_for_doc(doc, "walk", {"", kProfiles, nullptr, 0}).body_scale == 1);
}

TEST_CASE("profiles: a take no profile fits is seen through its mapping, a non-humanoid is not",
          "[profile][data]") {
  const auto m21 =
      read_bvh_file((test::data_dir() / "other-skeletons/m21/content_walk.bvh").string());
  const auto p = profile_for_doc(m21, "m21", {"", kProfiles, nullptr, 0.801});
  CHECK(p.name == "humanoid");
  CHECK(p.joints[0] == "Hips");
  CHECK(p.joints[16] == "LeftToeBase");
  CHECK(p.metres_per_unit == 0.01);
  const BvhDocument odd = parse_bvh(
      "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n"
      " JOINT b\n {\n  OFFSET 0 10 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n"
      "  End Site\n  {\n   OFFSET 0 10 0\n  }\n }\n}\nMOTION\nFrames: 2\n"
      "Frame Time: 0.0166667\n0 0 0 0 0 0\n0 0 0 0 0 0\n",
      "odd.bvh");
  CHECK_THROWS_AS(profile_for_doc(odd, "odd.bvh", {"", kProfiles, nullptr, 0.801}), HumanoidError);
}

TEST_CASE("profiles: the torso points are the spine joints at the canonical places, not names",
          "[profile][data]") {
  // Xia's rig puts LowerBack on the hips and Neck on Spine1: by name the spine point would sit
  // on the hips and the neck point on the chest. By place (shares 0.331, 0.520, 0.864 of the
  // hips-to-head chain, 0 / 11.5 / 23.1 / 23.1 / 33.0 / 43.0 cm on it) they are Spine, Spine1
  // and Neck1.
  const auto xia =
      read_bvh_file((test::data_dir() / "other-skeletons/xia/neutral_01_000.bvh").string());
  const auto map = detect_humanoid(xia, "xia");
  CHECK(map[HumanBone::Spine] == "LowerBack");
  CHECK(map[HumanBone::Neck] == "Neck");
  const auto p = humanoid_profile(map, xia, "xia");
  CHECK(p.joints[1] == "Spine");
  CHECK(p.joints[2] == "Spine1");
  CHECK(p.joints[3] == "Neck1");
  CHECK(p.joints[4] == "Head");
  CHECK(p.anchors.empty());
  // The take fits onto itself through the new points.
  const auto m = map_profile(p, xia, "xia");
  const auto x = profile_positions(xia, p, m, 1);
  const int frames = std::min(xia.frame_count, 60);
  const auto fit = fit_positions(xia, p, std::vector<vec3>(x.begin(), x.begin() + frames * 21),
                                 frames, xia.frame_time);
  CHECK(fit.max_error_m < 1e-6);
  // m21's Spine, Spine1 and Neck1 already sit near those places (0.27, 0.54, 0.78): unchanged.
  const auto m21 =
      read_bvh_file((test::data_dir() / "other-skeletons/m21/content_walk.bvh").string());
  const auto q = humanoid_profile(detect_humanoid(m21, "m21"), m21, "m21");
  CHECK(q.joints[1] == "Spine");
  CHECK(q.joints[2] == "Spine1");
  CHECK(q.joints[3] == "Neck1");
  // A mapping that leaves the chest out keeps its virtual chest (the previous test).
}

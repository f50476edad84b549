// Every learning tool on every humanoid (issue 12 part 5, docs/design.md §12): takes of every
// shared convention, and variants made from them with the project's own tools, go through
// repair and synthesis seen through their humanoid mapping, and come back on their own
// skeleton, names, channel layout, unit and up axis.
#include <catch2/catch.hpp>

#include <filesystem>

#include "strider/common/fileio.h"
#include "strider/motion/metrics.h"
#include "strider/motion/prep.h"
#include "strider/synth/repair.h"
#include "strider/synth/synth.h"
#include "support/default_model.h"
#include "support/variants.h"

using namespace strider;
using namespace strider::motion;
using namespace strider::test::variants;

namespace {

const std::string kProfiles = test::kConfigsDir + "/skeletons";

const Convention& convention(const std::string& name) {
  for (const auto& c : conventions())
    if (c.name == name) return c;
  throw std::logic_error("no convention " + name);
}

synth::RepairResult repaired(const BvhDocument& doc, const std::string& name) {
  auto& ws = test::default_workspace();
  return synth::repair(ws, doc, synth::profile_for_take(ws.model, doc, name, "", kProfiles), name,
                       synth::RepairOptions{});
}

// The largest distance (m) between the joints of two takes of the same joint tree.
double max_joint_distance_m(const BvhDocument& a, const BvhDocument& b, double metres_per_unit) {
  REQUIRE(a.frame_count == b.frame_count);
  REQUIRE(a.joints.size() == b.joints.size());
  const auto pa = forward_kinematics(a), pb = forward_kinematics(b);
  double worst = 0;
  for (std::size_t i = 0; i < pa.positions.size(); ++i)
    worst = std::max(worst, length(pa.positions[i] - pb.positions[i]));
  return worst * metres_per_unit;
}

// The variant's output in the convention's own unit and up axis again.
BvhDocument converted_back(const BvhDocument& doc, const Case& variant, const Case& original) {
  BvhDocument out = variant.up == original.up ? doc : change_up_axis(doc, variant.up, original.up);
  scale_lengths(out, variant.metres_per_unit / original.metres_per_unit);
  return out;
}

}  // namespace

TEST_CASE("skeletons: a take converted by the project's tools repairs to the same motion",
          "[repair][humanoid][data]") {
  const Case original = load(convention("bandai"), 150);
  const auto base = repaired(original.doc, "original");
  const auto all = variants();
  for (const char* name : {"z up, mm, mixamo names", "euler XYZ", "six channels everywhere",
                           "anonymous names", "y down", "inches", "daz names"}) {
    INFO(name);
    const auto it =
        std::find_if(all.begin(), all.end(), [&](const Variant& v) { return v.name == name; });
    REQUIRE(it != all.end());
    const Case v = it->make(original);
    const auto r = repaired(v.doc, name);
    // Its own skeleton, names and layout...
    REQUIRE(r.motion.joints.size() == v.doc.joints.size());
    for (std::size_t j = 0; j < v.doc.joints.size(); ++j) {
      CHECK(r.motion.joints[j].name == v.doc.joints[j].name);
      CHECK(r.motion.joints[j].channels == v.doc.joints[j].channels);
      CHECK(length(r.motion.joints[j].offset - v.doc.joints[j].offset) <=
            1e-9 * (1 + length(v.doc.joints[j].offset)));
    }
    // ... and, in the original's unit and up axis, the same motion within 1 mm.
    CHECK(max_joint_distance_m(converted_back(r.motion, v, original), base.motion,
                               original.metres_per_unit) <= 0.001);
  }
}

TEST_CASE("skeletons: every shared convention repairs and synthesises on its own skeleton",
          "[repair][synth][humanoid][data]") {
  auto& ws = test::default_workspace();
  for (const auto& conv : conventions()) {
    INFO(conv.name);
    const Case c = load(conv, 240);
    const auto profile = synth::profile_for_take(ws.model, c.doc, conv.name, "", kProfiles);
    CHECK(profile.metres_per_unit == Approx(conv.metres_per_unit).epsilon(1e-9));
    const auto r = repaired(c.doc, conv.name);
    CHECK(r.motion.frame_count == c.doc.frame_count);
    CHECK(r.motion.channel_count == c.doc.channel_count);
    for (double v : r.motion.motion) REQUIRE(std::isfinite(v));
    // The repaired take is still where the input was: the same height and place.
    const auto m = compare_motion(r.motion, profile, c.doc, profile);
    CHECK(m.root_path_error_max_m < 0.25);
    CHECK(m.bone_length_error_cm < 0.01);

    // Synthesis writes this skeleton when asked to, along the spec in metres.
    const auto dir = std::filesystem::temp_directory_path() / "strider-skeletons";
    std::filesystem::create_directories(dir);
    const auto skeleton = dir / (std::string(conv.name) + ".bvh");
    write_bvh_file(c.doc, skeleton.string());
    synth::SynthFiles files;
    files.style = "normal";
    files.path = test::kSourceDir + "/samples/paths/straight.json";
    files.skeleton = skeleton.string();
    files.output = (dir / (std::string(conv.name) + ".out.bvh")).string();
    const auto s = synth::synthesize_files(ws, files, synth::SynthOptions{}, kProfiles);
    REQUIRE(s.motion.joints.size() == c.doc.joints.size());
    for (std::size_t j = 0; j < c.doc.joints.size(); ++j)
      CHECK(s.motion.joints[j].name == c.doc.joints[j].name);
    CHECK(s.report.scores.written_path_error_m < 0.15);
    for (double v : s.motion.motion) REQUIRE(std::isfinite(v));
  }
}

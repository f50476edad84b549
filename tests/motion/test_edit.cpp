#include <catch2/catch.hpp>

#include "strider/motion/edit.h"
#include "strider/motion/kinematics.h"
#include "support/test_data.h"

using namespace strider;
using namespace strider::motion;

namespace {
BvhDocument golden(const char* name) { return read_bvh_file(test::golden(name).string()); }
}  // namespace

TEST_CASE("trim keeps exactly the requested frames", "[edit]") {
  const auto doc = golden("dataset-2_walk_normal_013.bvh");
  const auto t = trim(doc, 10, 25);
  REQUIRE(t.frame_count == 15);
  for (int f = 0; f < 15; ++f)
    for (int c = 0; c < doc.channel_count; ++c) REQUIRE(t.frame(f)[c] == doc.frame(f + 10)[c]);
  CHECK_THROWS_AS(trim(doc, 5, 5), std::invalid_argument);
  CHECK_THROWS_AS(trim(doc, 0, doc.frame_count + 1), std::invalid_argument);
}

TEST_CASE("frame ranges parse like Python slices", "[edit]") {
  CHECK(parse_frame_range("10:20", 100).begin == 10);
  CHECK(parse_frame_range("10:20", 100).end == 20);
  CHECK(parse_frame_range(":5", 100).begin == 0);
  CHECK(parse_frame_range("90:", 100).end == 100);
  CHECK(parse_frame_range("-10:", 100).begin == 90);
  CHECK(parse_frame_range(":-1", 100).end == 99);
  CHECK_THROWS_WITH(parse_frame_range("5", 100), Catch::Contains("not of the form A:B"));
  CHECK_THROWS_WITH(parse_frame_range("a:5", 100), Catch::Contains("'a' is not an integer"));
  CHECK_THROWS_WITH(parse_frame_range("50:200", 100), Catch::Contains("outside 0:100"));
  CHECK_THROWS_WITH(parse_frame_range("20:10", 100), Catch::Contains("empty"));
}

TEST_CASE("resampling 30 -> 60 fps keeps source frames and slerps between them", "[edit][data]") {
  const auto doc = golden("dataset-2_walk-turn-left_normal_001.bvh");
  const auto r = resample(doc, 60);
  REQUIRE(r.frame_count == 2 * doc.frame_count - 1);
  CHECK(r.frame_time == 1.0 / 60);
  const auto w0 = forward_kinematics(doc), w1 = forward_kinematics(r);
  for (int f = 0; f < doc.frame_count; ++f)
    for (int c = 0; c < doc.channel_count; ++c) REQUIRE(r.frame(2 * f)[c] == doc.frame(f)[c]);
  // Odd frames: every joint's local rotation is the slerp midpoint of its neighbours.
  double worst_rotation = 0, worst_position = 0;
  for (int f = 0; f + 1 < doc.frame_count; ++f) {
    for (const auto& j : doc.joints) {
      if (j.end_site) continue;
      const quat want = slerp(local_transform(j, doc.frame(f)).rotation,
                              local_transform(j, doc.frame(f + 1)).rotation, 0.5);
      const quat got = local_transform(j, r.frame(2 * f + 1)).rotation;
      worst_rotation = std::max(worst_rotation, angle_of(conjugate(want) * got));
    }
    for (int n = 0; n < w0.nodes; ++n) {
      const vec3 mid = lerp(w0.positions_at(f)[n], w0.positions_at(f + 1)[n], 0.5);
      worst_position = std::max(worst_position, length(w1.positions_at(2 * f + 1)[n] - mid));
    }
  }
  CHECK(worst_rotation < 1e-9);
  CHECK(worst_position < 3.0);  // cm: the arc of a slerp stays close to the chord at 30 fps
  // Euler curves stay continuous: an in-between frame is spelt near its preceding source frame,
  // never 180 or 360 degrees away (rotations change by far less than 90 degrees in 1/30 s).
  for (int f = 0; f + 1 < doc.frame_count; ++f)
    for (int c = 0; c < r.channel_count; ++c)
      REQUIRE(std::fabs(r.frame(2 * f + 1)[c] - doc.frame(f)[c]) < 90);
}

TEST_CASE("resampling 120 -> 60 and to a rate that does not divide", "[edit][data]") {
  const auto cmu = golden("cmu_131_01.bvh");
  const auto half = resample(cmu, 60);
  CHECK(half.frame_count == 497);  // (994 - 1) / 2 + 1
  for (int f = 0; f < half.frame_count; f += 37)
    for (int c = 0; c < cmu.channel_count; ++c) REQUIRE(half.frame(f)[c] == cmu.frame(2 * f)[c]);
  const auto bandai = golden("dataset-2_run_normal_001.bvh");
  const auto odd = resample(bandai, 24);
  const double duration = (bandai.frame_count - 1) / 30.0;
  CHECK(odd.frame_count == static_cast<int>(std::floor(duration * 24 + 1e-6)) + 1);
  CHECK_THROWS_AS(resample(bandai, 0), std::invalid_argument);
}

TEST_CASE("mirror pairs joints by their names", "[edit][data]") {
  const auto bandai = golden("dataset-2_walk_normal_013.bvh");
  const auto p = mirror_pairs(bandai);
  CHECK(p[bandai.find_joint("Shoulder_L")] == bandai.find_joint("Shoulder_R"));
  CHECK(p[bandai.find_joint("Toes_R")] == bandai.find_joint("Toes_L"));
  CHECK(p[bandai.find_joint("Hips")] == bandai.find_joint("Hips"));
  const auto cmu = golden("cmu_131_01.bvh");
  const auto q = mirror_pairs(cmu);
  CHECK(q[cmu.find_joint("LHipJoint")] == cmu.find_joint("RHipJoint"));
  CHECK(q[cmu.find_joint("lhand")] == cmu.find_joint("rhand"));
  CHECK(q[cmu.find_joint("LFingers")] == cmu.find_joint("RFingers"));
  CHECK(q[cmu.find_joint("lowerback")] == cmu.find_joint("lowerback"));
  int paired = 0;
  for (std::size_t j = 0; j < q.size(); ++j) paired += q[j] != static_cast<int>(j);
  // 12 joint pairs (per leg 5, per arm 7) and 3 End Site pairs (toe, fingers, thumb).
  CHECK(paired == 2 * (12 + 3));
}

TEST_CASE("mirror reflects world positions onto the counterpart and is an involution",
          "[edit][data]") {
  for (const char* name : {"dataset-2_walk-turn-left_normal_001.bvh", "cmu_131_01.bvh"}) {
    CAPTURE(name);
    const auto doc = golden(name);
    const auto m = mirror(doc);
    const auto pair = mirror_pairs(doc);
    const auto w = forward_kinematics(doc), wm = forward_kinematics(m);
    double worst = 0;
    for (int f = 0; f < doc.frame_count; ++f)
      for (int n = 0; n < w.nodes; ++n) {
        const vec3 src = w.positions_at(f)[pair[n]];
        worst = std::max(worst, length(wm.positions_at(f)[n] - vec3{-src.x, src.y, src.z}));
      }
    CHECK(worst < 1e-9);
    const auto back = mirror(m);
    CHECK(back.motion == doc.motion);
    for (std::size_t j = 0; j < doc.joints.size(); ++j) {
      CHECK(back.joints[j].offset.x == doc.joints[j].offset.x);
      CHECK(back.joints[j].offset.z == doc.joints[j].offset.z);
    }
  }
}

TEST_CASE("mirroring between joints of different channel layouts goes through rotations",
          "[edit]") {
  const auto doc = parse_bvh(
      "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n"
      "JOINT LeftArm\n{\nOFFSET 2 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\nEnd "
      "Site\n{\nOFFSET 3 1 0\n}\n}\n"
      "JOINT RightArm\n{\nOFFSET -2 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\nEnd "
      "Site\n{\nOFFSET -3 1 0\n}\n}\n}\n"
      "MOTION\nFrames: 2\nFrame Time: 0.5\n1 2 3 10 20 30 -40 50 60\n1 2 3 170 -20 175 -40 50 "
      "-170\n",
      "layouts");
  const auto m = mirror(doc);
  const auto pair = mirror_pairs(doc);
  const auto w = forward_kinematics(doc), wm = forward_kinematics(m);
  for (int f = 0; f < 2; ++f)
    for (int n = 0; n < w.nodes; ++n) {
      const vec3 src = w.positions_at(f)[pair[n]];
      CHECK(length(wm.positions_at(f)[n] - vec3{-src.x, src.y, src.z}) < 1e-9);
    }
}

TEST_CASE("scale_lengths scales every world position", "[edit][data]") {
  auto doc = golden("dataset-2_run_normal_001.bvh");
  const auto before = forward_kinematics(doc);
  scale_lengths(doc, 0.01);
  const auto after = forward_kinematics(doc);
  double worst = 0;
  for (std::size_t i = 0; i < before.positions.size(); ++i)
    worst = std::max(worst, length(after.positions[i] - before.positions[i] * 0.01));
  CHECK(worst < 1e-9);
}

TEST_CASE("corruption: noise and spikes on non-root rotation channels only, unless asked",
          "[edit][data]") {
  const auto take = read_bvh_file(test::golden("dataset-2_walk_normal_013.bvh").string());
  const BvhJoint& root = take.joints[0];
  auto differs = [&](const BvhDocument& d, int f, const BvhJoint& j, int c) {
    return d.frame(f)[j.first_channel + c] != take.frame(f)[j.first_channel + c];
  };
  const auto noisy = corrupt(take, {});
  for (int f = 0; f < take.frame_count; ++f)
    for (std::size_t c = 0; c < root.channels.size(); ++c)
      REQUIRE_FALSE(differs(noisy, f, root, int(c)));  // the root is untouched
  // Every non-root rotation channel moved, by about 3 degrees (sigma), positions not at all.
  double square = 0;
  long long count = 0;
  for (int f = 0; f < take.frame_count; ++f)
    for (std::size_t j = 1; j < take.joints.size(); ++j) {
      const BvhJoint& joint = take.joints[j];
      for (int c : rotation_channels(joint)) {
        const double d =
            noisy.frame(f)[joint.first_channel + c] - take.frame(f)[joint.first_channel + c];
        if (std::abs(d) < 20) {  // leave out the spikes
          square += d * d;
          ++count;
        }
      }
      for (std::size_t c = 0; c < joint.channels.size(); ++c)
        if (is_position(joint.channels[c])) REQUIRE_FALSE(differs(noisy, f, joint, int(c)));
    }
  CHECK(std::sqrt(square / double(count)) == Approx(3).epsilon(0.02));
  // Spikes alone: round(2 % of the frames) frames, each with one non-root joint moved by
  // exactly +-30 degrees on each of its rotation channels.
  Corruption spikes_only;
  spikes_only.noise_degrees = 0;
  spikes_only.seed = 5;
  const auto spiked = corrupt(take, spikes_only);
  int frames = 0;
  for (int f = 0; f < take.frame_count; ++f) {
    int joints = 0;
    for (std::size_t j = 0; j < take.joints.size(); ++j) {
      const BvhJoint& joint = take.joints[j];
      bool moved = false;
      for (int c : rotation_channels(joint))
        if (differs(spiked, f, joint, c)) {
          moved = true;
          CHECK(std::abs(spiked.frame(f)[joint.first_channel + c] -
                         take.frame(f)[joint.first_channel + c]) == Approx(30));
        }
      if (!moved) continue;
      CHECK(j > 0);
      for (int c : rotation_channels(joint)) CHECK(differs(spiked, f, joint, c));
      ++joints;
    }
    CHECK(joints <= 1);
    frames += joints;
  }
  CHECK(frames == int(std::lround(0.02 * take.frame_count)));
  // Seeded: the same seed gives the same take; the root joins in only when asked.
  CHECK(corrupt(take, {}).motion == noisy.motion);
  Corruption with_root;
  with_root.root = true;
  const auto rooted = corrupt(take, with_root);
  bool root_moved = false;
  for (int c : rotation_channels(root)) root_moved = root_moved || differs(rooted, 0, root, c);
  CHECK(root_moved);
}

TEST_CASE("smooth_rotations drops a spike, shrinks noise and keeps positions", "[edit][data]") {
  const auto take = golden("dataset-2_walk_normal_013.bvh");
  // The angle (degrees) between a joint's local rotations in two documents at a frame.
  auto apart = [](const BvhDocument& a, const BvhDocument& b, int frame, std::size_t j) {
    const quat qa = local_transform(a.joints[j], a.frame(frame)).rotation;
    const quat qb = local_transform(b.joints[j], b.frame(frame)).rotation;
    return rad_to_deg(angle_of(conjugate(qa) * qb));
  };
  // A held pose (every frame the middle frame) with one frame of one joint turned 30 degrees
  // on each axis: the spike is dropped, not spread, and every other frame stays the pose.
  BvhDocument held = take;
  const int middle = take.frame_count / 2;
  for (int f = 0; f < held.frame_count; ++f)
    std::copy(take.frame(middle), take.frame(middle) + take.channel_count, held.frame(f));
  BvhDocument spiked = held;
  const std::size_t knee = std::size_t(take.find_joint("LowerLeg_L"));
  for (int c : rotation_channels(take.joints[knee]))
    spiked.frame(40)[take.joints[knee].first_channel + c] += 30;
  const auto smoothed = smooth_rotations(spiked, 6);
  for (int f = 0; f < take.frame_count; ++f)
    for (std::size_t j = 0; j < take.joints.size(); ++j)
      REQUIRE(apart(smoothed, held, f, j) < 1e-6);
  // Noise of 3 degrees per channel on the real walk (30 fps): smoothing over 2 frames brings the
  // rotations closer to the clean take than the noise left them (4.7 -> 2.6 degrees on average;
  // wider, the walk's own motion is blurred: 3.1 over 3 frames).
  Corruption noise_only;
  noise_only.spike_share = 0;
  const auto noisy = corrupt(take, noise_only);
  const auto cleaned = smooth_rotations(noisy, 2);
  double before = 0, after = 0;
  int count = 0;
  for (int f = 10; f < take.frame_count - 10; ++f)
    for (std::size_t j = 1; j < take.joints.size(); ++j) {
      if (rotation_channels(take.joints[j]).size() != 3) continue;
      before += apart(noisy, take, f, j);
      after += apart(cleaned, take, f, j);
      ++count;
    }
  CHECK(before / count > 4);  // degrees: three channels of sigma 3
  INFO("mean angle to the clean take " << before / count << " -> " << after / count);
  CHECK(after / count < 0.65 * before / count);
  // Position channels are the input's; sigma 0 changes nothing.
  for (int f = 0; f < take.frame_count; ++f)
    for (const auto& joint : take.joints)
      for (std::size_t c = 0; c < joint.channels.size(); ++c)
        if (is_position(joint.channels[c]))
          REQUIRE(cleaned.frame(f)[joint.first_channel + c] ==
                  noisy.frame(f)[joint.first_channel + c]);
  CHECK(smooth_rotations(noisy, 0).motion == noisy.motion);
  CHECK_THROWS_AS(smooth_rotations(noisy, -1), std::invalid_argument);
  CHECK_THROWS_AS(smooth_rotations(noisy, 6, 0), std::invalid_argument);
}

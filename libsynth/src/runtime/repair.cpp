#include "strider/synth/repair.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "strider/common/fileio.h"
#include "strider/motion/edit.h"
#include "strider/motion/ik.h"

namespace strider::synth {

namespace {

nlohmann::ordered_json to_json(const motion::ConstraintCosts& c) {
  return {{"foot", c.foot},     {"floor", c.floor},
          {"bone", c.bone},     {"trajectory", c.trajectory},
          {"total", c.total()}, {"bone_length_error_cm", c.bone_length_error_cm}};
}

// The costs of the input's own features (no network involved), mean over its windows.
motion::ConstraintCosts input_costs(const Segments& set, const motion::SkeletonProfile& profile,
                                    const std::vector<motion::ConstraintTargets>& targets,
                                    const std::vector<double>& lengths,
                                    const motion::ConstraintWeights& weights) {
  std::vector<motion::ConstraintCosts> each;
  for (std::size_t b = 0; b < set.windows.size(); ++b)
    each.push_back(motion::constraint_costs<float>(set.windows[b].values.data(),
                                                   set.windows[b].frames, profile, lengths,
                                                   targets[b], weights, nullptr));
  return motion::mean_costs(each);
}

// Repeats the document's last frame until it has `frames` frames (no change if it has as many).
void hold_last_frame(motion::BvhDocument& doc, int frames) {
  const auto c = static_cast<std::ptrdiff_t>(doc.channel_count);
  for (; doc.frame_count < frames; ++doc.frame_count)
    doc.motion.insert(doc.motion.end(), doc.motion.end() - c, doc.motion.end());
}

}  // namespace

const settings::Schema<RepairOptions>& repair_settings() {
  static const auto schema = [] {
    settings::Schema<RepairOptions> s("the repair config");
    s.choice("method", &RepairOptions::method,
             {{"robust", RepairMethod::robust}, {"projection", RepairMethod::projection}},
             "robust: keep the input where it is right (neither outlier nor noise) on top of the "
             "manifold's motion; projection: the manifold's motion alone")
        .merge(&RepairOptions::optimise, optimise_settings())
        .number("smoothing", &RepairOptions::smoothing, 0, 1000,
                "Gaussian smoothing (frames at the model's rate) of the input's joint positions "
                "before encoding; for noisy input")
        .number("relabel_speed", &RepairOptions::relabel_speed, 0.01, 100,
                "Contact speed limit (m/s) when the contacts are relabelled halfway")
        .merge(&RepairOptions::robust, motion::robust_settings());
    return s;
  }();
  return schema;
}

namespace {

// A take as repair sees it: at the model's rate, through its profile, cut into the network's
// pieces with their constraint targets.
struct EncodedTake {
  motion::BvhDocument take;     // the input at the model's frame rate
  motion::BvhDocument held_on;  // the same with its last frame once more (see encode_take)
  std::vector<int> map;         // map_profile's: profile point -> joint of the take
  motion::FeatureOptions seen;  // how its features are taken: positions smoothed by smoothing
  motion::Features features;    // of held_on, seen so
  std::vector<double> lengths;  // m: the take's bone lengths (profile_bone_lengths)
  Segments set;
  std::vector<motion::ConstraintTargets> targets;
};

EncodedTake encode_take(const Model& model, const motion::BvhDocument& input,
                        const motion::SkeletonProfile& profile, const std::string& source,
                        const RepairOptions& options) {
  EncodedTake e;
  e.take = at_frame_rate(input, model.fps);
  if (e.take.frame_count < 2) throw std::runtime_error(source + ": needs at least two frames");
  e.map = map_profile(profile, e.take, source);
  // A feature row holds a frame and the step to the next, so features drop the last frame's
  // pose (profile_world_positions repeats the last row for it, and the output's last frame was
  // its last but one: 2.9 cm MPJPE on a clean 30 fps take). Seen with its last frame once more,
  // the take keeps every frame's own pose, in the manifold's motion as in the input's; the
  // extra frame is dropped again from the positions.
  e.held_on = e.take;
  hold_last_frame(e.held_on, e.take.frame_count + 1);
  e.seen.position_sigma = options.smoothing;
  e.features = compute_features(e.held_on, profile, e.map, e.seen);
  e.lengths = motion::profile_bone_lengths(e.take, profile);
  e.set = cut_segments(e.features, model, options.segment_frames);
  e.targets = targets_of(e.set.windows);
  return e;
}

// The constraint pass on the hidden units `h`, in two halves of the steps: the first pulls
// towards the input's own contact labels (unreliable on noisy input: a jittering foot is never
// slow), the second towards the labels of the motion the first half made, at relabel_speed.
// Each half ends at its best step.
OptimiseResult constrain(Workspace& ws, const motion::SkeletonProfile& profile,
                         nn::Tensor<float>& h, EncodedTake& e, const RepairOptions& options) {
  OptimiseOptions pass = options.optimise;
  pass.keep_best = true;
  pass.iterations = options.optimise.iterations / 2;
  OptimiseResult opt = optimise_constraints(ws, profile, h, e.targets, e.lengths, pass);
  if (options.optimise.iterations > 0) {
    motion::FeatureOptions relabel = e.seen;
    relabel.contact_speed = options.relabel_speed;
    relabel_contacts(ws, profile, h, ws.model.fps, relabel, e.targets);
    pass.iterations = options.optimise.iterations - pass.iterations;
    const OptimiseResult second = optimise_constraints(ws, profile, h, e.targets, e.lengths, pass);
    opt.after = second.after;
    opt.iterations += second.iterations;
  }
  return opt;
}

// The frames where the manifold's motion (world `positions` of `repaired`, frames x joints)
// plants each foot point: the rule of the features on its decoded motion, with the
// relabelling's speed limit. One flag list per profile point, empty for points that are no foot.
std::vector<std::vector<bool>> planted_by_manifold(const std::vector<motion::vec3>& positions,
                                                   const motion::Features& repaired,
                                                   const motion::SkeletonProfile& profile,
                                                   int frames, double fps, double relabel_speed) {
  const int J = int(profile.joints.size()), N = frames;
  std::vector<std::vector<bool>> planted(std::size_t(J), std::vector<bool>{});
  motion::FeatureOptions rule;
  rule.contact_speed = relabel_speed;
  const motion::FeatureLayout layout = profile.layout();
  for (int k = 0; k < 4; ++k) {
    const int j = profile.contacts[std::size_t(k)];
    auto& p = planted[std::size_t(j)];
    p.assign(std::size_t(N), false);
    for (int t = 0; t < N; ++t) {
      const int u = std::min(t, N - 2), row = std::min(t, repaired.frames - 1);
      const double speed =
          length(positions[std::size_t(u + 1) * J + j] - positions[std::size_t(u) * J + j]) * fps;
      p[std::size_t(t)] =
          motion::is_planted(k, speed, repaired.row(row)[layout.position(j) + 1], rule);
    }
  }
  return planted;
}

// The repaired world positions on the input's skeleton at its own rate and frame count. IK takes
// what positions do not fix (the twist of a bone, the joints between two of the profile's
// points: a CMU LHipJoint or LowerBack) from its source frames. For a robust repair those are
// the input's rotations robustly smoothed (keep_sigma, spikes dropped), so that the input's
// noise does not come back through them: a noisy LHipJoint moved a planted foot.
motion::IkResult fit_take(const motion::BvhDocument& input, const motion::BvhDocument& take,
                          const motion::SkeletonProfile& profile,
                          const std::vector<motion::vec3>& positions, double fps,
                          const RepairOptions& options) {
  motion::IkResult ik =
      fit_positions(options.method == RepairMethod::robust
                        ? motion::smooth_rotations(take, options.robust.keep_sigma * fps)
                        : take,
                    profile, positions, take.frame_count, take.frame_time);
  ik.motion = at_frame_rate(ik.motion, 1 / source_frame_time(input));
  // resample() keeps the duration, which at the model's rate may end up to one source frame
  // short (e.g. 994 frames at 120 fps): the last frame is held to give the input's count.
  motion::BvhDocument& out = ik.motion;
  hold_last_frame(out, input.frame_count);
  if (out.frame_count > input.frame_count) out = trim(out, 0, input.frame_count);
  out.frame_time = input.frame_time;  // written back as it was
  return ik;
}

}  // namespace

RepairResult repair(Workspace& ws, const motion::BvhDocument& input,
                    const motion::SkeletonProfile& profile, const std::string& source,
                    const RepairOptions& options) {
  if (profile.channels() != ws.model.channels)
    throw std::runtime_error(source + ": profile '" + profile.name + "' gives " +
                             std::to_string(profile.channels()) + " channels, the model has " +
                             std::to_string(ws.model.channels));
  RepairResult result;
  RepairReport& report = result.report;
  Stopwatch watch;
  EncodedTake e = [&] {
    try {
      return encode_take(ws.model, input, profile, source, options);
    } catch (const std::exception& ex) {
      throw std::runtime_error(about_file(source, ex.what()));
    }
  }();
  report.ms.add("features", watch.lap_ms());

  nn::Tensor<float> h = ws.autoencoder.encode(e.set.x);
  report.ms.add("encode", watch.lap_ms());
  const OptimiseResult opt = constrain(ws, profile, h, e, options);
  report.ms.add("optimise", watch.lap_ms());
  const motion::Features repaired = decode_blend(ws, h, e.set);
  report.ms.add("decode", watch.lap_ms());

  const int N = e.take.frame_count;
  auto positions =
      profile_world_positions(repaired, profile, e.features.yaw[0], e.features.reference[0]);
  positions.resize(std::size_t(N) * profile.joints.size());
  if (options.method == RepairMethod::robust) {
    // The input's own positions, through the same features and integration as the manifold's
    // (unsmoothed), so that both live in one frame.
    const motion::Features raw = compute_features(e.held_on, profile, e.map);
    auto given = profile_world_positions(raw, profile, raw.yaw[0], raw.reference[0]);
    given.resize(positions.size());
    const int step = std::max(1, int(std::lround(ws.model.fps * source_frame_time(input))));
    // Feet to hold: planted in the manifold's motion; hold_planted keeps the frames where the
    // kept foot itself is slow.
    const auto planted =
        planted_by_manifold(positions, repaired, profile, N, ws.model.fps, options.relabel_speed);
    const motion::KeptInput kept =
        motion::keep_robust(positions, given, planted, profile, ws.model.fps, step, options.robust);
    positions = kept.positions;
    report.outlier_share = kept.outlier_share;
    report.kept_residual_cm = kept.kept_residual_cm;
    report.ms.add("keep", watch.lap_ms());
  }
  motion::IkResult ik = fit_take(input, e.take, profile, positions, ws.model.fps, options);
  result.motion = std::move(ik.motion);
  report.ms.add("ik", watch.lap_ms());

  report.input = source;
  report.profile = profile.name;
  report.model = ws.model.source;
  report.frames = input.frame_count;
  report.fps = input.frame_rate();
  report.segments = int(e.set.windows.size());
  report.options = options;
  report.iterations = opt.iterations;
  report.input_costs = input_costs(e.set, profile, e.targets, e.lengths, options.optimise.weights);
  report.projected = opt.before;
  report.repaired = opt.after;
  report.ik_mean_error_mm = 1000 * ik.mean_error_m;
  report.ik_max_error_mm = 1000 * ik.max_error_m;
  return result;
}

nlohmann::ordered_json to_json(const RepairReport& r) {
  nlohmann::ordered_json j;
  j["input"] = r.input;
  j["profile"] = r.profile;
  j["model"] = r.model;
  j["frames"] = r.frames;
  j["fps"] = r.fps;
  j["segments"] = r.segments;
  j["options"] = repair_settings().to_json(r.options);
  j["iterations"] = r.iterations;
  j["costs"] = {{"input", to_json(r.input_costs)},
                {"projected", to_json(r.projected)},
                {"repaired", to_json(r.repaired)}};
  j["ik"] = {{"mean_error_mm", r.ik_mean_error_mm}, {"max_error_mm", r.ik_max_error_mm}};
  if (r.options.method == RepairMethod::robust)
    j["robust"] = {{"outlier_share", r.outlier_share}, {"kept_residual_cm", r.kept_residual_cm}};
  j["ms"] = r.ms.to_json();
  if (!r.output.empty()) j["output"] = r.output;
  return j;
}

RepairReport repair_file(Workspace& ws, const std::string& input_path,
                         const std::string& output_path, const RepairOptions& options,
                         const std::string& skeleton, const std::string& profiles_dir) {
  Stopwatch watch;
  const motion::BvhDocument input = motion::read_bvh_file(input_path);
  const double parse_ms = watch.lap_ms();
  const std::string source = input_name(input_path);
  if (input.frame_count == 0) throw std::runtime_error(source + ": the take has no frames");
  RepairResult result =
      repair(ws, input, profile_for_take(ws.model, input, source, skeleton, profiles_dir), source,
             options);
  watch.lap_ms();
  write_bvh_file(result.motion, output_path);
  result.report.ms.add("parse", parse_ms);
  result.report.ms.add("write", watch.lap_ms());
  result.report.output = output_path;
  return result.report;
}

}  // namespace strider::synth

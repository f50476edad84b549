#include "strider/synth/repair.h"

#include <chrono>
#include <cmath>

#include "strider/common/fileio.h"
#include "strider/motion/edit.h"
#include "strider/motion/ik.h"

namespace strider::synth {

namespace {

nlohmann::ordered_json to_json(const ConstraintCosts& c) {
  return {{"foot", c.foot},     {"floor", c.floor},
          {"bone", c.bone},     {"trajectory", c.trajectory},
          {"total", c.total()}, {"bone_length_error_cm", c.bone_length_error_cm}};
}

// The costs of the input's own features (no network involved), mean over its windows.
ConstraintCosts input_costs(const WindowSet& set, const motion::SkeletonProfile& profile,
                            const std::vector<ConstraintTargets>& targets,
                            const std::vector<double>& lengths, const ConstraintWeights& weights) {
  std::vector<ConstraintCosts> each;
  for (std::size_t b = 0; b < set.windows.size(); ++b)
    each.push_back(constraint_costs<float>(set.windows[b].values.data(), set.windows[b].frames,
                                           profile, lengths, targets[b], weights, nullptr));
  return mean_costs(each);
}

}  // namespace

const settings::Schema<RepairOptions>& repair_settings() {
  static const auto schema = [] {
    settings::Schema<RepairOptions> s("the repair config");
    s.merge(&RepairOptions::optimise, optimise_settings())
        .number("smoothing", &RepairOptions::smoothing, 0, 1000,
                "Gaussian smoothing (frames at the model's rate) of the input's joint positions "
                "before encoding; for noisy input")
        .number("relabel_speed", &RepairOptions::relabel_speed, 0.01, 100,
                "Contact speed limit (m/s) when the contacts are relabelled halfway");
    return s;
  }();
  return schema;
}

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
  const motion::BvhDocument take = at_frame_rate(input, ws.model.fps);
  if (take.frame_count < 2) throw std::runtime_error(source + ": needs at least two frames");
  const auto map = map_profile(profile, take, source);
  motion::FeatureOptions seen;
  seen.position_sigma = options.smoothing;
  const motion::Features features = compute_features(take, profile, map, seen);
  const auto lengths = profile_bone_lengths(take, profile);
  const WindowSet set = cut_windows(features, ws.model, options.segment_frames);
  auto targets = targets_of(set.windows);
  report.ms.add("features", watch.lap_ms());

  nn::Tensor<float> h = ws.autoencoder.encode(set.x);
  report.ms.add("encode", watch.lap_ms());
  // Two passes: the first half of the steps pulls towards the input's own contact labels
  // (unreliable on noisy input: a jittering foot is never slow), the second towards the labels
  // of the motion the first pass made, with a more generous speed limit.
  OptimiseOptions pass = options.optimise;
  pass.iterations = options.optimise.iterations / 2;
  OptimiseResult opt = optimise_constraints(ws, profile, h, targets, lengths, pass);
  if (options.optimise.iterations > 0) {
    motion::FeatureOptions relabel = seen;
    relabel.contact_speed = options.relabel_speed;
    relabel_contacts(ws, profile, h, ws.model.fps, relabel, targets);
    pass.iterations = options.optimise.iterations - pass.iterations;
    const OptimiseResult second = optimise_constraints(ws, profile, h, targets, lengths, pass);
    opt.after = second.after;
    opt.iterations += second.iterations;
  }
  report.ms.add("optimise", watch.lap_ms());
  const motion::Features repaired = decode_blend(ws, h, set);
  report.ms.add("decode", watch.lap_ms());

  const auto positions =
      profile_world_positions(repaired, profile, features.yaw[0], features.reference[0]);
  motion::IkResult ik = fit_positions(take, profile, positions, take.frame_count, take.frame_time);
  result.motion = at_frame_rate(ik.motion, 1 / source_frame_time(input));
  // resample() keeps the duration, which at the model's rate may end up to one source frame
  // short (e.g. 994 frames at 120 fps): the last frame is held to give the input's count.
  motion::BvhDocument& out = result.motion;
  while (out.frame_count < input.frame_count) {
    out.motion.insert(out.motion.end(), out.motion.end() - out.channel_count, out.motion.end());
    ++out.frame_count;
  }
  if (out.frame_count > input.frame_count) out = trim(out, 0, input.frame_count);
  out.frame_time = input.frame_time;  // written back as it was
  report.ms.add("ik", watch.lap_ms());

  report.input = source;
  report.profile = profile.name;
  report.model = ws.model.source;
  report.frames = input.frame_count;
  report.fps = input.frame_rate();
  report.segments = int(set.windows.size());
  report.options = options;
  report.iterations = opt.iterations;
  report.input_costs = input_costs(set, profile, targets, lengths, options.optimise.weights);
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

#include "strider/synth/repair.h"

#include <chrono>
#include <cmath>

#include "strider/common/fileio.h"
#include "strider/motion/edit.h"
#include "strider/motion/ik.h"

namespace strider::synth {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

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

RepairOptions load_repair_options(const std::string& path) {
  RepairOptions o;
  const nlohmann::json j = read_json_object(path, "the repair config");
  auto bad = [&](const std::string& what) { return std::runtime_error(path + ": " + what); };
  try {
    for (const auto& [key, v] : j.items()) {
      if (read_optimise_option(o.optimise, key, v, path)) continue;
      if (key == "smoothing")
        o.smoothing = v.get<double>();
      else if (key == "relabel_speed")
        o.relabel_speed = v.get<double>();
      else if (key == "comment" || key.rfind("_", 0) == 0)
        continue;
      else
        throw bad("unknown key '" + key + "' in the repair config");
    }
  } catch (const nlohmann::json::exception& e) {
    throw bad(e.what());
  }
  check_optimise_options(o.optimise, path);
  if (o.smoothing < 0 || !(o.relabel_speed > 0)) throw bad("smoothing >= 0 and relabel_speed > 0");
  return o;
}

nlohmann::ordered_json to_json(const RepairOptions& o) {
  auto j = optimise_options_json(o.optimise);
  j["smoothing"] = o.smoothing;
  j["relabel_speed"] = o.relabel_speed;
  return j;
}

RepairResult repair(Model& model, const motion::BvhDocument& input,
                    const motion::SkeletonProfile& profile, const std::string& source,
                    const RepairOptions& options) {
  if (profile.channels() != model.channels)
    throw std::runtime_error(source + ": profile '" + profile.name + "' gives " +
                             std::to_string(profile.channels()) + " channels, the model has " +
                             std::to_string(model.channels));
  nlohmann::ordered_json ms;
  auto t = Clock::now();
  const motion::BvhDocument take = at_frame_rate(input, model.fps);
  if (take.frame_count < 2) throw std::runtime_error(source + ": needs at least two frames");
  const auto map = map_profile(profile, take, source);
  motion::FeatureOptions seen;
  seen.position_sigma = options.smoothing;
  const motion::Features features = compute_features(take, profile, map, seen);
  const auto lengths = profile_bone_lengths(take, profile);
  const WindowSet set = cut_windows(features, model, options.segment_frames);
  auto targets = targets_of(set.windows);
  ms["features"] = ms_since(t);

  t = Clock::now();
  nn::Rng rng(0);
  nn::Tensor<float> h = model.autoencoder.encode(set.x, false, rng);
  ms["encode"] = ms_since(t);
  t = Clock::now();
  // Two passes: the first half of the steps pulls towards the input's own contact labels
  // (unreliable on noisy input: a jittering foot is never slow), the second towards the labels
  // of the motion the first pass made, with a more generous speed limit.
  OptimiseOptions pass = options.optimise;
  pass.iterations = options.optimise.iterations / 2;
  OptimiseResult opt = optimise_constraints(model, profile, h, targets, lengths, pass);
  if (options.optimise.iterations > 0) {
    motion::FeatureOptions relabel = seen;
    relabel.contact_speed = options.relabel_speed;
    relabel_contacts(model, profile, h, model.fps, relabel, targets);
    pass.iterations = options.optimise.iterations - pass.iterations;
    const OptimiseResult second = optimise_constraints(model, profile, h, targets, lengths, pass);
    opt.after = second.after;
    opt.iterations += second.iterations;
  }
  ms["optimise"] = ms_since(t);
  t = Clock::now();
  const motion::Features repaired = decode_blend(model, h, set);
  ms["decode"] = ms_since(t);

  t = Clock::now();
  const auto positions =
      profile_world_positions(repaired, profile, features.yaw[0], features.reference[0]);
  motion::IkResult ik = fit_positions(take, profile, positions, take.frame_count, take.frame_time);
  RepairResult result;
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
  ms["ik"] = ms_since(t);

  auto& r = result.report;
  r["input"] = source;
  r["profile"] = profile.name;
  r["model"] = model.source;
  r["frames"] = input.frame_count;
  r["fps"] = input.frame_rate();
  r["segments"] = set.windows.size();
  r["options"] = to_json(options);
  r["iterations"] = opt.iterations;
  r["costs"] = {
      {"input", to_json(input_costs(set, profile, targets, lengths, options.optimise.weights))},
      {"projected", to_json(opt.before)},
      {"repaired", to_json(opt.after)}};
  r["ik"] = {{"mean_error_mm", 1000 * ik.mean_error_m}, {"max_error_mm", 1000 * ik.max_error_m}};
  r["ms"] = ms;
  return result;
}

nlohmann::ordered_json repair_file(Model& model, const std::string& input_path,
                                   const std::string& output_path, const RepairOptions& options,
                                   const std::string& skeleton, const std::string& profiles_dir) {
  auto t = Clock::now();
  const motion::BvhDocument input = motion::read_bvh_file(input_path);
  const double parse_ms = ms_since(t);
  const std::string source = input_path == "-" ? "<stdin>" : input_path;
  RepairResult result =
      repair(model, input, profile_for_take(model, input, source, skeleton, profiles_dir), source,
             options);
  t = Clock::now();
  write_bvh_file(result.motion, output_path);
  auto& ms = result.report["ms"];
  ms["parse"] = parse_ms;
  ms["write"] = ms_since(t);
  double total = 0;
  for (const auto& [k, v] : ms.items()) total += v.get<double>();
  ms["total"] = total;
  result.report["output"] = output_path;
  return result.report;
}

}  // namespace strider::synth

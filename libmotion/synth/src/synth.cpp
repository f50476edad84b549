#include "strider/synth/synth.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "strider/common/fileio.h"
#include "strider/motion/edit.h"
#include "strider/motion/ik.h"
#include "strider/nn/adam.h"
#include "strider/nn/loss.h"

namespace strider::synth {

using namespace strider::nn;

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

motion::Features features_of(const Model& model, const motion::BvhDocument& clip,
                             const motion::SkeletonProfile& profile, const std::string& source) {
  if (profile.channels() != model.channels)
    throw std::runtime_error(source + ": profile '" + profile.name +
                             "' does not give the model's channels");
  const motion::BvhDocument doc = at_frame_rate(clip, model.fps);
  if (doc.frame_count < 2) throw std::runtime_error(source + ": needs at least two frames");
  return compute_features(doc, profile, map_profile(profile, doc, source));
}

// The 7 trajectory channels of the windows' normalised input: segments x 7 x frames.
Tensor<float> trajectory_tensor(const WindowSet& set, int channels) {
  const int B = set.x.batch, F = set.x.frames, root = channels - 7;
  Tensor<float> t(B, 7, F);
  for (int b = 0; b < B; ++b)
    std::copy(set.x.sample(b) + std::size_t(root) * F, set.x.sample(b) + std::size_t(channels) * F,
              t.sample(b));
  return t;
}

// Mean over segments of Gram(H) = H H^T / frames.
std::vector<float> mean_gram(const Tensor<float>& h) {
  std::vector<float> g;
  gram(h, g);
  const std::size_t C2 = std::size_t(h.channels) * h.channels;
  std::vector<float> mean(C2, 0.f);
  for (int b = 0; b < h.batch; ++b)
    for (std::size_t i = 0; i < C2; ++i) mean[i] += g[std::size_t(b) * C2 + i] / float(h.batch);
  return mean;
}

double relative_distance(const std::vector<float>& a, const std::vector<float>& b) {
  double d = 0, n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    d += double(a[i] - b[i]) * double(a[i] - b[i]);
    n += double(b[i]) * double(b[i]);
  }
  return n > 0 ? std::sqrt(d / n) : 0;
}

}  // namespace

SynthOptions load_synth_options(const std::string& path) {
  SynthOptions o;
  const nlohmann::json j = read_json_object(path, "the synthesis config");
  auto bad = [&](const std::string& what) { return std::runtime_error(path + ": " + what); };
  try {
    for (const auto& [key, v] : j.items()) {
      if (key == "method")
        o.method = v.get<std::string>();
      else if (key == "style_iterations")
        o.style_iterations = v.get<int>();
      else if (key == "style_learning_rate")
        o.style_learning_rate = v.get<double>();
      else if (key == "alpha")
        o.alpha = v.get<double>();
      else if (key == "beta")
        o.beta = v.get<double>();
      else if (key == "style_through_decoder")
        o.style_through_decoder = v.get<bool>();
      else if (key == "constraint_style_share")
        o.constraint_style_share = v.get<double>();
      else if (key == "seed")
        o.seed = v.get<std::uint64_t>();
      else if (key == "constraints") {
        for (const auto& [k, x] : v.items())
          if (!read_optimise_option(o.constraints, k, x, path))
            throw bad("unknown key 'constraints." + k + "'");
      } else if (key == "comment" || key.rfind("_", 0) == 0)
        continue;
      else
        throw bad("unknown key '" + key + "' in the synthesis config");
    }
  } catch (const nlohmann::json::exception& e) {
    throw bad(e.what());
  }
  check_optimise_options(o.constraints, path);
  if (o.method != "seed" && o.method != "holden")
    throw bad("method must be \"seed\" or \"holden\"");
  if (o.style_iterations < -1 || !(o.style_learning_rate > 0) || o.alpha < 0 || o.beta < 0 ||
      o.constraint_style_share < 0)
    throw bad(
        "style_iterations >= 0 (or -1), style_learning_rate > 0, alpha, beta, "
        "constraint_style_share >= 0");
  return o;
}

nlohmann::ordered_json to_json(const SynthOptions& o) {
  return {{"method", o.method},
          {"style_iterations", o.style_iterations},
          {"style_learning_rate", o.style_learning_rate},
          {"alpha", o.alpha},
          {"beta", o.beta},
          {"style_through_decoder", o.style_through_decoder},
          {"constraint_style_share", o.constraint_style_share},
          {"seed", o.seed},
          {"constraints", optimise_options_json(o.constraints)}};
}

PathInput path_from_clip(const Model& model, const motion::BvhDocument& clip,
                         const motion::SkeletonProfile& profile, const std::string& source) {
  PathInput p;
  p.source = source;
  p.motion = features_of(model, clip, profile, source);
  p.trajectory = p.motion;
  p.start_yaw = p.motion.yaw[0];
  p.start_reference = p.motion.reference[0];
  return p;
}

PathInput path_from_spec(const Model& model, const PathSpec& spec, const std::string& source) {
  if (!model.gait)
    throw std::runtime_error(
        model.source + ": holds no gait model, so it cannot follow a path spec (" + source + ")");
  const PathTrajectory t = [&] {
    try {
      return trajectory_of(spec, model.fps);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(source + ": " + e.what());
    }
  }();
  const auto channels = path_channels(*model.gait, t);
  PathInput p;
  p.source = source;
  p.trajectory.frames = t.frames;
  p.trajectory.channels = model.channels;
  p.trajectory.values.assign(std::size_t(t.frames) * model.channels, 0.0);
  const int root = model.channels - 7;
  for (int f = 0; f < t.frames; ++f)
    for (int k = 0; k < 7; ++k) p.trajectory.row(f)[root + k] = channels[std::size_t(f) * 7 + k];
  // The pose channels are left at the mean pose (they are not read, but they are normalised).
  for (int f = 0; f < t.frames; ++f)
    for (int c = 0; c < root; ++c) p.trajectory.row(f)[c] = model.stats.mean[std::size_t(c)];
  p.trajectory.yaw = t.yaw;
  p.trajectory.reference = t.reference;
  p.start_yaw = t.yaw[0];
  p.start_reference = t.reference[0];
  return p;
}

std::vector<float> style_of_clip(Model& model, const motion::BvhDocument& clip,
                                 const motion::SkeletonProfile& profile) {
  const motion::Features f = features_of(model, clip, profile, "the content clip");
  const WindowSet set = cut_windows(f, model);
  Rng rng(0);
  return mean_gram(model.autoencoder.encode(set.x, false, rng));
}

std::vector<float> style_of_name(const Model& model, const std::string& name) {
  const auto it = model.styles.find(name);
  if (it != model.styles.end()) return it->second;
  std::string names;
  for (const auto& [k, v] : model.styles) names += (names.empty() ? "" : ", ") + k;
  throw std::runtime_error(model.source + ": no style '" + name + "' in the style bank (" +
                           (names.empty() ? "it is empty" : names) + ")");
}

SynthResult synthesize(Model& model, const PathInput& path, const std::vector<float>& style,
                       const motion::BvhDocument& skeleton,
                       const motion::SkeletonProfile& skeleton_profile,
                       const SynthOptions& options) {
  if (options.method != "seed" && options.method != "holden")
    throw std::invalid_argument("method must be seed or holden");
  const bool holden = options.method == "holden";
  if (holden && path.motion.frames == 0)
    throw std::runtime_error(
        "Holden's method takes its content from a path clip's motion, not a path spec; use "
        "--method seed");
  if (!holden && !model.regressor)
    throw std::runtime_error(model.source + ": has no regressor (an autoencoder checkpoint?)");
  nlohmann::ordered_json ms;
  Rng rng(options.seed);

  // Content: H_c from the path.
  auto t = Clock::now();
  const WindowSet set = cut_windows(holden ? path.motion : path.trajectory, model);
  const Tensor<float> hc =
      holden ? model.autoencoder.encode(set.x, false, rng)
             : model.regressor->forward(trajectory_tensor(set, model.channels), false, rng);
  ms["content"] = ms_since(t);

  // Style: descent on H from H_c (seed) or from noise (Holden).
  t = Clock::now();
  Parameter<float> hidden("hidden", {hc.batch, hc.channels, hc.frames});
  if (holden) {
    double var = 0;
    for (float v : hc.data) var += double(v) * v / double(hc.data.size());
    for (auto& v : hidden.value) v = float(rng.normal() * std::sqrt(var));
  } else {
    hidden.value = hc.data;
  }
  const int steps = options.style_iterations >= 0 ? options.style_iterations : holden ? 250 : 50;
  Adam<float> adam(AdamOptions{options.style_learning_rate, 0.9, 0.999, 1e-8});
  Tensor<float> h(hc.batch, hc.channels, hc.frames), dh;
  double style_before = 0, style_after = 0;
  Tensor<float> dy, de;
  // alpha * |Gram - G_s|^2 of H (or of the motion it decodes to), gradient into dh.
  auto style_loss = [&](const Tensor<float>& hv, Tensor<float>& grad, double alpha) {
    if (!options.style_through_decoder) return gram_loss(hv, style, alpha, &grad);
    // The style of the motion H decodes to, as the encoder sees it: Gram(encode(decode(H))),
    // so the descent cannot reach the target with hidden units no motion has.
    const Tensor<float>& y = model.autoencoder.decode(hv, false, rng);
    const Tensor<float>& e = model.autoencoder.encode(y, false, rng);
    de.resize_zero(e.batch, e.channels, e.frames);
    const double loss = gram_loss(e, style, alpha, &de);
    dy.resize_zero(y.batch, y.channels, y.frames);
    model.autoencoder.backward_encode(de, &dy);
    model.autoencoder.backward_decode(dy, &grad);
    return loss;
  };
  for (int it = 0; it <= steps; ++it) {
    h.data = hidden.value;
    dh.resize_zero(h.batch, h.channels, h.frames);
    const double loss =
        squared_distance(h, hc, options.beta, &dh) + style_loss(h, dh, options.alpha);
    if (it == 0) style_before = loss;
    check_descent("the style descent", it, style_before, loss);
    style_after = loss;
    if (it == steps) break;
    hidden.grad = dh.data;
    adam.step({&hidden}, it + 1);
  }
  ms["style"] = ms_since(t);

  // Constraints: the path's trajectory and contacts, the output skeleton's bone lengths.
  t = Clock::now();
  const auto targets =
      targets_of(set.windows);  // the trajectory channels are the path's either way
  const motion::BvhDocument source = at_frame_rate(skeleton, model.fps);
  const auto lengths = profile_bone_lengths(source, skeleton_profile);
  // The style is held during the constraint pass, which would otherwise undo it (eq. 14).
  HiddenTerm hold_style;
  if (options.constraint_style_share > 0)
    hold_style = [&](const Tensor<float>& hv, Tensor<float>& grad) {
      return style_loss(hv, grad, options.alpha * options.constraint_style_share);
    };
  const OptimiseResult constrained = optimise_constraints(model, skeleton_profile, h, targets,
                                                          lengths, options.constraints, hold_style);
  ms["constraints"] = ms_since(t);

  t = Clock::now();
  motion::Features out = decode_blend(model, h, set);
  // The decoded root path against the path's, both from the path's start (before the poses are
  // put on the path's own root motion below).
  const auto ref = world_positions(out, int(skeleton_profile.joints.size()), path.start_yaw,
                                   path.start_reference);
  const auto want = world_positions(path.trajectory, int(skeleton_profile.joints.size()),
                                    path.start_yaw, path.start_reference);
  double path_error = 0;
  const int J1 = int(skeleton_profile.joints.size()) + 1;
  for (int f = 0; f < out.frames; ++f) {
    motion::vec3 d = ref[std::size_t(f) * J1] - want[std::size_t(f) * J1];
    d.y = 0;
    path_error += length(d) / out.frames;
  }

  // The constraint pass brings the root motion within a hair of the path's, but a hair per
  // frame adds up over a long take: the path's own root motion places the poses.
  const int root = model.channels - 7;
  double root_change = 0;
  for (int f = 0; f < out.frames; ++f)
    for (int k = 0; k < 3; ++k) {
      root_change =
          std::max(root_change, std::abs(out.row(f)[root + k] - path.trajectory.row(f)[root + k]));
      out.row(f)[root + k] = path.trajectory.row(f)[root + k];
    }
  Rng unused(0);
  const WindowSet again = cut_windows(out, model);
  const std::vector<float> out_style = mean_gram(model.autoencoder.encode(again.x, false, unused));
  ms["decode"] = ms_since(t);

  t = Clock::now();
  const auto positions =
      profile_world_positions(out, skeleton_profile, path.start_yaw, path.start_reference);
  motion::IkResult ik =
      fit_positions(source, skeleton_profile, positions, out.frames + 1, 1 / model.fps);
  ms["ik"] = ms_since(t);
  double total = 0;
  for (const auto& [k, v] : ms.items()) total += v.get<double>();
  ms["total"] = total;

  SynthResult result;
  result.motion = std::move(ik.motion);
  // The written take's own root path (hips on the floor, as features see it) against the
  // path's, and its mean speed against the path's.
  const motion::Features written = compute_features(
      result.motion, skeleton_profile, map_profile(skeleton_profile, result.motion, "output"));
  double written_error = 0, written_distance = 0, planned_distance = 0;
  for (int f = 0; f < written.frames; ++f) {
    motion::vec3 d = written.reference[std::size_t(f)] - path.trajectory.reference[std::size_t(f)];
    d.y = 0;
    written_error += length(d) / written.frames;
    written_distance +=
        length(written.reference[std::size_t(f) + 1] - written.reference[std::size_t(f)]);
    motion::vec3 p =
        path.trajectory.reference[std::size_t(f) + 1] - path.trajectory.reference[std::size_t(f)];
    p.y = 0;
    planned_distance += length(p);
  }
  auto& r = result.report;
  r["method"] = options.method;
  r["path"] = path.source;
  r["frames"] = result.motion.frame_count;
  r["fps"] = model.fps;
  r["segments"] = set.windows.size();
  r["style_iterations"] = steps;
  r["constraint_iterations"] = constrained.iterations;
  r["style_loss"] = {{"before", style_before}, {"after", style_after}};
  r["constraint_costs"] = {{"before", constrained.before.total()},
                           {"after", constrained.after.total()},
                           {"bone_length_error_cm", constrained.after.bone_length_error_cm}};
  r["scores"] = {
      {"style_distance", relative_distance(out_style, style)},
      {"path_error_m", path_error},
      {"written_path_error_m", written_error},
      {"written_speed_ratio", planned_distance > 0 ? written_distance / planned_distance : 1.0}};
  if (path.motion.frames > 0) {
    // The baseline: how far the path clip's own style is from the target.
    Rng r0(0);
    r["scores"]["path_clip_style_distance"] =
        relative_distance(mean_gram(model.autoencoder.encode(set.x, false, r0)), style);
  }
  r["root_motion_replaced_max"] = root_change;
  r["ik"] = {{"mean_error_mm", 1000 * ik.mean_error_m}, {"max_error_mm", 1000 * ik.max_error_m}};
  r["ms"] = ms;
  return result;
}

}  // namespace strider::synth

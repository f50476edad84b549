#include "strider/synth/synth.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "strider/common/fileio.h"
#include "strider/motion/edit.h"
#include "strider/motion/ik.h"
#include "strider/nn/adam.h"
#include "strider/nn/loss.h"
#include "strider/synth/classify.h"

namespace strider::synth {

using namespace strider::nn;

namespace {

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
Tensor<float> trajectory_tensor(const Segments& set, int channels) {
  const auto layout = motion::FeatureLayout::of_channels(channels);
  const int B = set.x.batch, F = set.x.frames, T = layout.kTrajectoryChannels;
  Tensor<float> t(B, T, F);
  for (int b = 0; b < B; ++b)
    std::copy(set.x.sample(b) + std::size_t(layout.trajectory()) * F,
              set.x.sample(b) + std::size_t(layout.trajectory() + T) * F, t.sample(b));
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

const settings::Schema<SynthOptions>& synth_settings() {
  static const auto schema = [] {
    settings::Schema<SynthOptions> s("the synthesis config");
    s.choice("method", &SynthOptions::method,
             {{"seed", SynthMethod::seed}, {"holden", SynthMethod::holden}},
             "seed (regressor, then style descent) or holden (noise, more steps)")
        .integer("style_iterations", &SynthOptions::style_iterations, -1, 100000,
                 "Adam steps of the style descent (-1: 50 seed, 250 holden)")
        .number("style_learning_rate", &SynthOptions::style_learning_rate, 1e-9, 10,
                "Adam step size of the style descent")
        .number("alpha", &SynthOptions::alpha, 0, 1e9, "Weight of the style (Gram) loss")
        .number("beta", &SynthOptions::beta, 0, 1e9, "Weight of the content loss")
        .flag("style_through_decoder", &SynthOptions::style_through_decoder,
              "The style loss on encode(decode(H)) instead of on H")
        .number("constraint_style_share", &SynthOptions::constraint_style_share, 0, 1,
                "Weight of the style loss in the constraint pass, as a share of alpha")
        .integer("seed", &SynthOptions::seed, 0, 18446744073709551615.0,
                 "Seed of Holden's starting noise")
        .number("smoothing", &SynthOptions::smoothing, 0, motion::kMaxSigmaFrames,
                "Gaussian sigma (frames at the model's rate) of the joint positions along time "
                "before IK: removes the decoder's frame-to-frame jitter (0: none)")
        .number("foot_smoothing", &SynthOptions::foot_smoothing, 0, motion::kMaxSigmaFrames,
                "The same for the four foot joints (ankles and toes), whose landings the decoder "
                "brakes harder than mocap does")
        .group("constraints", &SynthOptions::constraints, optimise_settings(),
               "The constraint pass");
    return s;
  }();
  return schema;
}

PathInput path_from_clip(const Model& model, const motion::BvhDocument& clip,
                         const motion::SkeletonProfile& profile, const std::string& source) {
  PathInput p;
  p.source = source;
  p.motion = features_of(model, clip, profile, source);
  p.trajectory = p.motion;
  p.start_yaw = p.motion.yaw[0];
  p.start_reference = p.motion.reference[0];
  p.body_scale = profile.body_scale;
  return p;
}

namespace {

// The path with its lengths (root velocity, reference points) in `body_scale` instead of its
// own.
PathInput rescaled(const PathInput& path, double body_scale) {
  PathInput p = path;
  const double k = body_scale / path.body_scale;
  p.body_scale = body_scale;
  if (k == 1) return p;
  for (motion::Features* f : {&p.trajectory, &p.motion}) {
    if (f->frames == 0) continue;
    const auto layout = motion::FeatureLayout::of_channels(f->channels);
    for (int t = 0; t < f->frames; ++t) {
      f->row(t)[layout.root_vx()] *= k;
      f->row(t)[layout.root_vz()] *= k;
    }
    for (auto& r : f->reference) r = r * k;
  }
  p.start_reference = p.start_reference * k;
  return p;
}

}  // namespace

PathInput path_from_spec(const Model& model, const motion::PathSpec& spec,
                         const std::string& source, double cadence_scale) {
  if (!model.gait)
    throw std::runtime_error(
        model.source + ": holds no gait model, so it cannot follow a path spec (" + source + ")");
  const motion::PathTrajectory t = [&] {
    try {
      return motion::trajectory_of(spec, model.fps);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(source + ": " + e.what());
    }
  }();
  const auto channels = motion::path_channels(*model.gait, t, cadence_scale);
  PathInput p;
  p.source = source;
  p.trajectory.frames = t.frames;
  p.trajectory.channels = model.channels;
  p.trajectory.values.assign(std::size_t(t.frames) * model.channels, 0.0);
  const auto layout = motion::FeatureLayout::of_channels(model.channels);
  const int T = layout.kTrajectoryChannels;
  for (int f = 0; f < t.frames; ++f)
    for (int k = 0; k < T; ++k)
      p.trajectory.row(f)[layout.trajectory() + k] = channels[std::size_t(f) * T + k];
  // The pose channels are left at the mean pose (they are not read, but they are normalised).
  for (int f = 0; f < t.frames; ++f)
    for (int c = layout.positions; c < layout.root; ++c)
      p.trajectory.row(f)[c] = model.stats.mean[std::size_t(c)];
  p.trajectory.yaw = t.yaw;
  p.trajectory.reference = t.reference;
  p.start_yaw = t.yaw[0];
  p.start_reference = t.reference[0];
  return p;
}

std::vector<float> style_of_motion(Workspace& ws, const motion::Features& features) {
  const Segments set = cut_segments(features, ws.model);
  return mean_gram(ws.autoencoder.encode(set.x));
}

std::vector<float> style_of_clip(Workspace& ws, const motion::BvhDocument& clip,
                                 const motion::SkeletonProfile& profile) {
  return style_of_motion(ws, features_of(ws.model, clip, profile, "the content clip"));
}

double path_speed(const Model& model, const PathInput& path) {
  const auto layout = motion::FeatureLayout::of_channels(model.channels);
  std::vector<double> speed;
  for (int f = 0; f < path.trajectory.frames; ++f)
    speed.push_back(std::hypot(path.trajectory.row(f)[layout.root_vx()],
                               path.trajectory.row(f)[layout.root_vz()]) *
                    model.fps);
  return motion::moving_speed(speed, model.gait ? model.gait->standing_speed : 0.15);
}

double typical_speed(const Model& model, const std::string& style, const std::string& kind) {
  if (!model.gait) return 0;
  const auto s = model.gait->styles.find(style);
  if (s == model.gait->styles.end()) return 0;
  const auto k = s->second.find(kind);
  return k == s->second.end() ? 0 : k->second.speed;
}

std::string choose_content_kind(const Model& model, const std::string& style, double speed) {
  const auto bank = model.style_kinds.find(style);
  if (bank == model.style_kinds.end() || bank->second.empty()) return "";
  if (speed <= 0) return bank->second.count("walk") ? "walk" : bank->second.begin()->first;
  std::string best = bank->second.count("walk") ? "walk" : bank->second.begin()->first;
  double best_gap = 1e300;
  for (const auto& [kind, gram] : bank->second) {
    const double typical = typical_speed(model, style, kind);
    if (typical <= 0) continue;
    const double gap = std::abs(std::log(speed / typical));
    if (gap < best_gap) best_gap = gap, best = kind;
  }
  return best;
}

std::string style_line(const Model& model, const std::string& style) {
  std::string line = style;
  const double speed = typical_speed(model, style, choose_content_kind(model, style, 0));
  char text[96];
  if (speed > 0) {
    std::snprintf(text, sizeof text, "  %.2f m/s ", speed);
    line += text;
  }
  const auto kinds = model.style_kinds.find(style);
  if (kinds == model.style_kinds.end()) return line;
  std::string list;
  for (const auto& [kind, gram] : kinds->second) {
    list += (list.empty() ? " " : ", ") + kind;
    if (model.gait && model.gait->styles.count(style) && model.gait->styles.at(style).count(kind)) {
      const motion::StyleGait& g = model.gait->styles.at(style).at(kind);
      std::snprintf(text, sizeof text, " %.2f m/s %.2f Hz", g.speed, g.cadence);
      list += text;
    }
  }
  return line + list;
}

std::vector<float> style_of_name(const Model& model, const std::string& name,
                                 const std::string& kind) {
  const auto it = model.styles.find(name);
  if (it != model.styles.end()) {
    const auto kinds = model.style_kinds.find(name);
    if (kind.empty() || kinds == model.style_kinds.end()) return it->second;
    const auto k = kinds->second.find(kind);
    if (k != kinds->second.end()) return k->second;
    std::string names;
    for (const auto& [n, v] : kinds->second) names += (names.empty() ? "" : ", ") + n;
    throw std::runtime_error(model.source + ": style '" + name + "' has no content kind '" + kind +
                             "' (" + names + ")");
  }
  std::string names;
  for (const auto& [k, v] : model.styles) names += (names.empty() ? "" : ", ") + k;
  throw std::runtime_error(model.source + ": no style '" + name + "' in the style bank (" +
                           (names.empty() ? "it is empty" : names) + ")");
}

namespace {

// The style loss alpha * |Gram - G_s|^2 of H, or of the motion H decodes to as the encoder sees
// it (Gram(encode(decode(H)))), so the descent cannot reach the target with hidden units no
// motion has. Gradient accumulated into `grad`.
class StyleLoss {
 public:
  StyleLoss(Workspace& ws, const std::vector<float>& style, bool through_decoder)
      : ws_(ws), style_(style), through_decoder_(through_decoder) {}
  double operator()(const Tensor<float>& h, Tensor<float>& grad, double alpha) {
    if (!through_decoder_) return gram_loss(h, style_, alpha, &grad);
    const Tensor<float>& y = ws_.autoencoder.decode(h);
    const Tensor<float>& e = ws_.autoencoder.encode(y);
    de_.resize_zero(e.batch, e.channels, e.frames);
    const double loss = gram_loss(e, style_, alpha, &de_);
    dy_.resize_zero(y.batch, y.channels, y.frames);
    ws_.autoencoder.backward_encode(de_, &dy_);
    ws_.autoencoder.backward_decode(dy_, &grad);
    return loss;
  }

 private:
  Workspace& ws_;
  const std::vector<float>& style_;
  bool through_decoder_;
  Tensor<float> dy_, de_;
};

// Content: H_c from the path: the regressor on its trajectory (seed) or the encoding of the
// path clip's motion (Holden).
Tensor<float> content_of(Workspace& ws, const Segments& set, bool holden) {
  return holden ? ws.autoencoder.encode(set.x)
                : ws.regressor->forward(trajectory_tensor(set, ws.model.channels));
}

// Style: Adam on alpha |Gram - G_s|^2 + beta |H - H_c|^2 from H_c (seed) or from noise of H_c's
// spread (Holden). Returns H; the report gets the losses and steps.
Tensor<float> descend_style(const Tensor<float>& hc, StyleLoss& style_loss, bool holden,
                            const SynthOptions& options, SynthReport& report) {
  Rng rng(options.seed);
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
  for (int it = 0; it <= steps; ++it) {
    h.data = hidden.value;
    dh.resize_zero(h.batch, h.channels, h.frames);
    const double loss =
        squared_distance(h, hc, options.beta, &dh) + style_loss(h, dh, options.alpha);
    if (it == 0) report.style_loss_before = loss;
    check_descent("the style descent", it, report.style_loss_before, loss);
    report.style_loss_after = loss;
    if (it == steps) break;
    hidden.grad = dh.data;
    adam.step({&hidden}, it + 1);
  }
  report.style_iterations = steps;
  return h;
}

// Mean over frames of the horizontal distance between the reference points (the first of the
// J + 1 positions per frame) of two integrated takes.
double mean_root_distance(const std::vector<motion::vec3>& a, const std::vector<motion::vec3>& b,
                          int frames, int per_frame) {
  double sum = 0;
  for (int f = 0; f < frames; ++f) {
    motion::vec3 d = a[std::size_t(f) * per_frame] - b[std::size_t(f) * per_frame];
    d.y = 0;
    sum += length(d) / frames;
  }
  return sum;
}

// Every joint's track of `positions` (frames x joints) smoothed along time (smooth_in_time) by
// its own sigma (frames).
std::vector<motion::vec3> smoothed_in_time(std::vector<motion::vec3> positions, int frames,
                                           const std::vector<double>& sigmas) {
  const int joints = int(sigmas.size());
  std::vector<double> track(static_cast<std::size_t>(frames));
  for (int j = 0; j < joints; ++j)
    for (double motion::vec3::*axis : {&motion::vec3::x, &motion::vec3::y, &motion::vec3::z}) {
      const double sigma = sigmas[std::size_t(j)];
      if (sigma <= 0) continue;
      auto at = [&](int t) -> double& { return positions[std::size_t(t) * joints + j].*axis; };
      for (int t = 0; t < frames; ++t) track[std::size_t(t)] = at(t);
      track = motion::smooth_in_time(track, sigma);
      for (int t = 0; t < frames; ++t) at(t) = track[std::size_t(t)];
    }
  return positions;
}

// Place: the decoded motion's root channels replaced by the path's own (the constraint pass
// brings them within a hair of the path's, but a hair per frame adds up over a long take).
// Returns the largest change of a root channel.
double put_on_path(motion::Features& out, const PathInput& path, int channels) {
  const auto layout = motion::FeatureLayout::of_channels(channels);
  double change = 0;
  for (int f = 0; f < out.frames; ++f)
    for (int c = layout.root; c < layout.contacts; ++c) {
      change = std::max(change, std::abs(out.row(f)[c] - path.trajectory.row(f)[c]));
      out.row(f)[c] = path.trajectory.row(f)[c];
    }
  return change;
}

// Score: the written take's own root path (hips on the floor, as features see it) against the
// path's: mean distance, and distance covered over the path's.
void score_written(const motion::BvhDocument& written_take, const motion::SkeletonProfile& profile,
                   const PathInput& path, SynthScores& scores) {
  const motion::Features written = compute_features(
      written_take, profile, map_profile(profile, written_take, "the synthesised take"));
  double error = 0, error_max = 0, distance = 0, planned = 0;
  for (int f = 0; f < written.frames; ++f) {
    const auto i = std::size_t(f);
    motion::vec3 d = written.reference[i] - path.trajectory.reference[i];
    d.y = 0;
    error += length(d) / written.frames;
    error_max = std::max(error_max, length(d));
    distance += length(written.reference[i + 1] - written.reference[i]);
    motion::vec3 p = path.trajectory.reference[i + 1] - path.trajectory.reference[i];
    p.y = 0;
    planned += length(p);
  }
  scores.written_path_error_m = error;
  scores.written_path_error_max_m = error_max;
  scores.written_speed_ratio = planned > 0 ? distance / planned : 1.0;
}

}  // namespace

SynthResult synthesize(Workspace& ws, const PathInput& given_path, const std::vector<float>& style,
                       const motion::BvhDocument& skeleton,
                       const motion::SkeletonProfile& skeleton_profile,
                       const SynthOptions& options) {
  const Model& model = ws.model;
  const PathInput path = rescaled(given_path, skeleton_profile.body_scale);
  const bool holden = options.method == SynthMethod::holden;
  if (holden && path.motion.frames == 0)
    throw std::runtime_error(
        "Holden's method takes its content from a path clip's motion, not a path spec; use "
        "--method seed");
  if (!holden && !ws.regressor)
    throw std::runtime_error(model.source + ": has no regressor (an autoencoder checkpoint?)");
  SynthResult result;
  SynthReport& report = result.report;
  report.method = options.method;
  report.path = path.source;
  report.fps = model.fps;
  Stopwatch watch;

  const Segments set = cut_segments(holden ? path.motion : path.trajectory, model);
  const Tensor<float> hc = content_of(ws, set, holden);
  report.segments = int(set.windows.size());
  report.ms.add("content", watch.lap_ms());

  StyleLoss style_loss(ws, style, options.style_through_decoder);
  Tensor<float> h = descend_style(hc, style_loss, holden, options, report);
  report.ms.add("style", watch.lap_ms());

  // Constrain: the path's trajectory and contacts, the output skeleton's bone lengths; the
  // style is held during the pass, which would otherwise undo it (eq. 14).
  const auto targets = targets_of(set.windows);  // the path's trajectory channels either way
  const motion::BvhDocument source = at_frame_rate(skeleton, model.fps);
  const auto lengths = motion::profile_bone_lengths(source, skeleton_profile);
  HiddenTerm hold_style;
  if (options.constraint_style_share > 0)
    hold_style = [&](const Tensor<float>& hv, Tensor<float>& grad) {
      return style_loss(hv, grad, options.alpha * options.constraint_style_share);
    };
  const OptimiseResult constrained = optimise_constraints(ws, skeleton_profile, h, targets, lengths,
                                                          options.constraints, hold_style);
  report.constraint_iterations = constrained.iterations;
  report.constraints_before = constrained.before;
  report.constraints_after = constrained.after;
  report.ms.add("constraints", watch.lap_ms());

  // Place.
  motion::Features out = decode_blend(ws, h, set);
  const int J = int(skeleton_profile.joints.size());
  report.scores.decoded_path_error_m = mean_root_distance(
      world_positions(out, J, path.start_yaw, path.start_reference),
      world_positions(path.trajectory, J, path.start_yaw, path.start_reference), out.frames, J + 1);
  report.root_motion_replaced_max = put_on_path(out, path, model.channels);
  report.scores.style_distance =
      relative_distance(mean_gram(ws.autoencoder.encode(cut_segments(out, model).x)), style);
  report.ms.add("decode", watch.lap_ms());
  std::vector<double> sigmas(std::size_t(J), options.smoothing);
  for (int k : skeleton_profile.contacts) sigmas[std::size_t(k)] = options.foot_smoothing;
  const auto positions = smoothed_in_time(
      profile_world_positions(out, skeleton_profile, path.start_yaw, path.start_reference),
      out.frames + 1, sigmas);
  motion::IkResult ik =
      fit_positions(source, skeleton_profile, positions, out.frames + 1, 1 / model.fps);
  report.ms.add("ik", watch.lap_ms());
  result.motion = std::move(ik.motion);
  report.frames = result.motion.frame_count;
  report.ik_mean_error_mm = 1000 * ik.mean_error_m;
  report.ik_max_error_mm = 1000 * ik.max_error_m;

  // Score.
  score_written(result.motion, skeleton_profile, path, report.scores);
  if (path.motion.frames > 0)
    report.scores.path_clip_style_distance =
        relative_distance(mean_gram(ws.autoencoder.encode(set.x)), style);
  return result;
}

nlohmann::ordered_json to_json(const SynthReport& r) {
  nlohmann::ordered_json j;
  j["method"] = to_string(r.method);
  j["path"] = r.path;
  if (!r.style.empty()) {
    j["style"] = r.style;
    j["content_kind"] = r.content_kind;
  }
  if (r.default_speed > 0) j["default_speed_m_s"] = r.default_speed;
  j["frames"] = r.frames;
  j["fps"] = r.fps;
  j["segments"] = r.segments;
  j["style_iterations"] = r.style_iterations;
  j["constraint_iterations"] = r.constraint_iterations;
  j["style_loss"] = {{"before", r.style_loss_before}, {"after", r.style_loss_after}};
  j["constraint_costs"] = {{"before", r.constraints_before.total()},
                           {"after", r.constraints_after.total()},
                           {"bone_length_error_cm", r.constraints_after.bone_length_error_cm}};
  const SynthScores& s = r.scores;
  j["scores"] = {{"style_distance", s.style_distance},
                 {"decoded_path_error_m", s.decoded_path_error_m},
                 {"written_path_error_m", s.written_path_error_m},
                 {"written_path_error_max_m", s.written_path_error_max_m},
                 {"written_speed_ratio", s.written_speed_ratio}};
  if (s.path_clip_style_distance)
    j["scores"]["path_clip_style_distance"] = *s.path_clip_style_distance;
  if (s.wanted_style_probability) {
    j["scores"]["classified_style"] = s.classified_style;
    j["scores"]["wanted_style"] = s.wanted_style;
    j["scores"]["wanted_style_probability"] = *s.wanted_style_probability;
  }
  j["root_motion_replaced_max"] = r.root_motion_replaced_max;
  j["ik"] = {{"mean_error_mm", r.ik_mean_error_mm}, {"max_error_mm", r.ik_max_error_mm}};
  j["ms"] = r.ms.to_json();
  return j;
}

}  // namespace strider::synth

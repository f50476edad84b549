#include "strider/synth/hidden.h"

#include <cmath>
#include <cstdio>

#include "strider/nn/adam.h"

namespace strider::synth {

using namespace strider::nn;

Segments cut_segments(const motion::Features& features, const Model& model, int max_frames) {
  Segments set;
  set.rows = features.frames;
  max_frames = std::max(max_frames - max_frames % 2, 2 * model.window);
  if (features.frames <= max_frames) {
    set.windows = make_windows(features, 0, features.frames + features.frames % 2, max_frames);
  } else {
    set.overlap = model.window;
    set.windows = make_windows(features, 0, max_frames, max_frames - set.overlap);
  }
  const int B = int(set.windows.size()), C = model.channels, W = set.windows[0].frames;
  set.x.reshape(B, C, W);
  for (int b = 0; b < B; ++b) {
    motion::Window w = set.windows[std::size_t(b)];
    normalise(w, model.stats);
    std::copy(w.values.begin(), w.values.end(), set.x.sample(b));
  }
  return set;
}

std::vector<motion::ConstraintTargets> targets_of(const std::vector<motion::Window>& windows) {
  std::vector<motion::ConstraintTargets> out;
  for (const motion::Window& w : windows) {
    const int F = w.frames;
    const auto layout = motion::FeatureLayout::of_channels(w.channels);
    motion::ConstraintTargets t;
    t.trajectory.assign(w.values.begin() + std::ptrdiff_t(layout.root) * F,
                        w.values.begin() + std::ptrdiff_t(layout.contacts) * F);
    t.contacts.assign(w.values.begin() + std::ptrdiff_t(layout.contacts) * F,
                      w.values.begin() + std::ptrdiff_t(layout.channels) * F);
    t.mask = w.mask;
    out.push_back(std::move(t));
  }
  return out;
}

const settings::Schema<OptimiseOptions>& optimise_settings() {
  static const auto schema = [] {
    settings::Schema<motion::ConstraintWeights> weights("the constraint weights");
    weights
        .number("foot", &motion::ConstraintWeights::foot, 0, 1e6,
                "Weight of planted feet not moving")
        .number("floor", &motion::ConstraintWeights::floor, 0, 1e6,
                "Weight of feet not below the floor")
        .number("bone", &motion::ConstraintWeights::bone, 0, 1e6, "Weight of the bone lengths")
        .number("trajectory", &motion::ConstraintWeights::trajectory, 0, 1e6,
                "Weight of the root velocity and turning");
    settings::Schema<OptimiseOptions> s("the constraint settings");
    s.integer("iterations", &OptimiseOptions::iterations, 0, 100000,
              "Adam steps on the hidden units (0: the plain projection)")
        .number("learning_rate", &OptimiseOptions::learning_rate, 1e-9, 10, "Adam step size")
        .number("tolerance", &OptimiseOptions::tolerance, 0, 1,
                "Stop once ten steps improve the cost by less than this share")
        .integer("contact_fade_frames", &OptimiseOptions::contact_fade_frames, 0, 60,
                 "Frames over which a planted foot's weight eases in and out at a contact change "
                 "(0: full weight up to the change, which snaps the foot's speed)")
        .group("weights", &OptimiseOptions::weights, weights, "Weights of the costs");
    return s;
  }();
  return schema;
}

namespace {

// Decodes h, un-normalises into v (windows x channels x frames); returns the decoder output.
const Tensor<float>& decode_motion(Workspace& ws, const Tensor<float>& h, std::vector<float>& v) {
  const Tensor<float>& y = ws.autoencoder.decode(h);
  v.resize(y.data.size());
  const int C = y.channels, F = y.frames;
  for (int b = 0; b < y.batch; ++b)
    for (int c = 0; c < C; ++c) {
      const float s = float(ws.model.stats.std[std::size_t(c)]),
                  m = float(ws.model.stats.mean[std::size_t(c)]);
      const float* src = y.sample(b) + std::size_t(c) * F;
      float* dst = v.data() + (std::size_t(b) * C + c) * F;
      for (int t = 0; t < F; ++t) dst[t] = src[t] * s + m;
    }
  return y;
}

// Costs of every window, mean over windows; gradient (with respect to the normalised decoder
// output, mean over windows) into dy when not null.
motion::ConstraintCosts window_costs(const Model& model, const motion::SkeletonProfile& profile,
                                     const std::vector<float>& v, int batch,
                                     const std::vector<motion::ConstraintTargets>& targets,
                                     const std::vector<double>& bone_lengths,
                                     const motion::ConstraintWeights& weights, Tensor<float>* dy) {
  const int C = model.channels, F = int(v.size() / (std::size_t(batch) * C));
  std::vector<motion::ConstraintCosts> each(static_cast<std::size_t>(batch));
  if (dy) dy->resize_zero(batch, C, F);
#pragma omp parallel for schedule(static)
  for (int b = 0; b < batch; ++b)
    each[std::size_t(b)] =
        motion::constraint_costs(v.data() + std::size_t(b) * C * F, F, profile, bone_lengths,
                                 targets[std::size_t(b)], weights, dy ? dy->sample(b) : nullptr);
  const motion::ConstraintCosts mean = motion::mean_costs(each);
  if (dy)
    for (int b = 0; b < batch; ++b)
      for (int c = 0; c < C; ++c) {
        const float s = float(model.stats.std[std::size_t(c)]) / float(batch);
        float* g = dy->sample(b) + std::size_t(c) * F;
        for (int t = 0; t < F; ++t) g[t] *= s;
      }
  return mean;
}

}  // namespace

motion::ConstraintCosts costs_of(Workspace& ws, const motion::SkeletonProfile& profile,
                                 const Tensor<float>& h,
                                 const std::vector<motion::ConstraintTargets>& targets,
                                 const std::vector<double>& bone_lengths,
                                 const motion::ConstraintWeights& weights) {
  std::vector<float> v;
  decode_motion(ws, h, v);
  return window_costs(ws.model, profile, v, h.batch, targets, bone_lengths, weights, nullptr);
}

void check_descent(const std::string& what, int step, double first, double loss) {
  const bool finite = std::isfinite(loss);
  if (finite && !(loss > 1 && loss > kMaxLossGrowth * first)) return;
  char text[256];
  if (!finite)
    std::snprintf(text, sizeof text, "%s diverged at step %d: the loss is %g", what.c_str(), step,
                  loss);
  else
    std::snprintf(text, sizeof text,
                  "%s diverged at step %d: the loss grew from %.4g to %.4g (more than %g times)",
                  what.c_str(), step, first, loss, kMaxLossGrowth);
  throw std::runtime_error(std::string(text) +
                           "; lower the learning rate or the loss weights (--alpha, --beta)");
}

OptimiseResult optimise_constraints(Workspace& ws, const motion::SkeletonProfile& profile,
                                    Tensor<float>& h,
                                    const std::vector<motion::ConstraintTargets>& targets,
                                    const std::vector<double>& bone_lengths,
                                    const OptimiseOptions& options, const HiddenTerm& extra) {
  std::vector<motion::ConstraintTargets> faded = targets;
  for (auto& t : faded)
    t.contacts =
        motion::faded_contacts(t.contacts, t.mask, int(t.mask.size()), options.contact_fade_frames);
  OptimiseResult result;
  Parameter<float> hidden("hidden", {h.batch, h.channels, h.frames});
  hidden.value = h.data;
  Adam<float> adam(AdamOptions{options.learning_rate, 0.9, 0.999, 1e-8});
  std::vector<float> v;
  Tensor<float> dy, dh;
  std::vector<double> totals;
  std::vector<float> best_h;  // options.keep_best: the hidden values of least total cost
  motion::ConstraintCosts best_costs;
  for (int it = 0;; ++it) {
    h.data = hidden.value;
    decode_motion(ws, h, v);
    const motion::ConstraintCosts costs =
        window_costs(ws.model, profile, v, h.batch, faded, bone_lengths, options.weights, &dy);
    if (it == 0) result.before = costs;
    result.after = costs;
    result.iterations = it;
    if (options.keep_best && (best_h.empty() || costs.total() < best_costs.total())) {
      best_h = h.data;
      best_costs = costs;
    }
    totals.push_back(costs.total());
    check_descent("the constraint optimisation", it, totals.front(), costs.total());
    if (it == options.iterations) break;
    if (it >= 10 && totals[std::size_t(it) - 10] - costs.total() <
                        options.tolerance * totals[std::size_t(it) - 10])
      break;
    dh.resize_zero(h.batch, h.channels, h.frames);
    ws.autoencoder.backward_decode(dy, &dh);
    // After: it may run the networks again, overwriting their buffers.
    if (extra)
      check_descent("the constraint optimisation's extra term", it, HUGE_VAL, extra(h, dh));
    hidden.grad = dh.data;
    adam.step({&hidden}, it + 1);
  }
  if (options.keep_best && !best_h.empty()) {
    h.data = best_h;
    result.after = best_costs;
  }
  return result;
}

void relabel_contacts(Workspace& ws, const motion::SkeletonProfile& profile, const Tensor<float>& h,
                      double fps, const motion::FeatureOptions& options,
                      std::vector<motion::ConstraintTargets>& targets) {
  std::vector<float> v;
  decode_motion(ws, h, v);
  const motion::FeatureLayout layout = profile.layout();
  const int C = ws.model.channels, F = h.frames * 2;
  for (int b = 0; b < h.batch; ++b) {
    const float* m = v.data() + std::size_t(b) * C * F;
    auto& contacts = targets[std::size_t(b)].contacts;
    for (int k = 0; k < 4; ++k) {
      const int c = layout.position(profile.contacts[std::size_t(k)]);
      for (int t = 0; t < F; ++t) {
        const int u = std::min(t, F - 2);  // the last frame takes the speed of the one before
        const double speed = length(motion::foot_step(m, F, c, layout.root, u)) * fps;
        const double y = m[std::size_t(c + 1) * F + t];
        contacts[std::size_t(k) * F + t] = is_planted(k, speed, y, options) ? 1.f : 0.f;
      }
    }
  }
}

motion::Features decode_blend(Workspace& ws, const Tensor<float>& h, const Segments& set) {
  std::vector<float> v;
  decode_motion(ws, h, v);
  const auto& windows = set.windows;
  const int rows = set.rows, C = ws.model.channels, F = windows[0].frames, overlap = set.overlap;
  motion::Features out;
  out.frames = rows;
  out.channels = C;
  out.values.assign(std::size_t(rows) * C, 0.0);
  std::vector<double> weight(std::size_t(rows), 0.0);
  for (std::size_t b = 0; b < windows.size(); ++b) {
    const motion::Window& w = windows[b];
    for (int t = 0; t < F; ++t) {
      const int row = w.start + t;
      if (w.mask[std::size_t(t)] == 0 || row >= rows) continue;
      // Linear ramps over the overlaps; none at the take's own ends.
      double k = 1;
      if (b > 0) k = std::min(k, (t + 0.5) / overlap);
      if (b + 1 < windows.size()) k = std::min(k, (F - t - 0.5) / overlap);
      weight[std::size_t(row)] += k;
      for (int c = 0; c < C; ++c)
        out.row(row)[c] += k * v[(b * C + std::size_t(c)) * F + std::size_t(t)];
    }
  }
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < C; ++c) out.row(r)[c] /= weight[std::size_t(r)];
  return out;
}

std::vector<motion::vec3> profile_world_positions(const motion::Features& features,
                                                  const motion::SkeletonProfile& profile,
                                                  double start_yaw, motion::vec3 start_reference) {
  const int J = int(profile.joints.size());
  const auto all =
      world_positions(features, J, start_yaw, start_reference);  // rows x (J + 1), reference first
  std::vector<motion::vec3> out;
  out.reserve(std::size_t(features.frames + 1) * J);
  for (int t = 0; t <= features.frames; ++t) {
    const int row = std::min(t, features.frames - 1);
    for (int j = 0; j < J; ++j) out.push_back(all[std::size_t(row) * (J + 1) + j + 1]);
  }
  return out;
}

}  // namespace strider::synth

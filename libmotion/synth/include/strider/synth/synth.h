#pragma once
// motion-synth's work (DESIGN §6): a new take with the style of a content clip (or of a named
// entry of the model's style bank) that follows a path (a clip's trajectory and contacts, or a
// path spec with contacts from the gait model).
//
// Seed method (Zhou et al.): H_c = regressor(path); start at H = H_c; minimise
//   alpha * sum (Gram(H) - G_s)^2 + beta * sum (H - H_c)^2          (Gram(H) = H H^T / frames)
// then the constraint pass of repair (hidden.h) with the path's trajectory and contacts.
// Holden's method: H_c = encoder(the path clip's whole motion), start from noise, same losses,
// more steps. Then decode, integrate from the path's start, and fit the output skeleton (IK).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "strider/motion/bvh.h"
#include "strider/synth/hidden.h"
#include "strider/synth/path.h"

namespace strider::synth {

struct SynthOptions {
  std::string method = "seed";  // or "holden"
  int style_iterations =
      -1;  // Adam steps of the style/content descent; -1: 50 (seed), 250 (holden)
  double style_learning_rate = 0.01;
  // Style and content weights. The seed's eq. 11-13 use alpha 0.01, beta 0.1 with Holden's Gram
  // summed over frames; with the Gram a mean over frames (clips of any length compare) the style
  // term is frames^2 smaller, and alpha 100 restores the balance (configs/README.md).
  double alpha = 100, beta = 0.1;
  bool style_through_decoder = true;  // Gram of encode(decode(H)) instead of Gram(H)
  // The style loss stays in the constraint pass with weight alpha * this share (0: left out).
  double constraint_style_share = 1e-4;
  OptimiseOptions constraints;  // the constraint pass
  std::uint64_t seed = 1;       // Holden's starting noise
};

// Defaults overridden by the keys of a JSON file (configs/synth.json): method,
// style_iterations, style_learning_rate, alpha, beta, style_through_decoder,
// constraint_style_share, seed, constraints {iterations, learning_rate, tolerance, weights}.
// Throws std::runtime_error naming the file for unknown keys or bad values.
SynthOptions load_synth_options(const std::string& path);
nlohmann::ordered_json to_json(const SynthOptions& options);

// The path to follow, in feature terms at the model's rate: per row the 7 trajectory channels
// (root vx, vz, turning, 4 contacts), the start yaw and reference point, and for Holden's
// method the full features of the path clip (empty for a path spec).
struct PathInput {
  std::string source;
  motion::Features trajectory;  // rows x model channels; only the 7 trajectory channels are used
  motion::Features motion;      // the path clip's features (Holden's content), or frames == 0
  double start_yaw = 0;
  motion::vec3 start_reference;
};
// From a BVH clip seen through `profile` (resampled to the model's rate).
PathInput path_from_clip(const Model& model, const motion::BvhDocument& clip,
                         const motion::SkeletonProfile& profile, const std::string& source);
// From a path spec; contacts from the model's gait model (throws if it has none).
PathInput path_from_spec(const Model& model, const PathSpec& spec, const std::string& source);

// The style target: the mean Gram matrix of the encoded content clip (seen through `profile`),
// or the style bank entry `name` (throws std::runtime_error listing the bank's names).
std::vector<float> style_of_clip(Model& model, const motion::BvhDocument& clip,
                                 const motion::SkeletonProfile& profile);
std::vector<float> style_of_name(const Model& model, const std::string& name);

struct SynthResult {
  motion::BvhDocument motion;     // on the output skeleton, at the model's rate
  nlohmann::ordered_json report;  // times (style, content, constraints, ...), losses, scores
};

// Synthesises a take that follows `path` in style `style`, on `skeleton` (seen through
// `skeleton_profile`; its own frames give the joints outside the profile, frame by frame, the
// last one held). The report's "scores": style_distance (relative Frobenius distance of the
// output's encoder Gram to the style target), path_error_m (mean distance of the decoded root
// path to the path's, both from the same start), written_path_error_m and written_speed_ratio
// (the written take's hips on the floor against the path: mean distance, and distance covered
// over the path's), and for a path clip path_clip_style_distance (the clip's own Gram distance
// to the target: the baseline).
SynthResult synthesize(Model& model, const PathInput& path, const std::vector<float>& style,
                       const motion::BvhDocument& skeleton,
                       const motion::SkeletonProfile& skeleton_profile,
                       const SynthOptions& options);

}  // namespace strider::synth

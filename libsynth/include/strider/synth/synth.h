#pragma once
// motion-synth's work (docs/design.md §6): a new take with the style of a content clip (or of a
// named entry of the model's style bank) that follows a path (a clip's trajectory and contacts, or
// a path spec with contacts from the gait model).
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

#include "strider/common/timing.h"
#include "strider/motion/bvh.h"
#include "strider/motion/path.h"
#include "strider/synth/hidden.h"

namespace strider::synth {

enum class SynthMethod {
  seed,    // Zhou et al.: regressor on the path, then the style descent
  holden,  // Holden et al.: the path clip's encoding as content, descent from noise
};

// "seed" or "holden", as in configs and reports.
inline const char* to_string(SynthMethod m) { return m == SynthMethod::holden ? "holden" : "seed"; }

struct SynthOptions {
  SynthMethod method = SynthMethod::seed;
  int style_iterations =
      -1;  // Adam steps of the style/content descent; -1: 50 (seed), 250 (holden)
  double style_learning_rate = 0.01;
  // Style and content weights. The seed's eq. 11-13 use alpha 0.01, beta 0.1 with Holden's Gram
  // summed over frames; with the Gram a mean over frames (clips of any length compare) the style
  // term is frames^2 smaller, and alpha 100 restores the balance; 200 since the manifold covers
  // swung limbs, whose wider hidden space needs more pull to reach a style
  // (docs/experiments/synthesis.md).
  double alpha = 200, beta = 0.1;
  bool style_through_decoder = true;  // Gram of encode(decode(H)) instead of Gram(H)
  // The style loss stays in the constraint pass with weight alpha * this share (0: left out).
  double constraint_style_share = 1e-4;
  OptimiseOptions constraints = [] {  // the constraint pass, contacts faded over 4 frames
    OptimiseOptions o;
    o.contact_fade_frames = 4;
    return o;
  }();
  std::uint64_t seed = 1;  // Holden's starting noise
  // Gaussian sigma (frames at the model's rate) of the decoded joint positions along time,
  // before IK. The decoder's output jitters from frame to frame (most of all in a swinging
  // foot, and where the constraint pass releases a planted one); mocap has no such jitter.
  double smoothing = 2.0;
  double foot_smoothing = 2.5;  // the same for the four contact joints
};

// The settings table of synthesis (settings.h; configs/synth.json is its defaults): method,
// style_iterations, style_learning_rate, alpha, beta, style_through_decoder,
// constraint_style_share, seed, smoothing, foot_smoothing and constraints {optimise_settings}.
const settings::Schema<SynthOptions>& synth_settings();

// The path to follow, in feature terms at the model's rate: per row the 7 trajectory channels
// (root vx, vz, turning, 4 contacts), the start yaw and reference point, and for Holden's
// method the full features of the path clip (empty for a path spec).
struct PathInput {
  std::string source;
  motion::Features trajectory;  // rows x model channels; only the 7 trajectory channels are used
  motion::Features motion;      // the path clip's features (Holden's content), or frames == 0
  double start_yaw = 0;
  motion::vec3 start_reference;
  // The body scale its lengths are in (SkeletonProfile::body_scale of the clip; 1 for a spec,
  // in metres): synthesize rescales the path to the output skeleton's, so the written take
  // follows it in the world's metres.
  double body_scale = 1;
};
// From a BVH clip seen through `profile` (resampled to the model's rate).
PathInput path_from_clip(const Model& model, const motion::BvhDocument& clip,
                         const motion::SkeletonProfile& profile, const std::string& source);
// From a path spec whose segments all give a speed (with_speed); contacts from the model's gait
// model (throws if it has none) with its cadence times `cadence_scale` (style_cadence_scale).
PathInput path_from_spec(const Model& model, const motion::PathSpec& spec,
                         const std::string& source, double cadence_scale = 1.0);

// The mean horizontal root speed (m/s) of the path's moving frames (those at or above the gait
// model's standing speed, 0.15 m/s without one); 0 for a path that never moves.
double path_speed(const Model& model, const PathInput& path);

// The content kind (walk, run, ...) of `style` whose typical speed (the gait model's) is nearest
// to `speed` m/s, by ratio; "walk" if the style has it and `speed` is 0; "" when the model holds
// no kinds for the style (a model written before style kinds).
std::string choose_content_kind(const Model& model, const std::string& style, double speed);
// The typical speed (m/s) of `style`'s `kind` in the gait model; 0 when it holds none.
double typical_speed(const Model& model, const std::string& style, const std::string& kind);
// One line of motion-synth --list-styles: the name, then (when the model knows them) its
// typical speed on a path spec without speeds and its kinds, e.g.
// "elderly  0.72 m/s  walk 0.72 m/s 0.81 Hz, run 1.96 m/s 1.20 Hz".
std::string style_line(const Model& model, const std::string& style);

// The style target: the mean Gram matrix of the encoded content clip (seen through `profile`),
// or the style bank entry `name` of content kind `kind` (the style's whole entry when `kind` is
// empty or the model predates kinds). Throws std::runtime_error listing the bank's names for
// an unknown style, and the style's kinds for an unknown kind.
std::vector<float> style_of_clip(Workspace& ws, const motion::BvhDocument& clip,
                                 const motion::SkeletonProfile& profile);
// The same from a clip's features already computed (path_from_clip's motion).
std::vector<float> style_of_motion(Workspace& ws, const motion::Features& features);
std::vector<float> style_of_name(const Model& model, const std::string& name,
                                 const std::string& kind = "");

// How well the output meets its goals.
struct SynthScores {
  double style_distance = 0;  // relative Frobenius distance of the output's encoder Gram to the
                              // style target
  // Mean distance of the decoded root path to the path's, both from the same start, before the
  // poses are put on the path's root motion (what the network alone would have walked).
  double decoded_path_error_m = 0;
  double written_path_error_m = 0;      // the written take's hips on the floor against the path:
  double written_path_error_max_m = 0;  // mean and largest distance (m)
  double written_speed_ratio = 1;       // distance covered over the path's
  std::optional<double> path_clip_style_distance;  // a path clip's own Gram distance (baseline)
  // The model's classifier on the written take (synthesize_files, when the model has one): the
  // style it reads, and its probability of the wanted style (the named one, or the style it
  // reads in the content clip).
  std::string classified_style, wanted_style;
  std::optional<double> wanted_style_probability;
};

struct SynthReport {
  SynthMethod method = SynthMethod::seed;
  std::string path;          // the path's source
  std::string style;         // the named style, or "" for a content clip
  std::string content_kind;  // the style bank entry's content kind, or ""
  double default_speed = 0;  // m/s given to the path spec's segments without one (0: none)
  int frames = 0;            // written frames
  double fps = 0;
  int segments = 0, style_iterations = 0, constraint_iterations = 0;
  double style_loss_before = 0, style_loss_after = 0;
  motion::ConstraintCosts constraints_before, constraints_after;
  SynthScores scores;
  double root_motion_replaced_max = 0;  // largest change of a root channel when placed
  double ik_mean_error_mm = 0, ik_max_error_mm = 0;
  StageTimes ms;  // content, style, constraints, decode, ik (and parse, write in the files call)
};
// The report as JSON (motion-synth --report).
nlohmann::ordered_json to_json(const SynthReport& report);

struct SynthResult {
  motion::BvhDocument motion;  // on the output skeleton, at the model's rate
  SynthReport report;
};

// Synthesises a take that follows `path` in style `style`, on `skeleton` (seen through
// `skeleton_profile`; its own frames give the joints outside the profile, frame by frame, the
// last one held), in five steps: content (H_c from the path), style (the descent), constrain
// (the constraint pass), place (decode, the path's own root motion, IK) and score.
SynthResult synthesize(Workspace& ws, const PathInput& path, const std::vector<float>& style,
                       const motion::BvhDocument& skeleton,
                       const motion::SkeletonProfile& skeleton_profile,
                       const SynthOptions& options);

// What motion-synth's command line names.
struct SynthFiles {
  std::string content;  // BVH whose style to keep, or empty with `style`
  std::string style;    // a style of the model's bank, or empty with `content`
  // With `style`: the content kind of its bank entry (walk, run, ...); empty: the kind whose
  // typical speed is nearest the path's (choose_content_kind).
  std::string content_kind;
  std::string path;      // a BVH clip or a path spec (a JSON file)
  std::string skeleton;  // BVH whose skeleton to write; empty: the content's, else the model's
  std::string output;    // BVH to write ("-" for stdout)
  double fps = 0;        // frame rate to write; 0: the model's
};

// Reads the files, synthesises and writes the output atomically. A path spec's segments without
// a speed walk at the typical speed of the named style's content kind (files.content_kind, else
// walk), or at the content clip's own mean speed; a content clip that does not travel (standing,
// in place) walks at the typical walking speed of the style the model's classifier reads in it.
// The path is a path spec when
// the file's name ends in .json or it is a JSON object (its first non-blank byte is '{'), else a
// BVH clip. The output
// skeleton is files.skeleton, else the content clip's, else the model's rest skeleton. Throws
// std::runtime_error naming the file that is missing or bad; std::invalid_argument when neither
// or both of content and style are given.
SynthResult synthesize_files(Workspace& ws, const SynthFiles& files, const SynthOptions& options,
                             const std::string& profiles_dir);

}  // namespace strider::synth

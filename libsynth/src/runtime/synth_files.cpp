// synthesize_files: the inputs of motion-synth read once (a content clip, a path clip or spec,
// a skeleton), the route and skeleton settled, the take synthesised, scored and written.
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <optional>
#include <stdexcept>

#include "strider/motion/edit.h"
#include "strider/synth/classify.h"
#include "strider/synth/synth.h"

namespace strider::synth {

namespace {
// Whether `path` holds a JSON object (a path spec) rather than a BVH clip: its first non-blank
// byte is '{', or its name ends in .json. Reads at most a few kilobytes. Standard input ("-")
// is a clip.
bool is_json_object_file(const std::string& path) {
  if (path == "-") return false;  // a clip piped in
  if (path.size() > 5 && path.compare(path.size() - 5, 5, ".json") == 0) return true;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  int c = 0;
  for (int n = 0; n < 4096 && (c = std::fgetc(f)) != EOF; ++n)
    if (!std::isspace(c)) break;
  std::fclose(f);
  return c == '{';
}
}  // namespace

namespace {

// An input BVH clip, read once; its profile and features are found on first need (in the order
// the pipeline asks for them, so that the first problem reported is the one met first).
struct Clip {
  std::string source;
  motion::BvhDocument doc;
  std::optional<motion::SkeletonProfile> profile;
  std::optional<PathInput> seen;     // path_from_clip: its features, trajectory and body scale
  std::optional<std::string> style;  // the style the model's classifier reads in it
};

Clip read_clip(const std::string& file) { return {file, motion::read_bvh_file(file), {}, {}, {}}; }

const motion::SkeletonProfile& profile_of(const Model& model, Clip& clip,
                                          const std::string& profiles_dir) {
  if (!clip.profile)
    clip.profile = profile_for_take(model, clip.doc, clip.source, "", profiles_dir);
  return *clip.profile;
}

const PathInput& seen_of(const Model& model, Clip& clip, const std::string& profiles_dir) {
  if (!clip.seen)
    clip.seen = path_from_clip(model, clip.doc, profile_of(model, clip, profiles_dir), clip.source);
  return *clip.seen;
}

// The style the model's classifier (which the caller checked it has) reads in `clip`.
const std::string& style_read_in(Workspace& ws, Clip& clip, const std::string& profiles_dir) {
  if (!clip.style)
    clip.style = classify_features(ws, seen_of(ws.model, clip, profiles_dir).motion).best_style;
  return *clip.style;
}

// The path to follow, with what it settles on the way: the pace given to a spec's segments that
// name none (0 when none needed one) and, for a named style, the content kind.
struct Route {
  PathInput path;
  double default_speed = 0;
  std::string kind;
};

Route resolve_route(Workspace& ws, const SynthFiles& files, std::optional<Clip>& content,
                    std::string kind, const std::string& profiles_dir) {
  const Model& model = ws.model;
  Route r;
  if (is_json_object_file(files.path)) {
    motion::PathSpec spec = motion::load_path_spec(files.path);
    if (motion::needs_speed(spec)) {
      // The style's own pace, or the content clip's.
      if (content) {
        const PathInput& seen = seen_of(model, *content, profiles_dir);
        r.default_speed = path_speed(model, seen);
        if (!(r.default_speed > 0) && model.classifier) {
          // A content take that does not travel (standing, stepping in place) walks at the
          // model's pace for the style it reads as.
          const std::string& style = style_read_in(ws, *content, profiles_dir);
          r.default_speed = typical_speed(model, style, choose_content_kind(model, style, 0));
        }
      } else {
        r.default_speed = typical_speed(
            model, files.style, kind.empty() ? choose_content_kind(model, files.style, 0) : kind);
      }
      if (!(r.default_speed > 0))
        throw std::runtime_error(
            files.path + ": a segment gives no speed and " +
            (content ? files.content + " does not move and the model holds no pace for its style"
                     : model.source + " holds no typical speed of style '" + files.style + "'") +
            "; give each line and arc a speed");
      spec = motion::with_speed(spec, r.default_speed);
    }
    if (!files.style.empty() && kind.empty()) {
      const auto t = [&] {
        try {
          return motion::trajectory_of(spec, model.fps);
        } catch (const std::runtime_error& e) {
          throw std::runtime_error(files.path + ": " + e.what());
        }
      }();
      kind = choose_content_kind(
          model, files.style,
          motion::moving_speed(t.speed, model.gait ? model.gait->standing_speed : 0));
    }
    const double scale = !files.style.empty() && model.gait
                             ? motion::style_cadence_scale(*model.gait, files.style, kind)
                             : 1.0;
    r.path = path_from_spec(model, spec, files.path, scale);
  } else {
    Clip clip = read_clip(files.path);
    r.path = seen_of(model, clip, profiles_dir);
    if (!files.style.empty() && kind.empty())
      kind = choose_content_kind(model, files.style, path_speed(model, r.path));
  }
  r.kind = kind;
  return r;
}

// The skeleton to write the take on: --skeleton's, else the content clip's, else the model's.
Clip choose_skeleton(const Model& model, const SynthFiles& files, std::optional<Clip>& content) {
  if (!files.skeleton.empty()) return read_clip(files.skeleton);
  if (content) return *content;
  if (!model.skeleton.empty())
    return {"the model's skeleton",
            motion::parse_bvh(model.skeleton, model.source + " (skeleton)"),
            {},
            {},
            {}};
  throw std::runtime_error(model.source + ": holds no skeleton; give --skeleton FILE.bvh");
}

}  // namespace

SynthResult synthesize_files(Workspace& ws, const SynthFiles& files, const SynthOptions& options,
                             const std::string& profiles_dir) {
  const Model& model = ws.model;
  if (files.content.empty() == files.style.empty())
    throw std::invalid_argument("give one of a content clip and a style name");
  Stopwatch watch;
  if (!files.content_kind.empty() && files.style.empty())
    throw std::invalid_argument("a content kind goes with a named style, not a content clip");
  std::optional<Clip> content;
  if (!files.content.empty()) content = read_clip(files.content);
  std::string kind = files.content_kind;
  if (!files.style.empty()) (void)style_of_name(model, files.style, kind);  // known, or say so
  const Route route = resolve_route(ws, files, content, kind, profiles_dir);
  kind = route.kind;
  const auto target = content ? style_of_motion(ws, seen_of(model, *content, profiles_dir).motion)
                              : style_of_name(model, files.style, kind);
  Clip skeleton = choose_skeleton(model, files, content);
  const double parse_ms = watch.lap_ms();
  const motion::SkeletonProfile skeleton_profile = profile_of(model, skeleton, profiles_dir);
  SynthResult result = synthesize(ws, route.path, target, skeleton.doc, skeleton_profile, options);
  if (model.classifier) {
    // The style score a reader can check: what the classifier reads in the written take.
    SynthScores& sc = result.report.scores;
    sc.wanted_style = files.style.empty() ? style_read_in(ws, *content, profiles_dir) : files.style;
    const TakeClass verdict = classify_features(
        ws, path_from_clip(model, result.motion, skeleton_profile, "the synthesised take").motion);
    sc.classified_style = verdict.best_style;
    const auto it = verdict.style.find(sc.wanted_style);
    sc.wanted_style_probability = it == verdict.style.end() ? 0.0 : it->second;
  }
  result.report.style = files.style;
  result.report.content_kind = files.style.empty() ? "" : kind;
  result.report.default_speed = route.default_speed;
  watch.lap_ms();
  if (files.fps > 0) result.motion = motion::resample(result.motion, files.fps);
  motion::write_bvh_file(result.motion, files.output);
  result.report.ms.add("parse", parse_ms);
  result.report.ms.add("write", watch.lap_ms());
  return result;
}

}  // namespace strider::synth

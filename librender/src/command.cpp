#include "strider/render/command.h"

#include <algorithm>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "strider/common/fileio.h"

namespace strider::render {

namespace {

FileKind output_kind(ImageFormat format) {
  switch (format) {
    case ImageFormat::png:
      return FileKind::png;
    case ImageFormat::svg:
      return FileKind::svg;
    case ImageFormat::gif:
      return FileKind::gif;
    case ImageFormat::webp:
      return FileKind::webp;
  }
  return FileKind::other;
}

// The checks across options that CLI11's excludes cannot state: they depend on the output's
// format and on which inputs were given.
void check_request(const RenderRequest& r) {
  if (!r.losses.empty() && !r.files.empty())
    throw UsageError("--loss reads CSV files; give no BVH FILE with it (see motion-render --help)");
  if (r.losses.empty() && r.files.empty())
    throw UsageError("FILE is required, or --loss CSV (see motion-render --help)");
  check_one_stdin(r.files);
  const bool animation = is_animation(format_for_path(r.output));
  if (animation && (r.times_given || !r.joint.empty() || !r.losses.empty()))
    throw UsageError("an animation (" + r.output +
                     ") plays BVH files: --times, --curves and --loss draw still pictures (.png "
                     "or .svg)");
  if (animation) return;
  // The parse checks refuse empty text and a thread count of 0, so these are "given".
  const std::pair<const char*, bool> animation_only[] = {
      {"--fps", !r.fps.empty()}, {"--seconds", !r.seconds.empty()}, {"--threads", r.threads > 0}};
  for (const auto& [name, given] : animation_only)
    if (given) throw UsageError(std::string(name) + " is for animations: write .gif or .webp");
}

std::vector<std::string> draw(const RenderRequest& r, const std::vector<Rgb>& palette) {
  if (!r.losses.empty()) {
    std::vector<LossCurve> curves;
    for (const auto& csv : r.losses) curves.push_back(read_loss_csv(csv));
    render_loss(curves, {palette, r.width, r.height, ""}, r.output);
    return {};
  }
  const auto takes = read_takes(r.files);
  if (!r.joint.empty()) {
    render_curves(takes, r.joint, {palette, r.width, r.height, r.profiles_dir}, r.output);
    return {};
  }
  if (is_animation(format_for_path(r.output))) {
    AnimationOptions options;
    options.fps = r.fps.empty() ? 0 : parse_fps(r.fps);
    if (!r.seconds.empty()) options.range = parse_seconds(r.seconds);
    options.view = parse_view(r.view);
    options.colors = palette;
    options.width = r.width;
    options.height = r.height;
    options.overlay = r.overlay;
    options.profiles_dir = r.profiles_dir;
    options.threads = r.threads;
    return render_animation(takes, options, r.output);
  }
  const FilmstripOptions options{r.times, parse_view(r.view), r.overlay,      palette,
                                 r.width, r.height,           r.profiles_dir, {}};
  return render_filmstrip(takes, options, r.output);
}

}  // namespace

void check_one_stdin(const std::vector<std::string>& files) {
  if (std::count(files.begin(), files.end(), "-") > 1)
    throw UsageError("'-' (stdin) can be given only once");
}

std::vector<Take> read_takes(const std::vector<std::string>& files) {
  std::vector<Take> takes;
  for (const auto& file : files)
    takes.push_back({file == "-" ? "<stdin>" : file.substr(file.find_last_of('/') + 1),
                     motion::read_bvh_file(file)});
  return takes;
}

std::vector<std::string> render_command(const RenderRequest& r) {
#if defined(__GLIBC__)
  // libwebp's animation encoder allocates and frees frame-sized buffers for every frame, which
  // glibc hands back to the kernel and faults in afresh each time: half the CPU time of a WebP
  // preview (8.7 s against 4.2 s for 10 s of three takes). Keep freed memory in the process.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
  check_request(r);
  auto inputs = r.files;
  inputs.insert(inputs.end(), r.losses.begin(), r.losses.end());
  check_output_path(r.output, inputs, output_kind(format_for_path(r.output)), r.force);
  std::vector<Rgb> palette;
  for (const auto& c : r.colours) palette.push_back(parse_color(c));
  try {
    return draw(r, palette);
  } catch (const OptionError& e) {
    throw UsageError(std::string(e.what()) + " (see motion-render --help)");
  }
}

}  // namespace strider::render

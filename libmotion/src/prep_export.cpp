// What motion-prep writes besides the clip set: its statistics table and its windows as BVH.
#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "strider/common/fileio.h"
#include "strider/motion/augment.h"
#include "strider/motion/edit.h"
#include "strider/motion/prep.h"

namespace strider::motion {

std::string clip_statistics(const ClipSet& clips) {
  std::string out;
  char line[256];
  std::set<std::string> takes;
  for (const auto& l : clips.labels) takes.insert(l.file);
  double real = 0;
  for (const auto& w : clips.windows)
    for (float m : w.mask) real += m;
  const double total = double(clips.windows.size()) * clips.window;
  std::snprintf(line, sizeof line,
                "%zu takes, %zu windows of %d frames at %g fps, %.1f %% padding, profile %s\n",
                takes.size(), clips.windows.size(), clips.window, clips.fps,
                total > 0 ? 100 * (1 - real / total) : 0.0, clips.profile.c_str());
  out += line;
  out += "channel      mean        std\n";
  for (int c = 0; c < clips.channels; ++c) {
    std::snprintf(line, sizeof line, "%7d %10.5f %10.5f\n", c, clips.stats.mean[std::size_t(c)],
                  clips.stats.std[std::size_t(c)]);
    out += line;
  }
  // Contact shares per content label (real frames of unmirrored windows).
  const int first_contact = clips.channels - FeatureLayout::kContactChannels;
  std::map<std::string, std::array<double, 5>> share;  // 4 contact sums + frame count
  for (std::size_t i = 0; i < clips.windows.size(); ++i) {
    if (clips.labels[i].mirrored) continue;
    auto& s = share[clips.labels[i].content.empty() ? "(unlabelled)" : clips.labels[i].content];
    const Window& w = clips.windows[i];
    for (int t = 0; t < w.frames; ++t) {
      if (w.mask[std::size_t(t)] == 0) continue;
      for (int k = 0; k < 4; ++k)
        s[std::size_t(k)] += w.values[std::size_t(first_contact + k) * w.frames + t];
      s[4] += 1;
    }
  }
  out += "contact share   L ankle  L toe  R ankle  R toe\n";
  for (const auto& [content, s] : share) {
    std::snprintf(line, sizeof line, "%-15s %7.2f %6.2f %8.2f %6.2f\n", content.c_str(),
                  s[0] / s[4], s[1] / s[4], s[2] / s[4], s[3] / s[4]);
    out += line;
  }
  return out;
}

int export_window_bvh(const ClipSet& clips, const std::string& dir) {
  namespace fs = std::filesystem;
  auto name_of = [&](const ClipLabel& l) {
    return (fs::path(dir) / (fs::path(l.file).stem().string() + "_" + std::to_string(l.start) +
                             (l.proportions > 0 ? "_p" + std::to_string(l.proportions) : "") +
                             (l.mirrored ? "_mirrored" : "") + ".bvh"))
        .string();
  };
  // No window may land on one of the takes it comes from (DIR holding the takes, a take named
  // like a window): checked for all windows before the first is written.
  std::set<std::pair<dev_t, ino_t>> takes;
  for (const auto& l : clips.labels) {
    struct stat st {};
    if (::stat(l.file.c_str(), &st) == 0) takes.insert({st.st_dev, st.st_ino});
  }
  for (const auto& l : clips.labels) {
    struct stat st {};
    const std::string target = name_of(l);
    if (::stat(target.c_str(), &st) == 0 && takes.count({st.st_dev, st.st_ino}))
      throw UsageError(target +
                       ": is also an input of this run; writing it would destroy the "
                       "input: choose another --export-bvh directory");
  }
  create_output_directory(dir);
  const SkeletonProfile own = profile_from_json(clips.profile_definition, "the clip set's profile");
  PrepConfig config;
  prep_settings().read(config, nlohmann::json::parse(clips.config.dump()),
                       "the clip set's prep config");
  // The resampled take and its varied copies (by copy number); windows of a take are adjacent.
  std::string cached;
  BvhDocument raw;
  std::map<int, BvhDocument> copies;
  int written = 0;
  for (std::size_t i = 0; i < clips.labels.size(); ++i) {
    const ClipLabel& l = clips.labels[i];
    if (cached != l.file || copies.empty()) {
      copies.clear();
      raw = read_bvh_file(l.file);
      copies.emplace(0, copy_source(raw, config, clips.windows[i].source, 0));
      cached = l.file;
    }
    if (copies.count(l.proportions) == 0) {  // the varied copy the window was made from
      SkeletonChoice choice;
      choice.preferred = &own;
      const SkeletonProfile profile = profile_for_doc(copies.at(0), l.file, choice);
      const int take = clips.windows[i].source;
      const BvhDocument played = copy_source(raw, config, take, l.proportions);
      copies.emplace(l.proportions,
                     varied_take(played, profile, map_profile(profile, played, l.file), config,
                                 take, l.proportions));
    }
    const BvhDocument& doc = copies.at(l.proportions);
    int real = 0;
    for (float m : clips.windows[i].mask) real += m > 0;
    const int end = std::min(doc.frame_count, l.start + real);
    BvhDocument part = trim(doc, l.start, end);
    if (l.mirrored) part = mirror(part);
    write_bvh_file(part, name_of(l));
    ++written;
  }
  return written;
}

}  // namespace strider::motion

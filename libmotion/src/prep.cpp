#include "strider/motion/prep.h"

#include <omp.h>

#include <algorithm>
#include <filesystem>
#include <iterator>
#include <regex>
#include <stdexcept>

#include "strider/common/text.h"
#include "strider/motion/augment.h"
#include "strider/motion/edit.h"

namespace strider::motion {

namespace {
// The label regex in libstdc++'s polynomial mode (a breadth-first matcher): matching time grows
// with the name's length times the pattern's size, never exponentially, so nested repeats such
// as "(a+)+$" cannot hang on a long file name. The price: no back-references.
#ifndef __GLIBCXX__
#error "label regexes need libstdc++'s std::regex_constants::__polynomial"
#endif
std::regex compile_label_regex(const std::string& pattern, const std::string& where) {
  try {
    return std::regex(pattern, std::regex::ECMAScript | std::regex_constants::__polynomial);
  } catch (const std::regex_error& e) {
    if (e.code() == std::regex_constants::error_complexity)
      throw settings::SettingsError(where +
                                    ": label_regex: back-references (\\1 ...) are not "
                                    "supported: the matcher must stay linear in the name");
    throw settings::SettingsError(where + ": label_regex: " + e.what());
  }
}

// Throws SettingsError naming `where` unless `regex` compiles and has the groups named.
void check_label_rule(const std::string& regex, int content_group, int style_group,
                      const std::string& where) {
  const std::size_t groups = compile_label_regex(regex, where).mark_count();
  if (std::size_t(content_group) > groups || std::size_t(style_group) > groups)
    throw settings::SettingsError(
        where + ": content_group and style_group must be groups of label_regex (it has " +
        std::to_string(groups) + ")");
}

const settings::Schema<LabelRule>& label_rule_settings() {
  static const auto schema = [] {
    settings::Schema<LabelRule> s("a label rule");
    s.text("label_regex", &LabelRule::label_regex, "Regex on the file name")
        .integer("content_group", &LabelRule::content_group, 0, 99,
                 "Group with the content (0: none)")
        .integer("style_group", &LabelRule::style_group, 0, 99, "Group with the style (0: none)")
        .rule([](const LabelRule& r, const std::string& where) {
          check_label_rule(r.label_regex, r.content_group, r.style_group, where);
        });
    return s;
  }();
  return schema;
}

}  // namespace

const settings::Schema<PrepConfig>& prep_settings() {
  static const auto schema = [] {
    settings::Schema<PrepConfig> s("the prep config");
    s.number("fps", &PrepConfig::fps, 1, 1000, "Frame rate the takes are resampled to")
        .integer("window", &PrepConfig::window, 2, 100000, "Frames per window (even)")
        .integer("stride", &PrepConfig::stride, 1, 100000, "Frames between window starts")
        .flag("mirror", &PrepConfig::mirror, "Also add every window mirrored left to right")
        .integer("proportion_copies", &PrepConfig::proportion_copies, 0, 16,
                 "Also add this many copies of every take with its bone lengths varied")
        .number("proportion_jitter", &PrepConfig::proportion_jitter, 0, 1,
                "Spread of the varied bone lengths (0.12: each bone x 1/1.12 to 1.12)")
        .number("placement_jitter_deg", &PrepConfig::placement_jitter_deg, 0, 30,
                "Varied copies also turn the place of every torso point, hip socket, shoulder "
                "and toe on its parent by up to this angle (degrees; 0: as they are)")
        .number("hips_shift_m", &PrepConfig::hips_shift_m, 0, 0.3,
                "Varied copies also move the hips joint along the pelvis, towards the spine or "
                "away, by up to this (m, canonical body; 0: as it is)")
        .number("shoulder_jitter", &PrepConfig::shoulder_jitter, 0, 3,
                "Varied copies also scale the bones from the chest to the clavicle and from the "
                "clavicle to the shoulder by up to 1 + this, or its inverse (0: as "
                "proportion_jitter makes them)")
        .number("arm_swing_deg", &PrepConfig::arm_swing_deg, 0, 90,
                "Varied copies also swing their upper arms on slow seeded courses, by up to "
                "this angle per rotation channel (degrees; 0: as they are)")
        .number("leg_swing_deg", &PrepConfig::leg_swing_deg, 0, 90,
                "Varied copies also swing their upper legs on slow seeded courses, by up to "
                "this angle per rotation channel (degrees; 0: as they are)")
        .number("joint_swing_deg", &PrepConfig::joint_swing_deg, 0, 90,
                "Varied copies also swing their clavicles, elbows, knees and ankles on slow "
                "seeded courses, by up to this angle per rotation channel (degrees; 0: as they "
                "are)")
        .number("torso_swing_deg", &PrepConfig::torso_swing_deg, 0, 90,
                "Varied copies also swing their spine, chest and neck on slow seeded courses, by "
                "up to this angle per rotation channel (degrees; 0: as they are)")
        .number("swing_shortest_period_s", &PrepConfig::swing_shortest_period_s,
                kShortestSwingPeriodS, kLongestSwingPeriodS,
                "The swings' periods are drawn from this to 4 s (s; 1: slow courses only, "
                "shorter ones also swing a limb out and back as a punch or a kick does)")
        .number("speed_jitter", &PrepConfig::speed_jitter, 0, 1,
                "Varied copies also play their take faster or slower, by up to 1 + this or its "
                "inverse (0: at the take's own speed)")
        .number("canonical_leg_length_m", &PrepConfig::canonical_leg_length_m, 0, 10,
                "Every body is scaled so its legs (hip to ankle) have this length (m; 0: as "
                "they are)")
        .number(
            "reference_sigma_frames", [](auto& c) -> auto& { return c.features.reference_sigma; },
            0, 1000, "Gaussian smoothing (frames) of the reference point")
        .number(
            "facing_sigma_frames", [](auto& c) -> auto& { return c.features.facing_sigma; }, 0,
            1000, "Gaussian smoothing (frames) of the facing direction")
        .number(
            "contact_speed_m_s", [](auto& c) -> auto& { return c.features.contact_speed; }, 0, 100,
            "A foot joint slower than this (m/s) ...")
        .number(
            "contact_height_ankle_m",
            [](auto& c) -> auto& { return c.features.contact_height_ankle; }, 0, 10,
            "... and an ankle lower than this (m) is planted")
        .number(
            "contact_height_toe_m", [](auto& c) -> auto& { return c.features.contact_height_toe; },
            0, 10, "... and a toe lower than this (m)")
        .text("label_regex", &PrepConfig::label_regex,
              "Regex on the file name whose groups give the content and style labels")
        .integer("content_group", &PrepConfig::content_group, 0, 99,
                 "Group of label_regex with the content (0: none)")
        .integer("style_group", &PrepConfig::style_group, 0, 99,
                 "Group of label_regex with the style (0: none)")
        .list("more_labels", &PrepConfig::more_labels, label_rule_settings(),
              "Further {label_regex, content_group, style_group} rules, tried in order when "
              "label_regex does not match")
        .rule([](const PrepConfig& c, const std::string& where) {
          if (c.window % 2 != 0)
            throw settings::SettingsError(where + ": window must be even, got " +
                                          std::to_string(c.window));
          check_label_rule(c.label_regex, c.content_group, c.style_group, where);
        });
    return s;
  }();
  return schema;
}

std::vector<std::string> collect_bvh_files(const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  for (const auto& in : inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      std::vector<std::string> found;
      for (const auto& e : fs::recursive_directory_iterator(in))
        if (e.is_regular_file() && e.path().extension() == ".bvh")
          found.push_back(e.path().string());
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::exists(in, ec)) {
      files.push_back(in);
    } else {
      throw std::runtime_error(in + ": no such file or directory");
    }
  }
  return files;
}

namespace {

struct TakeResult {
  SkeletonProfile profile;
  std::vector<Window> windows;
  std::vector<ClipLabel> labels;
  std::string error;
};

struct CompiledRule {
  std::regex regex;
  int content_group = 0, style_group = 0;
};

// The label of a take's file name: the first rule that matches.
void label_take(const std::string& file, const std::vector<CompiledRule>& rules, ClipLabel& label) {
  std::smatch m;
  const std::string name = std::filesystem::path(file).filename().string();
  for (const auto& rule : rules) {
    if (!std::regex_match(name, m, rule.regex)) continue;
    // Lowercased: one style named in two sets' cases (m21's OLD, Xia's old) is one style.
    if (rule.content_group > 0)
      label.content = ascii_lowercase(m[std::size_t(rule.content_group)].str());
    if (rule.style_group > 0) label.style = ascii_lowercase(m[std::size_t(rule.style_group)].str());
    break;
  }
}

TakeResult prepare_take(const std::string& file, int index, const SkeletonChoice& choice,
                        const PrepConfig& config, const std::vector<CompiledRule>& rules) {
  TakeResult r;
  try {
    const BvhDocument raw = read_bvh_file(file);
    const BvhDocument doc = copy_source(raw, config, index, 0);
    if (doc.frame_count < 2) throw std::runtime_error(file + ": needs at least two frames");
    r.profile = profile_for_doc(doc, file, choice);
    const auto pairs = profile_mirror_pairs(r.profile);
    const auto joint_map = map_profile(r.profile, doc, file);
    ClipLabel label;
    label.file = file;
    label_take(file, rules, label);
    // Copy 0 is the take itself; copies 1.. have their bone lengths varied, and their own body
    // scale (the varied legs are scaled back to the canonical length).
    for (int copy = 0; copy <= config.proportion_copies; ++copy) {
      SkeletonProfile profile = r.profile;
      BvhDocument varied;
      if (copy > 0) {
        if (config.speed_jitter > 0) {
          const BvhDocument played = copy_source(raw, config, index, copy);
          if (played.frame_count < 2) continue;  // too short at this speed for features
          varied = varied_take(played, r.profile, joint_map, config, index, copy);
        } else {
          varied = varied_take(doc, r.profile, joint_map, config, index, copy);
        }
        // The take's own mapping, not one detected anew: a varied copy may no longer read as
        // upright, or place the torso's points on other joints, and the windows of one take
        // must all be measured on the same joints.
        profile.body_scale =
            body_scale_of(varied, profile, joint_map, choice.canonical_leg_length_m);
      }
      Features f = compute_features(copy > 0 ? varied : doc, profile, joint_map, config.features);
      label.proportions = copy;
      for (int pass = 0; pass < (config.mirror ? 2 : 1); ++pass) {
        if (pass == 1) mirror_features(f, pairs);
        for (auto& w : make_windows(f, index, config.window, config.stride)) {
          label.start = w.start;
          label.mirrored = pass == 1;
          r.labels.push_back(label);
          r.windows.push_back(std::move(w));
        }
      }
    }
  } catch (const std::exception& e) {
    r.error = about_file(file, e.what());
  }
  return r;
}

}  // namespace

namespace {

// Takes [first, last) of `files`, with their per-take moments; statistics from those moments.
// The profile and rest skeleton kept are those of files[0], whatever the range, so that shards
// merge into what one run gives.
ClipSet prepare_range(const std::vector<std::string>& files, std::size_t first, std::size_t last,
                      const SkeletonChoice& given, const PrepConfig& config,
                      const std::function<void(int, int)>& progress) {
  if (files.empty()) throw std::runtime_error("no BVH files to prepare");
  std::vector<CompiledRule> labels = {{compile_label_regex(config.label_regex, "the prep config"),
                                       config.content_group, config.style_group}};
  for (const auto& r : config.more_labels)
    labels.push_back(
        {compile_label_regex(r.label_regex, "the prep config"), r.content_group, r.style_group});
  // A label_regex of the config's own that names none of the run's files (all of them, whatever
  // the shard) is a mistake in the config, not a set without labels.
  if (config.label_regex != PrepConfig{}.label_regex &&
      std::none_of(files.begin(), files.end(), [&](const std::string& f) {
        return std::regex_match(std::filesystem::path(f).filename().string(), labels[0].regex);
      }))
    throw settings::SettingsError("the prep config: label_regex '" + config.label_regex +
                                  "' matches none of the " + std::to_string(files.size()) +
                                  " file names (" +
                                  std::filesystem::path(files[0]).filename().string() + ", ...)");
  SkeletonChoice choice = given;
  choice.canonical_leg_length_m = config.canonical_leg_length_m;
  const int n = int(last - first);
  std::vector<TakeResult> results(static_cast<std::size_t>(n));
  std::vector<Moments> moments(static_cast<std::size_t>(n));
  int done = 0;
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < n; ++i) {
    const std::size_t take = first + std::size_t(i);
    auto& r = results[std::size_t(i)];
    r = prepare_take(files[take], int(take), choice, config, labels);
    if (r.error.empty()) moments[std::size_t(i)] = window_moments(r.windows, 0, r.windows.size());
#pragma omp atomic
    ++done;
    if (progress && omp_get_thread_num() == 0) {
      int now;
#pragma omp atomic read
      now = done;
      progress(now, n);
    }
  }
  if (progress) progress(n, n);
  for (const auto& r : results)
    if (!r.error.empty()) throw std::runtime_error(r.error);
  const SkeletonProfile profile =
      first == 0 ? results[0].profile
                 : profile_for_doc(resample(read_bvh_file(files[0]), config.fps), files[0], choice);
  for (std::size_t i = 0; i < results.size(); ++i)
    if (results[i].profile.channels() != profile.channels())
      throw std::runtime_error(files[first + i] + ": profile '" + results[i].profile.name +
                               "' gives " + std::to_string(results[i].profile.channels()) +
                               " channels, " + files[0] + " " + std::to_string(profile.channels()));
  ClipSet clips;
  clips.profile = profile.name;
  clips.profile_definition = profile_to_json(profile);
  BvhDocument rest = trim(read_bvh_file(files[0]), 0, 1);
  rest.frame_time = 1 / config.fps;
  clips.skeleton = write_bvh(rest);
  clips.fps = config.fps;
  clips.window = config.window;
  clips.stride = config.stride;
  clips.channels = profile.channels();
  clips.config = prep_settings().to_json(config);
  for (auto& r : results) {
    for (std::size_t k = 0; k < r.windows.size(); ++k) {
      clips.windows.push_back(std::move(r.windows[k]));
      clips.labels.push_back(std::move(r.labels[k]));
    }
  }
  // Take by take, so that shards merge into exactly these statistics (merge_shards).
  clips.take_moments = std::move(moments);
  clips.stats = normalisation_of(clips.take_moments);
  return clips;
}

}  // namespace

ClipSet prepare_clips(const std::vector<std::string>& files, const SkeletonChoice& choice,
                      const PrepConfig& config, const std::function<void(int, int)>& progress) {
  return prepare_range(files, 0, files.size(), choice, config, progress);
}

ShardSpec parse_shard(const std::string& text) {
  ShardSpec s;
  const auto slash = text.find('/');
  auto whole = [](const std::string& t, int& out) {
    if (t.empty() || t.size() > 6 || t.find_first_not_of("0123456789") != std::string::npos)
      return false;
    out = std::stoi(t);
    return true;
  };
  if (slash == std::string::npos || !whole(text.substr(0, slash), s.index) ||
      !whole(text.substr(slash + 1), s.count) || s.count < 1 || s.count > 100000 ||
      s.index >= s.count)
    throw std::invalid_argument("'" + text + "' is not a shard K/N with 0 <= K < N <= 100000");
  return s;
}

ClipSet prepare_shard(const std::vector<std::string>& files, const SkeletonChoice& choice,
                      const PrepConfig& config, ShardSpec shard,
                      const std::function<void(int, int)>& progress) {
  const std::size_t n = files.size(), k = std::size_t(shard.index), N = std::size_t(shard.count);
  const std::size_t first = k * n / N, last = (k + 1) * n / N;
  if (first == last)
    throw std::runtime_error("shard " + std::to_string(shard.index) + "/" +
                             std::to_string(shard.count) + " has no takes: there are only " +
                             std::to_string(n) + " takes for " + std::to_string(shard.count) +
                             " shards");
  ClipSet clips = prepare_range(files, first, last, choice, config, progress);
  clips.shard = {shard.index, shard.count, int(first), int(n)};
  return clips;
}

ClipSet merge_shards(std::vector<ClipSet> shards, const std::vector<std::string>& names) {
  if (shards.empty()) throw std::runtime_error("no shards to merge");
  std::vector<std::size_t> order(shards.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (shards[i].shard.count == 0)
      throw std::runtime_error(names.at(i) +
                               ": is a whole clip set, not a shard (motion-prep --shard K/N)");
    order[i] = i;
  }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return shards[a].shard.index < shards[b].shard.index;
  });
  const ClipSet& head = shards[order[0]];
  const int count = head.shard.count, takes = head.shard.takes;
  if (int(shards.size()) != count || head.shard.index != 0) {
    std::string have;
    for (std::size_t i : order) {
      have += ' ';
      have += std::to_string(shards[i].shard.index);
    }
    throw std::runtime_error("the shards given are" + have + " of " + std::to_string(count) +
                             ": each of 0 to " + std::to_string(count - 1) +
                             " is needed exactly once");
  }
  ClipSet all;
  int next_take = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    ClipSet& s = shards[order[k]];
    const std::string& name = names.at(order[k]);
    if (s.shard.index != int(k))
      throw std::runtime_error(name + ": shard " + std::to_string(s.shard.index) +
                               " is given twice");
    const auto differs = [&](const char* what) {
      return std::runtime_error(name + ": shard " + std::to_string(s.shard.index) +
                                " is not of the same preparation as " + names.at(order[0]) + " (" +
                                what + " differs)");
    };
    if (s.shard.count != count || s.shard.takes != takes) throw differs("the shard count");
    if (s.config != head.config) throw differs("the prep config");
    if (s.profile != head.profile || s.profile_definition != head.profile_definition)
      throw differs("the skeleton profile");
    if (s.skeleton != head.skeleton) throw differs("the first take's skeleton");
    if (s.fps != head.fps || s.window != head.window || s.stride != head.stride ||
        s.channels != head.channels)
      throw differs("the frame rate, window or channels");
    if (s.shard.first_take != next_take) throw differs("the list of takes");
    next_take += int(s.take_moments.size());
    if (k == 0) {
      all.profile = s.profile;
      all.profile_definition = s.profile_definition;
      all.skeleton = s.skeleton;
      all.fps = s.fps;
      all.window = s.window;
      all.stride = s.stride;
      all.channels = s.channels;
      all.config = s.config;
    }
    std::move(s.windows.begin(), s.windows.end(), std::back_inserter(all.windows));
    std::move(s.labels.begin(), s.labels.end(), std::back_inserter(all.labels));
    std::move(s.take_moments.begin(), s.take_moments.end(), std::back_inserter(all.take_moments));
  }
  if (next_take != takes)
    throw std::runtime_error(names.at(order.back()) + ": the shards hold " +
                             std::to_string(next_take) + " takes, not the " +
                             std::to_string(takes) + " their headers name");
  all.stats = normalisation_of(all.take_moments);
  return all;
}

}  // namespace strider::motion

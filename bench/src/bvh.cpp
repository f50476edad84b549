#include "strider/bench/bvh.h"

#include "strider/common/timing.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "strider/common/fileio.h"
#include "strider/motion/bvh.h"
#include "strider/motion/humanoid.h"
#include "strider/motion/kinematics.h"
#include "text.h"

namespace strider::bench {

using namespace strider::motion;

namespace {

// The median seconds of `repeats` runs.
template <class F>
double median_seconds(int repeats, F&& run) {
  return median_ms(repeats, run) / 1000;
}

// Converts every number in the bytes with std::from_chars and nothing else: words are skipped.
double from_chars_sum(const std::string& text) {
  const char* p = text.data();
  const char* end = p + text.size();
  double sum = 0;
  while (p < end) {
    while (p < end && (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r')) ++p;
    if (p >= end) break;
    double v;
    auto [ptr, ec] = std::from_chars(p, end, v);
    if (ec == std::errc()) {
      sum += v;
      p = ptr;
    } else {
      while (p < end && !(*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r')) ++p;
    }
  }
  return sum;
}

struct Corpus {
  std::vector<std::string> names, texts;
  std::size_t bytes = 0;
};

CorpusBench bench_corpus(const Corpus& corpus, int repeats) {
  volatile double sink = 0;
  std::vector<BvhDocument> docs(corpus.texts.size());
  const double parse_s = median_seconds(repeats, [&] {
    for (std::size_t i = 0; i < corpus.texts.size(); ++i)
      docs[i] = parse_bvh(corpus.texts[i], corpus.names[i]);
  });
  const double base_s = median_seconds(repeats, [&] {
    double s = 0;
    for (const auto& t : corpus.texts) s += from_chars_sum(t);
    sink = s;
  });
  long long joint_frames = 0;
  std::size_t max_nodes = 0;
  for (const auto& d : docs) {
    joint_frames += static_cast<long long>(d.joint_count()) * d.frame_count;
    max_nodes = std::max(max_nodes, d.joints.size());
  }
  std::vector<quat> rot(max_nodes);
  std::vector<vec3> pos(max_nodes);
  const double fk_s = median_seconds(repeats, [&] {
    double s = 0;
    for (const auto& d : docs)
      for (int f = 0; f < d.frame_count; ++f) {
        forward_kinematics_frame(d, f, rot.data(), pos.data());
        s += pos[d.joints.size() - 1].y;
      }
    sink = s;
  });
  // The humanoid mapping of each file (detect_humanoid) against parsing the same file.
  std::size_t mapped = 0;
  const double map_s = median_seconds(repeats, [&] {
    mapped = 0;
    for (std::size_t i = 0; i < docs.size(); ++i)
      mapped += !detect_humanoid(docs[i], corpus.names[i]).bones[0].empty();
  });
  (void)sink;
  const double mb = static_cast<double>(corpus.bytes) / 1e6;
  const double per_file = 1e6 / static_cast<double>(std::max<std::size_t>(docs.size(), 1));
  CorpusBench b;
  b.files = corpus.texts.size();
  b.megabytes = mb;
  b.parse_mb_s = mb / parse_s;
  b.from_chars_baseline_mb_s = mb / base_s;
  b.parse_to_baseline = base_s / parse_s;
  b.fk_joint_frames = joint_frames;
  b.fk_joint_frames_per_s = static_cast<double>(joint_frames) / fk_s;
  b.humanoid_mapped_files = mapped;
  b.humanoid_us_per_file = map_s * per_file;
  b.parse_us_per_file = parse_s * per_file;
  b.humanoid_to_parse = map_s / parse_s;
  return b;
}

nlohmann::ordered_json to_json(const CorpusBench& c) {
  return {{"files", c.files},
          {"megabytes", c.megabytes},
          {"parse_mb_s", c.parse_mb_s},
          {"from_chars_baseline_mb_s", c.from_chars_baseline_mb_s},
          {"parse_to_baseline", c.parse_to_baseline},
          {"fk_joint_frames", c.fk_joint_frames},
          {"fk_joint_frames_per_s", c.fk_joint_frames_per_s},
          {"humanoid_mapped_files", c.humanoid_mapped_files},
          {"humanoid_us_per_file", c.humanoid_us_per_file},
          {"parse_us_per_file", c.parse_us_per_file},
          {"humanoid_to_parse", c.humanoid_to_parse}};
}

std::string to_text(const char* name, const CorpusBench& c) {
  return printf_text(
      "%-18s %4d files %7.1f MB  parse %7.1f MB/s  from_chars baseline %7.1f MB/s  ratio %.2f  FK "
      "%.1f M joint-frames/s  humanoid mapping %.0f us/file (parse %.0f)\n",
      name, int(c.files), c.megabytes, c.parse_mb_s, c.from_chars_baseline_mb_s,
      c.parse_to_baseline, c.fk_joint_frames_per_s / 1e6, c.humanoid_us_per_file,
      c.parse_us_per_file);
}

Corpus load(const std::vector<std::filesystem::path>& files) {
  Corpus c;
  for (const auto& f : files) {
    c.names.push_back(f.string());
    c.texts.push_back(read_text_file(f.string()));
    c.bytes += c.texts.back().size();
  }
  return c;
}

}  // namespace

BvhBench bench_bvh(const BvhBenchOptions& options) {
  namespace fs = std::filesystem;
  const fs::path root(options.data_dir);
  const fs::path bandai = root / "bandai-locomotion", cmu = root / "golden" / "cmu_131_01.bvh";
  if (!fs::is_directory(bandai) || !fs::is_regular_file(cmu))
    throw std::runtime_error(options.data_dir +
                             ": expected bandai-locomotion/ and golden/cmu_131_01.bvh "
                             "(set STRIDER_DATA or --data)");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(bandai))
    if (e.path().extension() == ".bvh") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  BvhBench b;
  b.repeats = options.repeats;
  b.bandai_locomotion = bench_corpus(load(files), options.repeats);
  b.cmu_131_01 = bench_corpus(load({cmu}), std::max(options.repeats, 20));
  return b;
}

nlohmann::ordered_json to_json(const BvhBench& b) {
  return {{"benchmark", "bvh"},
          {"threads", 1},
          {"repeats", b.repeats},
          {"bandai_locomotion", to_json(b.bandai_locomotion)},
          {"cmu_131_01", to_json(b.cmu_131_01)}};
}

std::string to_text(const BvhBench& b) {
  return to_text("bandai_locomotion", b.bandai_locomotion) + to_text("cmu_131_01", b.cmu_131_01);
}

}  // namespace strider::bench

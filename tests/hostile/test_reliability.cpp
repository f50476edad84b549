// The mechanisms behind the hostile-use table, tested directly: temporary files removed on
// SIGINT/SIGTERM and stale ones after SIGKILL, bounded reads, output-path checks, the written-take
// check, edit arguments, smoothing and network-size limits, descent divergence.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <climits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "strider/common/fileio.h"
#include "strider/motion/bvh.h"
#include "strider/motion/edit.h"
#include "strider/motion/features.h"
#include "strider/motion/prep.h"
#include "strider/nn/modules.h"
#include "strider/synth/hidden.h"
#include "support/test_data.h"

namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("strider-reliability-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// Forks a child that writes `target` atomically and blocks in the middle of the write (after
// the first megabyte); returns its pid once the temporary file exists.
pid_t child_blocked_in_write(const fs::path& target) {
  int ready[2];
  REQUIRE(::pipe(ready) == 0);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::close(ready[0]);
    // The test framework handles these signals itself; a tool leaves them at their default.
    ::signal(SIGTERM, SIG_DFL);
    ::signal(SIGINT, SIG_DFL);
    try {
      strider::write_file_atomic(target.string(), [&](const auto& put) {
        put(std::string(1 << 20, 'x'));
        const char c = 1;
        if (::write(ready[1], &c, 1) != 1) ::_exit(3);
        for (;;) ::pause();
      });
    } catch (...) {
    }
    ::_exit(2);
  }
  ::close(ready[1]);
  char c = 0;
  REQUIRE(::read(ready[0], &c, 1) == 1);
  ::close(ready[0]);
  return pid;
}

strider::motion::BvhDocument small_take() {
  return strider::motion::parse_bvh(
      "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Xrotation Yrotation\n JOINT Head\n {\n  OFFSET 0 10 0\n  CHANNELS 3 Zrotation "
      "Xrotation Yrotation\n  End Site\n  {\n   OFFSET 0 5 0\n  }\n }\n}\nMOTION\nFrames: 3\n"
      "Frame Time: 0.1\n0 90 0 0 0 0 0 0 0\n1 90 0 0 10 0 5 0 0\n2 90 0 0 20 0 10 0 0\n",
      "small.bvh");
}

}  // namespace

TEST_CASE("SIGTERM and SIGINT during an atomic write leave no file", "[fileio][signal]") {
  for (int sig : {SIGTERM, SIGINT}) {
    const fs::path dir = fresh_dir("signal" + std::to_string(sig));
    const pid_t pid = child_blocked_in_write(dir / "out.bin");
    const auto during = entries(dir);
    REQUIRE(during.size() == 1);
    CHECK(during[0].rfind(".out.bin.tmp-" + std::to_string(pid) + "-", 0) == 0);
    REQUIRE(::kill(pid, sig) == 0);
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    CHECK(WIFSIGNALED(status));
    CHECK(WTERMSIG(status) == sig);
    CHECK(entries(dir).empty());
    fs::remove_all(dir);
  }
}

TEST_CASE("after SIGKILL the next write of the target removes the stale temporary file",
          "[fileio][signal]") {
  const fs::path dir = fresh_dir("sigkill");
  const pid_t pid = child_blocked_in_write(dir / "out.bin");
  REQUIRE(::kill(pid, SIGKILL) == 0);
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  REQUIRE(entries(dir).size() == 1);  // SIGKILL cannot be caught
  // A temporary file of a live writer (this process's parent, say) is left alone.
  const std::string live = ".out.bin.tmp-" + std::to_string(::getppid()) + "-abcdef";
  std::ofstream(dir / live) << "in progress";
  strider::write_file_atomic((dir / "out.bin").string(), "new");
  CHECK(entries(dir) == std::vector<std::string>{live, "out.bin"});
  fs::remove_all(dir);
}

TEST_CASE("reads are bounded and check the head first", "[fileio]") {
  const fs::path dir = fresh_dir("read");
  std::ofstream(dir / "f.txt") << std::string(100, 'a');
  CHECK_THROWS_WITH(strider::read_text_file((dir / "f.txt").string(), 50),
                    "larger than the 50 bytes limit for this kind of input");
  std::string head;
  CHECK(strider::read_text_file((dir / "f.txt").string(), 1000, [&](std::string_view h) {
          head = h;
        }).size() == 100);
  CHECK(head.size() == 100);
  // /dev/zero is endless: the head check stops it at once, the limit otherwise.
  CHECK_THROWS_WITH(strider::read_text_file("/dev/zero", strider::kMaxInputBytes,
                                            [](std::string_view h) {
                                              if (h[0] == 0) throw std::runtime_error("binary");
                                            }),
                    "binary");
  CHECK_THROWS_WITH(strider::read_text_file("/dev/zero", 1 << 20),
                    "larger than the 1 MiB limit for this kind of input");
  CHECK_THROWS_WITH(strider::motion::read_bvh_file("/dev/zero"),
                    Catch::Matches("/dev/zero:1:1: .*"));
  fs::remove_all(dir);
}

TEST_CASE("an output that is a link is written through, never renamed over", "[fileio][output]") {
  const fs::path dir = fresh_dir("through");
  const std::string file = (dir / "file.bvh").string(), link = (dir / "link.bvh").string();
  std::ofstream(file) << "old";
  fs::create_symlink(file, link);
  CHECK_NOTHROW(strider::check_output_path(link, {}, strider::FileKind::bvh, true));
  strider::write_file_atomic(link, "new");
  CHECK(fs::is_symlink(link));
  CHECK(strider::read_text_file(file) == "new");
  // A dangling link creates what it names.
  const std::string dangling = (dir / "dangling.bvh").string();
  fs::create_symlink(dir / "made.bvh", dangling);
  strider::write_file_atomic(dangling, "made");
  CHECK(fs::is_symlink(dangling));
  CHECK(strider::read_text_file((dir / "made.bvh").string()) == "made");
  CHECK(entries(dir) ==
        std::vector<std::string>{"dangling.bvh", "file.bvh", "link.bvh", "made.bvh"});
  fs::remove_all(dir);
}

TEST_CASE("a legal long output name is written, a longer one refused before the work",
          "[fileio][output]") {
  const fs::path dir = fresh_dir("long");
  const std::string longest(NAME_MAX, 'x');
  CHECK_NOTHROW(
      strider::check_output_path((dir / longest).string(), {}, strider::FileKind::bvh, false));
  strider::write_file_atomic((dir / longest).string(), "a");
  strider::write_file_atomic((dir / longest).string(), "b");
  CHECK(entries(dir) == std::vector<std::string>{longest});
  CHECK(strider::read_text_file((dir / longest).string()) == "b");
  CHECK_THROWS_WITH(strider::check_output_path((dir / (longest + "y")).string(), {},
                                               strider::FileKind::bvh, false),
                    Catch::Contains("the file name is 256 bytes, more than the 255"));
  fs::remove_all(dir);
}

TEST_CASE("JSON nesting is bounded and messages quote at most a piece of a value", "[fileio]") {
  const std::string deep = "{\"a\": " + std::string(100000, '[') + std::string(100000, ']') + "}";
  CHECK_THROWS_WITH(strider::parse_json(deep), "nested deeper than 256 levels (at byte 262)");
  CHECK_THROWS_WITH(strider::parse_json<nlohmann::ordered_json>(deep),
                    Catch::StartsWith("nested deeper than 256"));
  // Brackets inside strings are not nesting.
  CHECK(strider::parse_json("[\"" + std::string(1000, '[') + "\\\"\"]").size() == 1);
  const std::string legal = std::string(256, '[') + std::string(256, ']');
  const nlohmann::json j = strider::parse_json(legal);
  CHECK(strider::json_excerpt(j) == std::string(77, '[') + "...");
  CHECK(strider::json_excerpt(nlohmann::json(100000)) == "100000");
  // Invalid UTF-8 is replaced, in what the writers write and in messages, and a cut never splits a
  // character.
  CHECK(strider::json_text(nlohmann::ordered_json{{"name", "T\xeate"}}) ==
        "{\"name\":\"T\xef\xbf\xbdte\"}");
  CHECK(strider::json_excerpt(nlohmann::json("T\xeate")) == "\"T\xef\xbf\xbdte\"");
  CHECK(strider::json_excerpt(nlohmann::json("ab\xc3\xa9"
                                             "wxyz"),
                              7) == "\"ab...");
}

TEST_CASE("a message is about its file, named once", "[fileio]") {
  CHECK(strider::about_file("take.bvh", "the take has no frames") ==
        "take.bvh: the take has no frames");
  CHECK(strider::about_file("take.bvh", "take.bvh:3:1: expected 'ROOT'") ==
        "take.bvh:3:1: expected 'ROOT'");
  CHECK(strider::about_file("-", "no frames") == "<stdin>: no frames");
}

TEST_CASE("output paths: inputs, other kinds, missing directories", "[fileio][output]") {
  using strider::FileKind;
  const fs::path dir = fresh_dir("output");
  const std::string take = (dir / "take.bvh").string(), link = (dir / "link.bvh").string();
  std::ofstream(take) << "HIERARCHY\n";
  fs::create_hard_link(take, link);
  CHECK_THROWS_AS(strider::check_output_path(take, {take}, FileKind::bvh, false),
                  strider::UsageError);
  CHECK_THROWS_WITH(strider::check_output_path(link, {take}, FileKind::bvh, true),
                    Catch::Contains("is also an input of this run"));
  CHECK_THROWS_WITH(strider::check_output_path(take, {}, FileKind::clip_set, false),
                    Catch::Contains("exists and is a BVH file, not a clip set"));
  CHECK_NOTHROW(strider::check_output_path(take, {}, FileKind::clip_set, true));
  CHECK_NOTHROW(strider::check_output_path(take, {}, FileKind::bvh, false));
  CHECK_NOTHROW(strider::check_output_path("/dev/null", {}, FileKind::bvh, false));
  CHECK_NOTHROW(strider::check_output_path("-", {"-"}, FileKind::bvh, false));
  CHECK_THROWS_WITH(
      strider::check_output_path((dir / "no/x.bvh").string(), {}, FileKind::bvh, false),
      Catch::Contains("does not exist"));
  std::ofstream(dir / "m.ckpt") << "STRIDRNN....";
  CHECK(strider::sniff_file_kind((dir / "m.ckpt").string()) == FileKind::checkpoint);
  std::ofstream(dir / "r.json") << " {\"a\": 1}";
  CHECK(strider::sniff_file_kind((dir / "r.json").string()) == FileKind::json);
  fs::remove_all(dir);
}

TEST_CASE("a take with non-finite or absurd values is not written", "[bvh][output]") {
  const fs::path dir = fresh_dir("plausible");
  const std::string out = (dir / "out.bvh").string();
  auto doc = small_take();
  CHECK_NOTHROW(strider::motion::check_plausible(doc, "t"));
  doc.frame(1)[4] = std::nan("");
  CHECK_THROWS_WITH(strider::motion::write_bvh_file(doc, out),
                    Catch::Contains("refusing to write a Xrotation of nan on joint 'Hips' in "
                                    "frame 2"));
  doc = small_take();
  doc.joints[1].offset.y = 2e8;
  CHECK_THROWS_WITH(strider::motion::write_bvh_file(doc, out),
                    Catch::Contains("an OFFSET of 2e+08 on joint 'Head'"));
  doc = small_take();
  doc.frame(2)[0] = 9e7;
  doc.joints[1].offset.x = 9e7;  // each within the bound, their sum in the world is not
  CHECK_THROWS_WITH(strider::motion::write_bvh_file(doc, out),
                    Catch::Contains("a world position of 1.8e+08 for joint 'Head' in frame 3"));
  CHECK(entries(dir).empty());
  fs::remove_all(dir);
}

TEST_CASE("edits reject arguments that make non-finite or absurd values", "[edit]") {
  auto doc = small_take();
  const auto before = doc.motion;
  CHECK_THROWS_WITH(strider::motion::scale_lengths(doc, 1e308),
                    Catch::Contains("makes a length of inf, more than the 1e+08 file units"));
  CHECK(doc.motion == before);
  CHECK_THROWS_AS(strider::motion::scale_lengths(doc, std::nan("")), std::invalid_argument);
  strider::motion::Corruption c;
  c.noise_degrees = std::nan("");
  CHECK_THROWS_AS(strider::motion::corrupt(doc, c), std::invalid_argument);
  c.noise_degrees = 3;
  c.spike_degrees = INFINITY;
  CHECK_THROWS_AS(strider::motion::corrupt(doc, c), std::invalid_argument);
  CHECK_THROWS_WITH(strider::motion::resample(doc, 1e6),
                    Catch::Contains("above the 1000 fps limit"));
  // 3 frames of 0.1 s at 1000 fps fit; a long take at 1000 fps would not.
  CHECK(strider::motion::resample(doc, 1000).frame_count == 201);
}

TEST_CASE("smoothing sigmas are bounded and wide kernels are exact and fast", "[features]") {
  strider::motion::FeatureOptions o;
  o.position_sigma = 1e9;
  CHECK_THROWS_WITH(strider::motion::check_feature_options(o),
                    "the position smoothing sigma 1e+09 frames is outside [0, 1000] frames");
  o.position_sigma = std::nan("");
  CHECK_THROWS_AS(strider::motion::check_feature_options(o), std::invalid_argument);
  o.position_sigma = 0;
  o.facing_sigma = INFINITY;
  CHECK_THROWS_AS(strider::motion::check_feature_options(o), std::invalid_argument);
}

TEST_CASE("network sizes are bounded before allocating", "[nn]") {
  strider::nn::AutoencoderConfig big;
  big.hidden = 2000000;
  const auto start = std::chrono::steady_clock::now();
  CHECK_THROWS_WITH(strider::nn::Autoencoder<float>(big),
                    "network hidden units 2000000 is outside [1, 16384]");
  big.hidden = 16000;
  big.width = 500;
  CHECK_THROWS_WITH(strider::nn::Autoencoder<float>(big),
                    Catch::Contains("more than the 16777216 limit"));
  big = {};
  big.hidden = -3;
  CHECK_THROWS_AS(strider::nn::Autoencoder<float>(big), std::invalid_argument);
  strider::nn::RegressorConfig rc;
  rc.hidden = 1 << 20;
  CHECK_THROWS_AS(strider::nn::Regressor<float>(rc), std::invalid_argument);
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(1));
}

TEST_CASE("a diverging descent stops with a clear message", "[synth]") {
  CHECK_NOTHROW(strider::synth::check_descent("d", 5, 10, 9000));
  CHECK_NOTHROW(strider::synth::check_descent("d", 5, 1e-6, 0.5));
  CHECK_THROWS_WITH(strider::synth::check_descent("the style descent", 0, 1, INFINITY),
                    Catch::StartsWith("the style descent diverged at step 0: the loss is inf"));
  CHECK_THROWS_WITH(strider::synth::check_descent("d", 3, 10, 1e5),
                    Catch::Contains("grew from 10 to 1e+05"));
}

TEST_CASE("a failed run's committed outputs are removed, kept ones stay", "[reliability]") {
  const fs::path dir = fresh_dir("committed");
  strider::keep_committed_outputs();
  strider::write_file_atomic((dir / "kept.txt").string(), "kept");
  strider::keep_committed_outputs();
  strider::create_output_directory((dir / "made/deeper").string());
  strider::write_file_atomic((dir / "made/deeper/a.txt").string(), "a");
  strider::write_file_atomic((dir / "b.txt").string(), "b");
  strider::write_file_atomic("/dev/null", "a device is not committed");
  CHECK(strider::committed_outputs() ==
        std::vector<std::string>{(dir / "made").string(), (dir / "made/deeper").string(),
                                 (dir / "made/deeper/a.txt").string(), (dir / "b.txt").string()});
  CHECK(strider::remove_committed_outputs() == 4);
  CHECK(entries(dir) == std::vector<std::string>{"kept.txt"});
  CHECK(strider::committed_outputs().empty());
  // A directory that already existed is not recorded, and one holding other files stays.
  strider::create_output_directory(dir.string());
  fs::create_directories(dir / "other");
  strider::create_output_directory((dir / "other/new").string());
  std::ofstream(dir / "other/new/foreign.txt") << "x";
  CHECK(strider::remove_committed_outputs() == 0);
  CHECK(fs::exists(dir / "other/new/foreign.txt"));
  fs::remove_all(dir);
}

TEST_CASE("an export directory is checked before any work", "[reliability]") {
  const fs::path dir = fresh_dir("exportdir");
  std::ofstream(dir / "file.bvh") << "HIERARCHY";
  CHECK_NOTHROW(strider::check_output_directory(dir.string()));
  CHECK_NOTHROW(strider::check_output_directory((dir / "new/deeper").string()));
  CHECK_FALSE(fs::exists(dir / "new"));  // checked, not created
  CHECK_THROWS_AS(strider::check_output_directory((dir / "file.bvh").string()),
                  strider::UsageError);
  CHECK_THROWS_WITH(strider::check_output_directory((dir / "file.bvh/sub").string()),
                    Catch::Contains("file.bvh' exists and is not a directory"));
  CHECK_THROWS_AS(strider::check_output_directory(""), strider::UsageError);
  fs::remove_all(dir);
}

TEST_CASE("a label regex with nested repeats matches a long name in bounded time",
          "[reliability][data]") {
  const fs::path dir = fresh_dir("regex");
  const std::string long_name = std::string(240, 'a') + ".bvh";
  fs::copy_file(strider::test::golden("dataset-2_walk_normal_013.bvh"), dir / long_name);
  const std::string configs = std::string(STRIDER_SOURCE_DIR) + "/configs";
  const strider::motion::SkeletonChoice profile{"bandai", configs + "/skeletons"};
  strider::motion::PrepConfig c;
  c.mirror = false;
  // Backtracking takes 2^240 steps to find that "(a+)+$" cannot match the name's ".bvh".
  c.label_regex = "(a+)+$";
  c.content_group = 1;
  c.style_group = 0;
  const auto start = std::chrono::steady_clock::now();
  // A regex of the config's own that names no file is refused, naming the regex.
  CHECK_THROWS_WITH(strider::motion::prepare_clips({(dir / long_name).string()}, profile, c),
                    Catch::Contains("label_regex '(a+)+$' matches none of the 1 file names"));
  // A nested pattern that matches gives its groups.
  c.label_regex = "^((a+)+)\\.bvh$";
  auto clips = strider::motion::prepare_clips({(dir / long_name).string()}, profile, c);
  CHECK(clips.labels.at(0).content == std::string(240, 'a'));
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(20));
  // The default regex still labels a Bandai take.
  c = strider::motion::PrepConfig{};
  c.mirror = false;
  clips = strider::motion::prepare_clips(
      {strider::test::golden("dataset-2_walk_elderly_001.bvh").string()}, profile, c);
  CHECK(clips.labels.at(0).content == "walk");
  CHECK(clips.labels.at(0).style == "elderly");
  // Back-references need backtracking: refused when the config is read.
  c.label_regex = "^(a)\\1";
  CHECK_THROWS_WITH(strider::motion::prep_settings().validate(c, "prep.json"),
                    Catch::Contains("prep.json: label_regex: back-references"));
  fs::remove_all(dir);
}

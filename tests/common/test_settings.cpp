// common/settings.h on a table of its own (the tools' tables are tested with the tools'
// libraries, tests/synth/test_settings.cpp): reading merges and is strict, the writer reads back
// to the same options, paths reach into groups, rules run on validation only.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "strider/common/settings.h"

using namespace strider;

namespace {

enum class Shape { round, square };
struct Inner {
  int steps = 10;
  double weight = 1;
};
struct Options {
  double share = 0.5;
  int count = 3;
  bool on = false;
  std::string name = "x";
  Shape shape = Shape::round;
  Inner inner;
};

const settings::Schema<Options>& schema() {
  static const auto table = [] {
    settings::Schema<Inner> inner("the inner settings");
    inner.integer("steps", &Inner::steps, 0, 1000, "how many steps")
        .number("weight", &Inner::weight, 0, 10, "how much they weigh");
    settings::Schema<Options> s("the test config");
    s.number("share", &Options::share, 0, 1, "a share")
        .integer("count", &Options::count, 1, 100, "how many")
        .flag("on", &Options::on, "whether it is on")
        .text("name", &Options::name, "its name")
        .choice("shape", &Options::shape, {{"round", Shape::round}, {"square", Shape::square}},
                "its shape")
        .group("inner", &Options::inner, inner, "the inner part")
        .rule([](const Options& o, const std::string& where) {
          if (o.on && o.name.empty()) throw settings::SettingsError(where + ": on needs a name");
        });
    return s;
  }();
  return table;
}

}  // namespace

TEST_CASE("settings: a read merges its keys into what came before", "[settings]") {
  Options o;
  schema().read(o, settings::patch_at("inner.steps", 20), "--steps");
  schema().read(o, settings::patch_at("shape", "square"), "--shape");
  schema().read(o, {{"comment", "a note"}, {"_draft", 1}, {"count", 7}}, "f.json");
  CHECK(o.inner.steps == 20);
  CHECK(o.inner.weight == 1);  // untouched keys keep their value
  CHECK(o.shape == Shape::square);
  CHECK(o.count == 7);
  CHECK(o.share == 0.5);
}

TEST_CASE("settings: strict reading names the source, the key and what it expects", "[settings]") {
  Options o;
  auto fails = [&](const nlohmann::json& j) {
    try {
      schema().read(o, j, "f.json");
    } catch (const settings::SettingsError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(fails({{"share", 2}}) == "f.json: share must be a number in [0, 1], got 2");
  CHECK(fails({{"count", 2.5}}) == "f.json: count must be an integer in [1, 100], got 2.5");
  CHECK(fails({{"count", true}}) == "f.json: count must be an integer in [1, 100], got true");
  CHECK(fails({{"on", 1}}) == "f.json: on must be true or false, got 1");
  CHECK(fails({{"name", 3}}) == "f.json: name must be a string, got 3");
  CHECK(fails({{"shape", "oval"}}) == "f.json: shape must be one of round, square, got \"oval\"");
  CHECK(fails({{"inner", 3}}) == "f.json: inner must be a JSON object, got 3");
  CHECK(fails({{"colour", "red"}}) ==
        "f.json: unknown key 'colour' in the test config (share, count, on, name, shape, inner)");
  CHECK(fails({{"inner", {{"stepz", 1}}}}) ==
        "f.json: unknown key 'inner.stepz' in the inner settings (steps, weight)");
  CHECK(fails(nlohmann::json::array()) == "f.json: the test config must be a JSON object");
  // 1.0 is an integer written as a number with a fraction of 0.
  CHECK(fails({{"count", 4.0}}) == "no error");
  CHECK(o.count == 4);
}

TEST_CASE("settings: the writer reads back to the same options, in declaration order",
          "[settings]") {
  Options o;
  o.share = 0.25;
  o.name = "walk";
  o.inner.weight = 2.5;
  const auto j = schema().to_json(o);
  std::vector<std::string> keys;
  for (const auto& [key, value] : j.items()) keys.push_back(key);
  CHECK(keys == std::vector<std::string>{"share", "count", "on", "name", "shape", "inner"});
  Options back;
  schema().read(back, j, "written");
  CHECK(schema().to_json(back) == j);
  CHECK(j["inner"]["weight"] == 2.5);
}

TEST_CASE("settings: paths into groups, and rules run on validation and loading only",
          "[settings]") {
  CHECK(schema().find("inner.steps")->kind == settings::Kind::integer);
  CHECK(schema().find("inner.nothing") == nullptr);
  CHECK(schema().find("count.more") == nullptr);
  CHECK(schema().find("shape")->expected() == "one of round, square");
  Options o;
  CHECK_NOTHROW(schema().read(o, {{"on", true}, {"name", ""}}, "f.json"));
  CHECK_THROWS_WITH(schema().validate(o, "f.json"), "f.json: on needs a name");
  const auto dir = std::filesystem::temp_directory_path() / "strider-common-settings-test";
  std::filesystem::create_directories(dir);
  const auto path = (dir / "bad.json").string();
  std::ofstream(path) << R"({"on": true, "name": ""})";
  CHECK_THROWS_WITH(schema().load(path), path + ": on needs a name");
  std::ofstream(path) << R"({"count": 50})";
  CHECK(schema().load(path).count == 50);
  std::filesystem::remove_all(dir);
  settings::Schema<Inner> twice("twice");
  twice.integer("steps", &Inner::steps, 0, 1, "");
  CHECK_THROWS_AS(twice.integer("steps", &Inner::steps, 0, 1, ""), std::logic_error);
}

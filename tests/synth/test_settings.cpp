// The settings tables: the committed configs are the built-in defaults, strict reading, and
// the model file's format version.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "strider/common/fileio.h"
#include "strider/motion/prep.h"
#include "strider/synth/classify.h"
#include "strider/synth/repair.h"
#include "strider/synth/synth.h"
#include "strider/synth/train.h"
#include "support/default_model.h"

using namespace strider;

namespace {
const std::string kConfigs = std::string(STRIDER_SOURCE_DIR) + "/configs";

// A config file's object without its notes ("comment").
nlohmann::ordered_json committed(const std::string& name) {
  auto j = nlohmann::ordered_json::parse(read_text_file(kConfigs + "/" + name));
  j.erase("comment");
  return j;
}
}  // namespace

TEST_CASE("settings: each committed config is what the tool prints with no --config",
          "[settings]") {
  // Compared as JSON values: the same keys and values, in any order.
  auto same = [](const nlohmann::ordered_json& a, const nlohmann::ordered_json& b) {
    return nlohmann::json::parse(a.dump()) == nlohmann::json::parse(b.dump());
  };
  CHECK(same(motion::prep_settings().to_json(motion::PrepConfig{}), committed("prep.json")));
  CHECK(same(synth::repair_settings().to_json(synth::RepairOptions{}), committed("repair.json")));
  CHECK(same(synth::synth_settings().to_json(synth::SynthOptions{}), committed("synth.json")));
  // The training configs are three settings of one table: each reads back to itself; the
  // classifier stage's are the settings the regressor stage's finish step trains it with.
  {
    const auto c = synth::train_settings().load(kConfigs + "/classifier.json");
    const synth::ClassifierOptions o;
    CHECK(c.stage == synth::TrainStage::classifier);
    CHECK(c.epochs == o.epochs);
    CHECK(c.batch == o.batch);
    CHECK(c.learning_rate == o.learning_rate);
    CHECK(c.l1 == o.l1);
    CHECK(c.seed == o.seed);
  }
  for (const char* name : {"autoencoder.json", "regressor.json", "classifier.json"}) {
    INFO(name);
    const auto& schema = synth::train_settings();
    auto j = committed(name);
    const auto printed = schema.to_json(schema.load(kConfigs + "/" + name));
    for (const auto& [key, value] : j.items()) CHECK(printed.at(key) == value);
  }
}

TEST_CASE("settings: merging, paths into groups, choices and ranges", "[settings]") {
  const auto& schema = synth::synth_settings();
  synth::SynthOptions o;
  schema.read(o, settings::patch_at("constraints.weights.foot", 2.5), "--foot");
  schema.read(o, settings::patch_at("method", "holden"), "--method");
  CHECK(o.constraints.weights.foot == 2.5);
  CHECK(o.constraints.weights.bone == 1);  // untouched keys keep their value
  CHECK(o.method == synth::SynthMethod::holden);
  CHECK(schema.find("constraints.iterations")->kind == settings::Kind::integer);
  CHECK(schema.find("constraints.nothing") == nullptr);
  CHECK(schema.find("method")->expected() == "one of seed, holden");
  CHECK_THROWS_WITH(schema.read(o, settings::patch_at("style_learning_rate", 1e30), "--x"),
                    "--x: style_learning_rate must be a number in [1e-09, 10], got 1e+30");
  CHECK_THROWS_WITH(schema.read(o, nlohmann::json::array(), "f.json"),
                    "f.json: the synthesis config must be a JSON object");
}

TEST_CASE("model files carry a format version, a newer one is refused", "[settings][data]") {
  const auto& model = test::default_model();
  CHECK(model.meta.value("model_format", 1) <= synth::kModelFormat);
  auto ck = nn::Checkpoint::load(model.source);
  ck.meta["model_format"] = synth::kModelFormat + 1;
  const auto dir = std::filesystem::temp_directory_path() / "strider-settings-test";
  std::filesystem::create_directories(dir);
  const auto newer = (dir / "newer.ckpt").string();
  ck.save(newer);
  CHECK_THROWS_WITH(
      synth::load_model(newer, kConfigs + "/skeletons"),
      Catch::Contains("newer.ckpt: model format " + std::to_string(synth::kModelFormat + 1) +
                      " is newer than this build reads"));
}

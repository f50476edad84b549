#include <catch2/catch.hpp>

#include <filesystem>

#include "strider/common/fileio.h"
#include "strider/motion/prep.h"
#include "strider/nn/checkpoint.h"
#include "strider/synth/eval.h"
#include "strider/synth/train.h"
#include "support/test_data.h"

using namespace strider;
using namespace strider::motion;

namespace {

const std::filesystem::path kWork = std::filesystem::temp_directory_path() / "strider-train-test";

std::string golden_clips() {
  std::filesystem::create_directories(kWork);
  const auto path = (kWork / "golden.bin").string();
  std::vector<std::string> files;
  for (const char* n : {"dataset-2_run_normal_001.bvh", "dataset-2_walk-turn-left_normal_001.bvh",
                        "dataset-2_walk_elderly_001.bvh", "dataset-2_walk_normal_013.bvh"})
    files.push_back(test::golden(n).string());
  const std::string configs = std::string(STRIDER_SOURCE_DIR) + "/configs";
  save_clips(prepare_clips(files, {"bandai", configs + "/skeletons"},
                           prep_settings().load(configs + "/prep.json")),
             path);
  return path;
}

synth::TrainConfig small(const std::string& data, const std::string& output) {
  synth::TrainConfig c;
  c.data = data;
  c.output = output;
  c.hidden = 16;
  c.width = 9;
  c.epochs = 4;
  c.batch = 4;
  c.seed = 5;
  c.unpool = nn::UnpoolMode::RandomSlot;
  return c;
}

std::vector<float> weights(const std::string& ckpt, const char* name) {
  return nn::Checkpoint::load(ckpt).values<float>(name);
}

}  // namespace

TEST_CASE("a run stopped and resumed ends with the weights of an uninterrupted run",
          "[train][data]") {
  const auto data = golden_clips();
  const auto straight = (kWork / "straight.ckpt").string(), split = (kWork / "split.ckpt").string();
  synth::train(small(data, straight), false, 0, {}, {});
  int epochs_seen = 0;
  synth::train(small(data, split), false, 1, {}, [&](const synth::EpochReport&) { ++epochs_seen; });
  CHECK(epochs_seen == 1);
  CHECK(nn::Checkpoint::load(split).meta["epoch"] == 1);
  synth::train(small(data, split), true, 0, {}, [&](const synth::EpochReport&) { ++epochs_seen; });
  CHECK(epochs_seen == 4);
  for (const char* name :
       {"ae.enc.weight", "ae.enc.bias", "ae.act.slope", "ae.dec.weight", "ae.dec.bias"})
    CHECK(weights(straight, name) == weights(split, name));
  const auto csv = read_text_file(split + ".csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 5);  // header + 4 epochs, across the resume

  // The regressor stage through the frozen decoder, and its model checkpoint.
  auto reg = small(data, (kWork / "model.ckpt").string());
  reg.stage = synth::TrainStage::regressor;
  reg.autoencoder = straight;
  reg.epochs = 2;
  reg.validation_share = 0;  // every take trains: the style bank and classifier see both styles
  std::vector<double> losses;
  synth::train(reg, false, 0, {},
               [&](const synth::EpochReport& r) { losses.push_back(r.train_loss); });
  REQUIRE(losses.size() == 2);
  CHECK(losses[1] < losses[0]);
  const auto model = nn::Checkpoint::load(reg.output);
  CHECK(model.meta["kind"] == "model");
  CHECK(model.values<float>("ae.dec.weight") ==
        weights(straight, "ae.dec.weight"));  // frozen decoder kept
  CHECK(model.has("reg.conv3.weight"));
  CHECK(model.values<double>("stats.std").size() == 73);
  // The style bank: a mean Gram matrix per style label of the training windows.
  REQUIRE(model.meta.contains("styles"));
  CHECK(model.meta["styles"].contains("normal"));
  const auto gram = model.values<double>("style.normal", {16, 16});
  for (int i = 0; i < 16; ++i) {
    CHECK(gram[std::size_t(i) * 16 + i] >= 0);
    for (int j = 0; j < 16; ++j)
      CHECK(gram[std::size_t(i) * 16 + j] == Approx(gram[std::size_t(j) * 16 + i]).margin(1e-6));
  }
  // Per style and content kind: the normal walks (the turn among them) and the normal run.
  CHECK(model.meta["style_kinds"]["normal"].contains("walk"));
  CHECK(model.meta["style_kinds"]["normal"].contains("run"));
  CHECK(model.meta["style_kinds"]["elderly"].size() == 1);
  CHECK(model.values<float>("style_kind.normal.run", {16, 16}).size() == 256);
  CHECK(model.meta["gait"]["styles"]["elderly"]["walk"]["speed_m_s"].get<double>() > 0);
  // The finish step trains the classifier too: two styles, two content kinds.
  REQUIRE(model.meta.contains("classifier"));
  CHECK(model.meta["classifier"]["styles"] == nlohmann::json({"elderly", "normal"}));
  CHECK(model.meta["classifier"]["contents"] == nlohmann::json({"run", "walk"}));

  // The classifier stage rewrites it on the same model in place, networks untouched.
  auto cls = reg;
  cls.stage = synth::TrainStage::classifier;
  cls.autoencoder = cls.output;
  cls.epochs = 3;
  const auto summary = synth::train(cls, false, 0, {}, {});
  CHECK(summary.complete);
  const auto again = nn::Checkpoint::load(reg.output);
  CHECK(again.values<float>("reg.conv3.weight") == model.values<float>("reg.conv3.weight"));
  CHECK(again.values<float>("ae.enc.weight") == model.values<float>("ae.enc.weight"));
  CHECK(again.values<double>("classifier.style.weight") !=
        model.values<double>("classifier.style.weight"));  // 3 epochs, not 150
  CHECK(again.tensor("classifier.style.weight").shape == std::vector<std::int64_t>{2, 32});
  // The classifier stage needs a finished model.
  cls.autoencoder = straight;
  CHECK_THROWS_WITH(synth::train(cls, false, 0, {}, {}),
                    Catch::Contains("is not a finished model"));
}

TEST_CASE("the denoising objective: corrupted windows in, the clean ones compared, resumable",
          "[train][data]") {
  const auto data = golden_clips();
  auto config = [&](const char* name, double share) {
    auto c = small(data, (kWork / name).string());
    c.epochs = 2;
    c.corrupt_share = share;
    c.corrupt_spike_share = 0.05;
    return c;
  };
  std::vector<double> plain, denoising, split;
  auto record = [](std::vector<double>& into) {
    return [&into](const synth::EpochReport& r) {
      into.push_back(r.train_loss);
      into.push_back(*r.validation_loss);
    };
  };
  synth::train(config("plain.ckpt", 0), false, 0, {}, record(plain));
  synth::train(config("denoising.ckpt", 1), false, 0, {}, record(denoising));
  synth::train(config("denoising-split.ckpt", 1), false, 1, {}, record(split));
  synth::train(config("denoising-split.ckpt", 1), true, 0, {}, record(split));
  REQUIRE(plain.size() == 4);
  CHECK(denoising != plain);  // the encoder saw other input
  CHECK(split == denoising);  // the corruption's draws are in the checkpointed generator
  CHECK(weights((kWork / "denoising.ckpt").string(), "ae.enc.weight") ==
        weights((kWork / "denoising-split.ckpt").string(), "ae.enc.weight"));
  synth::TrainConfig c;
  CHECK_THROWS_WITH(synth::train_settings().read(c, {{"corrupt_share", 1.5}}, "x.json"),
                    Catch::Contains("corrupt_share"));
}

TEST_CASE("windows as_recorded: a stage and the style bank leave the varied copies out",
          "[train][data]") {
  std::filesystem::create_directories(kWork);
  const auto data = (kWork / "varied.bin").string();
  std::vector<std::string> files;
  for (const char* n : {"dataset-2_walk_elderly_001.bvh", "dataset-2_walk_normal_013.bvh",
                        "dataset-2_run_normal_001.bvh"})
    files.push_back(test::golden(n).string());
  const std::string configs = std::string(STRIDER_SOURCE_DIR) + "/configs";
  auto prep = prep_settings().load(configs + "/prep.json");
  prep.proportion_copies = 1;
  prep.arm_swing_deg = prep.leg_swing_deg = 30;
  const ClipSet clips = prepare_clips(files, {"bandai", configs + "/skeletons"}, prep);
  save_clips(clips, data);

  // By hand: the windows of copy 0 (mirrored ones too), in their order.
  const synth::Split all = synth::split_by_take(clips, 0, 5);
  std::vector<int> recorded_by_hand;
  int recorded_normal = 0;
  for (int i : all.train)
    if (clips.labels[std::size_t(i)].proportions == 0) {
      recorded_by_hand.push_back(i);
      recorded_normal += clips.labels[std::size_t(i)].style == "normal";
    }
  REQUIRE(recorded_by_hand.size() * 2 == all.train.size());  // one varied copy of every window
  CHECK(synth::as_recorded(clips, all).train == recorded_by_hand);
  CHECK(synth::as_recorded(clips, all).validation.empty());

  auto ae = small(data, (kWork / "varied-ae.ckpt").string());
  ae.epochs = 1;
  ae.validation_share = 0;
  auto reg = ae;
  reg.stage = synth::TrainStage::regressor;
  reg.autoencoder = ae.output;
  std::vector<int> steps;
  auto count_steps = [&](const synth::EpochReport& r) { steps.push_back(r.steps); };
  synth::train(ae, false, 0, {}, count_steps);
  reg.output = (kWork / "varied-all.ckpt").string();
  synth::train(reg, false, 0, {}, count_steps);
  reg.windows = synth::TrainWindows::as_recorded;
  reg.output = (kWork / "varied-recorded.ckpt").string();
  synth::train(reg, false, 0, {}, count_steps);
  const auto batches = [&](std::size_t n) { return int((n + 3) / 4); };
  CHECK(steps == std::vector<int>{batches(all.train.size()), batches(all.train.size()),
                                  batches(recorded_by_hand.size())});
  // Either way the style bank counts the takes as recorded, not the copies, and the classifier
  // reads every window of the split.
  for (const char* name : {"varied-all.ckpt", "varied-recorded.ckpt"}) {
    const auto model = nn::Checkpoint::load((kWork / name).string());
    CHECK(model.meta["styles"]["normal"] == recorded_normal);
    CHECK(model.meta["classifier"]["validation"]["training_windows"] == all.train.size());
  }
  synth::TrainConfig c;
  synth::train_settings().read(c, {{"windows", "as_recorded"}}, "x.json");
  CHECK(c.windows == synth::TrainWindows::as_recorded);
  CHECK_THROWS_WITH(synth::train_settings().read(c, {{"windows", "copies"}}, "x.json"),
                    Catch::Contains("windows"));
}

TEST_CASE("training configs: errors name the file, NaN losses stop with the epoch", "[train]") {
  std::filesystem::create_directories(kWork);
  const auto bad = (kWork / "bad.json").string();
  write_file_atomic(bad, R"({"stage": "autoencoder", "data": "x", "output": "y", "epoch": 3})");
  CHECK_THROWS_WITH(synth::train_settings().load(bad),
                    Catch::Contains("bad.json: unknown key 'epoch'"));
  write_file_atomic(bad, R"({"stage": "regressor", "data": "x", "output": "y"})");
  CHECK_THROWS_WITH(synth::train_settings().load(bad), Catch::Contains("needs \"autoencoder\""));
  // Numbers are not coerced: a fraction, a boolean, a negative seed, an absurd count.
  for (const char* text : {R"("epochs": 1.9)", R"("epochs": true)", R"("seed": -1)",
                           R"("epochs": 1e12)", R"("activation": "tanh")"}) {
    INFO(text);
    write_file_atomic(bad, std::string(R"({"data": "x", "output": "y", )") + text + "}");
    CHECK_THROWS_WITH(synth::train_settings().load(bad),
                      Catch::Matches(".*bad.json: (epochs|seed|activation) must be .*, got .*"));
  }
  const auto data = golden_clips();
  auto c = small(data, (kWork / "nan.ckpt").string());
  c.learning_rate = 1e30;  // diverges at once
  CHECK_THROWS_WITH(synth::train(c, false, 0, {}, {}),
                    Catch::Matches("epoch [0-9]+: the loss is (NaN|infinite).*"));
}

TEST_CASE("resume refuses a changed config, naming each key, unless the change is allowed",
          "[train]") {
  std::filesystem::create_directories(kWork);
  const auto data = golden_clips();
  auto c = small(data, (kWork / "resume-config.ckpt").string());
  c.epochs = 1;
  synth::train(c, false, 0, {}, {});
  auto more = c;
  more.epochs = 2;  // extending a run is always allowed
  more.learning_rate = 0.01;
  more.seed = 6;  // moves the validation split
  CHECK_THROWS_WITH(synth::train(more, true, 0, {}, {}),
                    Catch::Contains("resume-config.ckpt: cannot resume with a changed config "
                                    "(learning_rate 0.001 -> 0.01; seed 5 -> 6)"));
  more.seed = 5;
  int epochs = 0;
  synth::train(more, true, 0, {}, [&](const synth::EpochReport&) { ++epochs; }, {"learning_rate"});
  CHECK(epochs == 1);
}

TEST_CASE("without validation takes no validation loss is reported, not a loss of 0",
          "[train][data]") {
  const auto data = golden_clips();
  auto c = small(data, (kWork / "novalid.ckpt").string());
  c.validation_share = 0;
  c.epochs = 1;
  std::vector<synth::EpochReport> reports;
  synth::train(c, false, 0, {}, [&](const synth::EpochReport& r) { reports.push_back(r); });
  REQUIRE(reports.size() == 1);
  CHECK(reports[0].train_loss > 0);
  CHECK_FALSE(reports[0].validation_loss.has_value());
  CHECK(nn::Checkpoint::load(c.output).meta["history"][0]["validation"].is_null());
  const auto csv = read_text_file(c.output + ".csv");
  // The third field of the epoch's line is empty.
  const auto line = csv.substr(csv.find('\n') + 1);
  CHECK(line.rfind("1,", 0) == 0);
  CHECK(line.find(",,") != std::string::npos);

  // With the default share the golden takes give a measured loss.
  c.validation_share = 0.5;
  c.output = (kWork / "valid.ckpt").string();
  reports.clear();
  synth::train(c, false, 0, {}, [&](const synth::EpochReport& r) { reports.push_back(r); });
  REQUIRE(reports.size() == 1);
  REQUIRE(reports[0].validation_loss.has_value());
  CHECK(*reports[0].validation_loss > 0);
  CHECK(nn::Checkpoint::load(c.output).meta["history"][0]["validation"].is_number());
}

TEST_CASE("the cosine schedule by hand, clipping scales down every larger gradient",
          "[train][data]") {
  synth::TrainConfig c;
  c.learning_rate = 1e-3;
  CHECK(synth::learning_rate_at(c, 1, 5) == 1e-3);
  CHECK(synth::learning_rate_at(c, 5, 5) == 1e-3);
  c.schedule = synth::LearningRateSchedule::cosine;
  c.final_learning_rate = 1e-5;
  CHECK(synth::learning_rate_at(c, 1, 5) == Approx(1e-3).epsilon(1e-12));
  CHECK(synth::learning_rate_at(c, 2, 5) == Approx(1e-5 + 0.99e-3 * (1 + std::sqrt(0.5)) / 2));
  CHECK(synth::learning_rate_at(c, 3, 5) == Approx(5.05e-4).epsilon(1e-12));
  CHECK(synth::learning_rate_at(c, 5, 5) == Approx(1e-5).epsilon(1e-12));
  CHECK(synth::learning_rate_at(c, 1, 1) == 1e-3);  // a run of one step keeps its rate

  const auto data = golden_clips();
  auto run = [&](double clip_norm, const char* name) {
    auto t = small(data, (kWork / name).string());
    t.epochs = 2;
    t.schedule = synth::LearningRateSchedule::cosine;
    t.final_learning_rate = 1e-5;
    t.clip_norm = clip_norm;
    std::vector<synth::EpochReport> reports;
    synth::train(t, false, 0, {}, [&](const synth::EpochReport& r) { reports.push_back(r); });
    return reports;
  };
  const auto free = run(0, "unclipped.ckpt"), tight = run(1e-6, "clipped.ckpt");
  REQUIRE(free.size() == 2);
  for (const auto& r : free) {
    CHECK(r.clipped_steps == 0);
    CHECK(r.gradient_norm_median > 0);
    CHECK(r.gradient_norm_max >= r.gradient_norm_median);
  }
  for (const auto& r : tight) CHECK(r.clipped_steps == r.steps);
  // The last step of the run takes the final step size; the first epoch ends above it.
  CHECK(free[1].learning_rate == Approx(1e-5).epsilon(1e-9));
  CHECK(free[0].learning_rate > 1e-4);
  const auto history = nn::Checkpoint::load((kWork / "clipped.ckpt").string()).meta["history"];
  CHECK(history[1]["clipped_steps"] == tight[1].steps);

  // A checkpoint written before these keys existed resumes under their defaults, not otherwise.
  nlohmann::json saved = synth::train_settings().to_json(small(data, "x"));
  for (const char* key : {"schedule", "final_learning_rate", "clip_norm"}) saved.erase(key);
  CHECK(synth::changed_settings(small(data, "x"), saved, {}).empty());
  auto clipped = small(data, "x");
  clipped.clip_norm = 1;
  CHECK(synth::changed_settings(clipped, saved, {}) ==
        std::vector<std::string>{"clip_norm 0.0 -> 1.0"});
}

TEST_CASE("motion-eval reads a clip set with the model's normalisation, not the set's own",
          "[train][eval]") {
  // The four golden takes prepared apart have their own statistics; a copy with those changed
  // (every mean moved, every std tripled) must measure the same, since the model reads every
  // window through the statistics of its own training clips, as repair and synthesis do.
  const auto data = golden_clips();
  ClipSet changed = load_clips(data);
  for (auto& m : changed.stats.mean) m += 0.5;
  for (auto& s : changed.stats.std) s *= 3;
  const auto other = (kWork / "golden-restat.bin").string();
  save_clips(changed, other);
  const std::string model =
                        std::string(STRIDER_SOURCE_DIR) + "/samples/models/bandai-locomotion.ckpt",
                    profiles = std::string(STRIDER_SOURCE_DIR) + "/configs/skeletons";
  const auto a = synth::evaluate_model(model, data, profiles, true);
  const auto b = synth::evaluate_model(model, other, profiles, true);
  CHECK(a.windows == 22);
  CHECK(b.autoencoder_mpjpe_cm == Approx(a.autoencoder_mpjpe_cm).epsilon(1e-12));
  CHECK(b.mean_pose_mpjpe_cm == Approx(a.mean_pose_mpjpe_cm).epsilon(1e-12));
  // Golden takes the default model trained on: within its held-out-by-take 1.5 cm.
  CHECK(a.autoencoder_mpjpe_cm < 1.5);
}

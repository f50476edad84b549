#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include <cstring>
#include "strider/common/fileio.h"

#include "strider/nn/checkpoint.h"
#include "strider/nn/loss.h"
#include "strider/nn/modules.h"

using namespace strider::nn;

namespace {

const AutoencoderConfig kSmall{6, 4, 3, 0.25, 0.25, Activation::PReLU, UnpoolMode::Repeat};

std::string temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "strider-ckpt-test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// A small trained-looking model, its input and its output, as the golden file holds them.
Checkpoint make_golden() {
  Autoencoder<float> ae(kSmall);
  Rng rng(2026);
  ae.init(rng);
  Tensor<float> x(1, 6, 8);
  for (auto& v : x.data) v = float(rng.normal());
  const Tensor<float> y = ae.decode(ae.encode(x, false, rng), false, rng);
  Checkpoint ck;
  ck.meta["kind"] = "autoencoder";
  ck.meta["config"] = {{"channels", 6}, {"hidden", 4}, {"width", 3}};
  ck.meta["note"] = "golden file of checkpoint format 1; never regenerate, add a new one";
  ck.put_parameters(ae.parameters());
  ck.put("input", {1, 6, 8}, x.data.data());
  ck.put("output", {1, 6, 8}, y.data.data());
  std::vector<double> step = {3.0};
  ck.put("train.step", {1}, step.data());
  return ck;
}

void expect_error(const std::string& bytes, const std::string& name, const std::string& what) {
  const auto path = temp_path(name);
  strider::write_file_atomic(path, bytes);
  CHECK_THROWS_WITH(Checkpoint::load(path),
                    Catch::StartsWith(path + ": ") && Catch::Contains(what));
}

}  // namespace

TEST_CASE("checkpoint round trip: identical weights and identical forward outputs",
          "[nn][checkpoint]") {
  Autoencoder<float> ae;
  Rng rng(7);
  ae.init(rng);
  Checkpoint ck;
  ck.meta["epoch"] = 12;
  ck.put_parameters(ae.parameters());
  const auto path = temp_path("round.ckpt");
  ck.save(path);

  const auto loaded = Checkpoint::load(path);
  CHECK(loaded.meta["epoch"] == 12);
  Autoencoder<float> other;
  loaded.get_parameters(other.parameters());
  const auto a = ae.parameters(), b = other.parameters();
  for (std::size_t i = 0; i < a.size(); ++i) CHECK(a[i]->value == b[i]->value);
  Tensor<float> x(1, 73, 240);
  for (auto& v : x.data) v = float(rng.normal());
  const Tensor<float> ya = ae.decode(ae.encode(x, false, rng), false, rng);
  const Tensor<float> yb = other.decode(other.encode(x, false, rng), false, rng);
  CHECK(ya.data == yb.data);
  CHECK(loaded.serialize() == ck.serialize());
}

TEST_CASE("damaged checkpoints give clear errors naming the file", "[nn][checkpoint]") {
  const std::string good = make_golden().serialize();
  std::string flipped = good;
  flipped[flipped.size() / 2] ^= 0x10;
  expect_error(flipped, "flipped.ckpt", "CRC mismatch: the file is truncated or corrupted");
  expect_error(good.substr(0, good.size() - 100), "truncated.ckpt", "CRC mismatch");
  expect_error(good.substr(0, 12), "tiny.ckpt", "truncated checkpoint");
  std::string magic = good;
  magic[0] = 'X';
  expect_error(magic, "magic.ckpt", "not a strider checkpoint (wrong magic)");
  expect_error("HIERARCHY\nROOT x\n", "bvh.ckpt", "wrong magic");
  std::string future = good;
  future[8] = 2;  // format 2; the CRC would also fail, but the version is checked first
  expect_error(future, "future.ckpt",
               "checkpoint format 2 is newer than this build reads (format 1)");
  CHECK_THROWS_WITH(Checkpoint::load(temp_path("missing.ckpt")),
                    Catch::Contains("missing.ckpt: cannot open"));

  Checkpoint ck = Checkpoint::parse(good, "golden");
  Autoencoder<float> wrong(AutoencoderConfig{7, 4, 3});
  CHECK_THROWS_WITH(
      ck.get_parameters(wrong.parameters()),
      Catch::Contains("golden: tensor 'ae.enc.weight' has shape [4,6,3], expected [4,7,3]"));
  CHECK_THROWS_WITH(ck.tensor("nope"), Catch::Contains("golden: has no tensor 'nope'"));
}

TEST_CASE("the committed golden checkpoint of format 1 still loads and computes the same",
          "[nn][checkpoint]") {
  const auto ck = Checkpoint::load(STRIDER_GOLDEN_CHECKPOINT);
  CHECK(ck.meta["kind"] == "autoencoder");
  Autoencoder<float> ae(kSmall);
  ck.get_parameters(ae.parameters());
  Tensor<float> x(1, 6, 8);
  x.data = ck.values<float>("input", {1, 6, 8});
  const auto want = ck.values<float>("output", {1, 6, 8});
  Rng rng(0);
  const auto& y = ae.decode(ae.encode(x, false, rng), false, rng);
  for (std::size_t i = 0; i < want.size(); ++i) CHECK(y.data[i] == Approx(want[i]).margin(1e-6));
  CHECK(ck.values<double>("train.step")[0] == 3.0);
  // And this build's initialisation still gives the very weights of the golden file.
  const auto fresh = make_golden();
  CHECK(fresh.values<float>("ae.enc.weight") == ck.values<float>("ae.enc.weight"));
}

TEST_CASE("write the golden checkpoint (run by hand only)", "[.generate-golden]") {
  make_golden().save(STRIDER_GOLDEN_CHECKPOINT);
}

TEST_CASE("training resumed from a checkpoint ends with the very weights of an uninterrupted run",
          "[nn][checkpoint]") {
  set_threads(2);
  const AutoencoderConfig cfg{6, 8, 5, 0.25, 0.25, Activation::PReLU, UnpoolMode::RandomSlot};
  auto step = [](Autoencoder<float>& ae, Adam<float>& adam, Rng& rng, const Tensor<float>& x,
                 long long s) {
    auto params = ae.parameters();
    zero_grad(params);
    const Tensor<float> h = ae.encode(x, true, rng);
    Tensor<float> dy, dh(h.batch, h.channels, h.frames);
    masked_mse(ae.decode(h, true, rng), x, {}, &dy);
    ae.backward_decode(dy, &dh);
    ae.backward_encode(dh, nullptr);
    adam.step(params, s);
  };
  Tensor<float> x(4, 6, 16);
  Rng data(9);
  for (auto& v : x.data) v = float(data.normal());

  Autoencoder<float> straight(cfg);
  Rng rng_a(1);
  straight.init(rng_a);
  Adam<float> adam_a;
  for (long long s = 1; s <= 10; ++s) step(straight, adam_a, rng_a, x, s);

  Autoencoder<float> first(cfg);
  Rng rng_b(1);
  first.init(rng_b);
  Adam<float> adam_b;
  for (long long s = 1; s <= 5; ++s) step(first, adam_b, rng_b, x, s);
  Checkpoint ck;
  ck.put_parameters(first.parameters());
  ck.put_optimizer("adam", adam_b, 5);
  // The generator state as raw 64-bit words (stored bit for bit in an f64 tensor).
  ck.put("rng", {4}, reinterpret_cast<const double*>(rng_b.state()));
  const auto path = temp_path("resume.ckpt");
  ck.save(path);

  const auto loaded = Checkpoint::load(path);
  Autoencoder<float> resumed(cfg);
  loaded.get_parameters(resumed.parameters());
  Adam<float> adam_c;
  const long long done = loaded.get_optimizer("adam", adam_c);
  CHECK(done == 5);
  const auto& bits = loaded.tensor("rng").bytes;
  std::uint64_t state[4];
  std::memcpy(state, bits.data(), sizeof state);
  Rng rng_c;
  rng_c.set_state(state);
  for (long long s = done + 1; s <= 10; ++s) step(resumed, adam_c, rng_c, x, s);

  const auto a = straight.parameters(), c = resumed.parameters();
  for (std::size_t i = 0; i < a.size(); ++i) CHECK(a[i]->value == c[i]->value);
  CHECK_THROWS_WITH(loaded.get_optimizer("sgd", adam_c),
                    Catch::Contains("has no optimizer state 'sgd'"));
  set_threads(1);
}

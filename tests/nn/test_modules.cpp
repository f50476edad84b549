#include <catch2/catch.hpp>

#include <cstring>

#include "strider/nn/adam.h"
#include "strider/nn/loss.h"
#include "strider/nn/modules.h"
#include "support/gradcheck.h"

using namespace strider::nn;
using namespace strider::nn::test;

namespace {
std::vector<double> grads_of(const std::vector<Parameter<double>*>& ps, std::size_t i) {
  return ps[i]->grad;
}
}  // namespace

TEST_CASE("composed autoencoder: gradients to every parameter and to the input", "[nn][grad]") {
  for (Activation act : {Activation::PReLU, Activation::ReLU}) {
    for (UnpoolMode unpool : {UnpoolMode::Repeat, UnpoolMode::RandomSlot}) {
      CAPTURE(int(act), int(unpool));
      AutoencoderConfig cfg{5, 6, 3, 0.25, 0.25, act, unpool};
      Autoencoder<double> ae(cfg);
      Rng init(1);
      ae.init(init);
      Rng data(2);
      auto x = random_tensor(2, 5, 8, data);
      const auto r = random_tensor(2, 5, 8, data);
      // Each evaluation draws the same dropout masks and unpooling slots.
      auto run = [&](Tensor<double>* dx) {
        Rng rng(77);
        const auto& h = ae.encode(x, true, rng);
        const Tensor<double> hidden = h;
        const auto& y = ae.decode(hidden, true, rng);
        const double loss = dot(y, r);
        if (dx) {
          Tensor<double> dh(hidden.batch, hidden.channels, hidden.frames);
          ae.backward_decode(r, &dh);
          ae.backward_encode(dh, dx);
        }
        return loss;
      };
      auto params = ae.parameters();
      zero_grad(params);
      Tensor<double> dx(2, 5, 8);
      run(&dx);
      auto loss = [&] { return run(nullptr); };
      for (std::size_t i = 0; i < params.size(); ++i) {
        CAPTURE(params[i]->name);
        CHECK(gradient_error(params[i]->value, grads_of(params, i), loss) < 1e-6);
      }
      CHECK(gradient_error(x.data, dx.data, loss) < 1e-6);
    }
  }
}

TEST_CASE("composed regressor through a frozen decoder: gradients", "[nn][grad]") {
  RegressorConfig rc;
  rc.inputs = 3;
  rc.hidden = 4;
  rc.channels = {5, 6};
  rc.widths = {5, 3, 3};
  rc.activation = Activation::PReLU;
  Regressor<double> reg(rc);
  Autoencoder<double> ae(
      AutoencoderConfig{4, 4, 3, 0.25, 0.25, Activation::PReLU, UnpoolMode::Repeat});
  Rng init(3);
  reg.init(init);
  ae.init(init);
  ae.set_frozen(true);
  Rng data(4);
  auto t = random_tensor(2, 3, 10, data);
  const auto target = random_tensor(2, 4, 10, data);
  auto run = [&](Tensor<double>* dt) {
    Rng rng(5);
    const Tensor<double> h = reg.forward(t, true, rng);
    const auto& y = ae.decode(h, true, rng);
    Tensor<double> dy;
    const double loss = masked_mse(y, target, {}, &dy);
    if (dt) {
      Tensor<double> dh(h.batch, h.channels, h.frames);
      ae.backward_decode(dy, &dh);
      reg.backward(dh, dt);
    }
    return loss;
  };
  auto params = reg.parameters();
  zero_grad(params);
  zero_grad(ae.parameters());
  Tensor<double> dt(2, 3, 10);
  run(&dt);
  for (auto* p : ae.parameters())
    for (double g : p->grad) REQUIRE(g == 0);  // frozen decoder untouched
  auto loss = [&] { return run(nullptr); };
  for (std::size_t i = 0; i < params.size(); ++i) {
    CAPTURE(params[i]->name);
    CHECK(gradient_error(params[i]->value, grads_of(params, i), loss) < 1e-6);
  }
  CHECK(gradient_error(t.data, dt.data, loss) < 1e-6);
}

TEST_CASE("the seed's shapes and parameter counts", "[nn]") {
  Autoencoder<float> ae;
  std::size_t n = 0;
  for (auto* p : ae.parameters()) n += p->size();
  // Holden's 934,729 plus 256 PReLU slopes.
  CHECK(n == 934729 + 256);
  Regressor<float> reg;
  std::size_t m = 0;
  for (auto* p : reg.parameters()) m += p->size();
  CHECK(m == 716928);
  Rng rng(0);
  ae.init(rng);
  reg.init(rng);
  Tensor<float> x(1, 73, 240), t(1, 7, 240);
  CHECK(ae.encode(x, false, rng).channels == 256);
  CHECK(ae.encode(x, false, rng).frames == 120);
  CHECK(reg.forward(t, false, rng).frames == 120);
  CHECK(ae.decode(reg.forward(t, false, rng), false, rng).frames == 240);
}

namespace {
std::vector<float> train_autoencoder(std::uint64_t seed, int steps) {
  Autoencoder<float> ae(
      AutoencoderConfig{8, 16, 5, 0.25, 0.25, Activation::PReLU, UnpoolMode::RandomSlot});
  Rng rng(seed);
  ae.init(rng);
  Tensor<float> x(4, 8, 32), dy;
  for (auto& v : x.data) v = float(rng.normal());
  Adam<float> adam;
  auto params = ae.parameters();
  for (int s = 1; s <= steps; ++s) {
    zero_grad(params);
    const auto& h = ae.encode(x, true, rng);
    const Tensor<float> hidden = h;
    const auto& y = ae.decode(hidden, true, rng);
    masked_mse(y, x, {}, &dy);
    l1_penalty(params, 0.01);
    Tensor<float> dh(hidden.batch, hidden.channels, hidden.frames);
    ae.backward_decode(dy, &dh);
    ae.backward_encode(dh, nullptr);
    adam.step(params, s);
  }
  std::vector<float> all;
  for (auto* p : params) all.insert(all.end(), p->value.begin(), p->value.end());
  return all;
}
}  // namespace

TEST_CASE("the same seed gives bit-identical weights after 20 steps", "[nn]") {
  set_threads(2);
  const auto a = train_autoencoder(42, 20), b = train_autoencoder(42, 20),
             c = train_autoencoder(43, 20);
  REQUIRE(a.size() == b.size());
  CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
  CHECK(std::memcmp(a.data(), c.data(), a.size() * sizeof(float)) != 0);
  set_threads(1);
}

TEST_CASE("the polyphase decoder equals unpool + convolution, forward and backward", "[nn][grad]") {
  for (int width : {25, 3, 4, 7}) {
    CAPTURE(width);
    // Dropout 0 so that training mode (explicit unpool + conv) and inference (polyphase) must
    // agree.
    AutoencoderConfig cfg{5, 6, width, 0.0, 0.0, Activation::PReLU, UnpoolMode::Repeat};
    Autoencoder<double> ae(cfg);
    Rng rng(31);
    ae.init(rng);
    for (auto* p : ae.decoder_parameters())
      for (auto& v : p->value) v = rng.normal();
    const auto h = random_tensor(2, 6, 9, rng);
    const auto r = random_tensor(2, 5, 18, rng);
    const Tensor<double> plain = ae.decode(h, true, rng);  // dropout 0: the explicit path
    zero_grad(ae.parameters());
    Tensor<double> dh_plain(2, 6, 9);
    ae.backward_decode(r, &dh_plain);
    const auto dw_plain = ae.decoder_parameters()[0]->grad,
               db_plain = ae.decoder_parameters()[1]->grad;

    const Tensor<double> fused = ae.decode(h, false, rng);
    for (std::size_t i = 0; i < plain.size(); ++i)
      REQUIRE(fused.data[i] == Approx(plain.data[i]).margin(1e-12));
    zero_grad(ae.parameters());
    Tensor<double> dh_fused(2, 6, 9);
    ae.backward_decode(r, &dh_fused);
    for (std::size_t i = 0; i < dh_plain.size(); ++i)
      REQUIRE(dh_fused.data[i] == Approx(dh_plain.data[i]).margin(1e-12));
    const auto& dw = ae.decoder_parameters()[0]->grad;
    for (std::size_t i = 0; i < dw.size(); ++i) REQUIRE(dw[i] == Approx(dw_plain[i]).margin(1e-12));
    CHECK(ae.decoder_parameters()[1]->grad == db_plain);
  }
}

TEST_CASE("the input's and the hidden units' dropout are separate rates", "[nn]") {
  // Input dropout 0, hidden dropout 0.5: training-mode encoding is the inference encoding, and
  // about half the unpooled hidden units are dropped (the rest doubled), so decoding differs.
  AutoencoderConfig cfg{5, 6, 3, 0.0, 0.5, Activation::PReLU, UnpoolMode::Repeat};
  Autoencoder<double> ae(cfg);
  Rng rng(5);
  ae.init(rng);
  const auto x = random_tensor(2, 5, 8, rng);
  const Tensor<double> trained = ae.encode(x, true, rng);
  const Tensor<double> inferred = ae.encode(x, false, rng);
  CHECK(trained.data == inferred.data);
  const Tensor<double> decoded_train = ae.decode(inferred, true, rng);
  const Tensor<double> decoded = ae.decode(inferred, false, rng);
  double apart = 0;
  for (std::size_t i = 0; i < decoded.data.size(); ++i)
    apart += std::abs(decoded_train.data[i] - decoded.data[i]);
  CHECK(apart > 1e-3);
  // And the other way round: hidden dropout 0 decodes as inference does, input dropout 0.5
  // changes the encoding.
  Autoencoder<double> other(
      AutoencoderConfig{5, 6, 3, 0.5, 0.0, Activation::PReLU, UnpoolMode::Repeat});
  other.init(rng);
  const Tensor<double> h = other.encode(x, false, rng);
  const Tensor<double> a = other.decode(h, true, rng);
  const Tensor<double> b = other.decode(h, false, rng);
  for (std::size_t i = 0; i < a.data.size(); ++i)
    CHECK(a.data[i] == Approx(b.data[i]).margin(1e-12));
  const Tensor<double> h_train = other.encode(x, true, rng);
  double moved = 0;
  for (std::size_t i = 0; i < h.data.size(); ++i) moved += std::abs(h_train.data[i] - h.data[i]);
  CHECK(moved > 1e-3);
}

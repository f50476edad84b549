#include <catch2/catch.hpp>

#include "strider/nn/adam.h"
#include "strider/nn/loss.h"
#include "support/gradcheck.h"

using namespace strider::nn;
using namespace strider::nn::test;

TEST_CASE("masked MSE: value by hand and gradient check", "[nn][grad]") {
  Tensor<double> y(1, 2, 2), target(1, 2, 2);
  y.data = {1, 2, 3, 4};
  target.data = {0, 0, 0, 0};
  // mask keeps frame 0 only: ((1)^2 + (3)^2) / (2 channels * 1 frame) = 5
  CHECK(masked_mse(y, target, {1.0, 0.0}, nullptr) == Approx(5.0));
  CHECK(masked_mse(y, target, {}, nullptr) == Approx(30.0 / 4));
  CHECK(masked_mse(y, target, {0.0, 0.0}, nullptr) == 0.0);

  Rng rng(2);
  auto a = random_tensor(2, 3, 5, rng);
  const auto b = random_tensor(2, 3, 5, rng);
  std::vector<double> mask = {1, 1, 0, 1, 0, 0, 1, 1, 1, 0};
  Tensor<double> dy;
  masked_mse(a, b, mask, &dy);
  CHECK(gradient_error(a.data, dy.data, [&] { return masked_mse(a, b, mask, nullptr); }) < 1e-6);
}

TEST_CASE("L1 penalty: value and gradient", "[nn][grad]") {
  Parameter<double> w("w", {2, 3}), f("f", {2});
  w.value = {0.5, -1.5, 2.0, -0.25, 1.0, 3.0};
  f.value = {1.0, -1.0};
  f.frozen = true;
  const double value = l1_penalty<double>({&w, &f}, 0.1);
  CHECK(value == Approx(0.1 * (8.25 / 6 + 1.0)));
  CHECK(f.grad == std::vector<double>{0, 0});  // frozen: no gradient
  std::vector<double> analytic = w.grad;
  CHECK(gradient_error(w.value, analytic, [&] {
          Parameter<double> g = w;
          return l1_penalty<double>({&g}, 0.1);
        }) < 1e-6);
}

TEST_CASE("Gram style loss and content loss gradient checks", "[nn][grad]") {
  Rng rng(6);
  auto h = random_tensor(2, 4, 7, rng);
  std::vector<double> target(16);
  for (auto& v : target) v = rng.normal();
  Tensor<double> dh(2, 4, 7);
  gram_loss(h, target, 0.01, &dh);
  CHECK(gradient_error(h.data, dh.data, [&] { return gram_loss(h, target, 0.01, nullptr); }) <
        1e-6);

  const auto c = random_tensor(2, 4, 7, rng);
  Tensor<double> dc(2, 4, 7);
  squared_distance(h, c, 0.1, &dc);
  CHECK(gradient_error(h.data, dc.data, [&] { return squared_distance(h, c, 0.1, nullptr); }) <
        1e-6);

  std::vector<double> g;
  Tensor<double> one(1, 2, 2);
  one.data = {1, 2, 3, 4};
  gram(one, g);
  CHECK(g == std::vector<double>{(1 + 4) / 2.0, (3 + 8) / 2.0, (3 + 8) / 2.0, (9 + 16) / 2.0});
}

TEST_CASE("Adam's first three steps against hand-computed values", "[nn]") {
  // p = 1, grads 0.5, -0.25, 1.0, lr 0.1, betas 0.9 / 0.999, eps 1e-8 (values from the formula,
  // worked out separately in double).
  Parameter<double> p("p", {1});
  p.value = {1.0};
  Adam<double> adam(AdamOptions{0.1, 0.9, 0.999, 1e-8});
  const double grads[] = {0.5, -0.25, 1.0};
  const double want[] = {0.900000002, 0.8733662987078463, 0.8075551396770898};
  for (int t = 0; t < 3; ++t) {
    p.grad = {grads[t]};
    adam.step({&p}, t + 1);
    CHECK(p.value[0] == Approx(want[t]).epsilon(1e-14));
  }
  CHECK(adam.moments().at("p").m.size() == 1);
  CHECK_THROWS_AS(adam.step({&p}, 0), std::invalid_argument);
}

TEST_CASE("Adam keys state by name and skips frozen parameters", "[nn]") {
  Parameter<float> a("a", {2}), b("b", {2});
  a.grad = {1, 1};
  b.grad = {1, 1};
  b.frozen = true;
  Adam<float> adam;
  adam.step({&a, &b}, 1);
  CHECK(a.value[0] < 0);
  CHECK(b.value[0] == 0);
  CHECK(adam.moments().count("b") == 0);
  // A copy of the parameter (another address, same name) continues the same moments.
  Parameter<float> a2 = a;
  adam.step({&a2}, 2);
  CHECK(adam.moments().size() == 1);
}

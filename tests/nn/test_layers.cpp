#include <catch2/catch.hpp>

#include "strider/nn/layers.h"
#include "support/gradcheck.h"

using namespace strider::nn;
using namespace strider::nn::test;

namespace {
constexpr double kTolerance = 1e-6;
}

TEST_CASE("Conv1d gradients to weights, bias and input (odd and even widths)", "[nn][grad]") {
  for (int threads : {1, 2}) {
    set_threads(threads);
    for (int width : {1, 3, 4, 5}) {
      CAPTURE(threads, width);
      Rng rng(11);
      Conv1d<double> conv("c", 3, 4, width);
      conv.init(rng);
      for (auto& b : conv.bias.value) b = rng.normal();
      auto x = random_tensor(2, 3, 9, rng);
      Tensor<double> y;
      conv.forward(x, y);
      const auto r = random_tensor(y.batch, y.channels, y.frames, rng);
      Tensor<double> dx(2, 3, 9);
      conv.weight.zero_grad();
      conv.bias.zero_grad();
      conv.backward(x, r, &dx);
      auto loss = [&] {
        Tensor<double> out;
        conv.forward(x, out);
        return dot(out, r);
      };
      CHECK(gradient_error(conv.weight.value, conv.weight.grad, loss) < kTolerance);
      CHECK(gradient_error(conv.bias.value, conv.bias.grad, loss) < kTolerance);
      CHECK(gradient_error(x.data, dx.data, loss) < kTolerance);
    }
  }
  set_threads(1);
}

TEST_CASE("Conv1d computes a same-padded cross-correlation, by hand", "[nn]") {
  Conv1d<double> conv("c", 1, 1, 3);
  conv.weight.value = {1, 2, 3};
  conv.bias.value = {0.5};
  Tensor<double> x(1, 1, 4), y;
  x.data = {1, 10, 100, 1000};
  conv.forward(x, y);
  // y[t] = 1*x[t-1] + 2*x[t] + 3*x[t+1] + 0.5
  CHECK(y.data == std::vector<double>{0 + 2 + 30 + 0.5, 1 + 20 + 300 + 0.5, 10 + 200 + 3000 + 0.5,
                                      100 + 2000 + 0 + 0.5});
}

TEST_CASE("backward accumulates instead of overwriting", "[nn]") {
  Rng rng(5);
  Conv1d<double> conv("c", 2, 2, 3);
  conv.init(rng);
  auto x = random_tensor(1, 2, 6, rng);
  Tensor<double> y;
  conv.forward(x, y);
  const auto r = random_tensor(1, 2, 6, rng);
  Tensor<double> dx(1, 2, 6);
  conv.weight.zero_grad();
  conv.backward(x, r, &dx);
  const auto once_w = conv.weight.grad;
  const auto once_x = dx.data;
  conv.backward(x, r, &dx);
  for (std::size_t i = 0; i < once_w.size(); ++i)
    CHECK(conv.weight.grad[i] == Approx(2 * once_w[i]));
  for (std::size_t i = 0; i < once_x.size(); ++i) CHECK(dx.data[i] == Approx(2 * once_x[i]));
}

TEST_CASE("MaxPool2 sends the gradient to the argmax, by hand", "[nn]") {
  MaxPool2<double> pool;
  Tensor<double> x(1, 2, 4), y;
  x.data = {1, 5, 7, 2, -3, -4, 0, 0};
  pool.forward(x, y);
  CHECK(y.data == std::vector<double>{5, 7, -3, 0});
  Tensor<double> dy(1, 2, 2), dx(1, 2, 4);
  dy.data = {10, 20, 30, 40};
  pool.backward(dy, &dx);
  CHECK(dx.data == std::vector<double>{0, 10, 20, 0, 30, 0, 40, 0});  // a tie goes to the first
}

TEST_CASE("MaxPool2 gradient check", "[nn][grad]") {
  Rng rng(3);
  MaxPool2<double> pool;
  auto x = random_tensor(2, 3, 8, rng);
  Tensor<double> y;
  pool.forward(x, y);
  const auto r = random_tensor(2, 3, 4, rng);
  Tensor<double> dx(2, 3, 8);
  pool.backward(r, &dx);
  CHECK(gradient_error(x.data, dx.data, [&] {
          Tensor<double> o;
          MaxPool2<double> p;
          p.forward(x, o);
          return dot(o, r);
        }) < kTolerance);
}

TEST_CASE("Unpool2 repeats or picks one slot, and sends gradients back from those slots", "[nn]") {
  Rng rng(9);
  Tensor<double> h(1, 1, 3), y;
  h.data = {1, 2, 3};
  Unpool2<double> repeat(UnpoolMode::Repeat);
  repeat.forward(h, y, rng);
  CHECK(y.data == std::vector<double>{1, 1, 2, 2, 3, 3});
  Tensor<double> dy(1, 1, 6), dh(1, 1, 3);
  dy.data = {1, 2, 3, 4, 5, 6};
  repeat.backward(dy, &dh);
  CHECK(dh.data == std::vector<double>{3, 7, 11});

  Unpool2<double> random(UnpoolMode::RandomSlot);
  random.forward(h, y, rng);
  Tensor<double> dr(1, 1, 3);
  random.backward(dy, &dr);
  for (int t = 0; t < 3; ++t) {
    const int slot = y.data[2 * t] != 0 ? 0 : 1;
    CHECK(y.data[2 * t + slot] == h.data[t]);
    CHECK(y.data[2 * t + 1 - slot] == 0);
    CHECK(dr.data[t] == dy.data[2 * t + slot]);
  }
}

TEST_CASE("Unpool2, ReLU, PReLU and Dropout gradient checks", "[nn][grad]") {
  Rng rng(21);
  auto x = random_tensor(2, 3, 6, rng);
  SECTION("Unpool2") {
    for (UnpoolMode mode : {UnpoolMode::Repeat, UnpoolMode::RandomSlot}) {
      Unpool2<double> u(mode);
      Tensor<double> y;
      Rng slots(4);
      u.forward(x, y, slots);
      const auto r = random_tensor(2, 3, 12, rng);
      Tensor<double> dx(2, 3, 6);
      u.backward(r, &dx);
      CHECK(gradient_error(x.data, dx.data, [&] {
              Tensor<double> o;
              Rng s(4);
              Unpool2<double> v(mode);
              v.forward(x, o, s);
              return dot(o, r);
            }) < kTolerance);
    }
  }
  SECTION("ReLU") {
    ReLU<double> relu;
    Tensor<double> y;
    relu.forward(x, y);
    const auto r = random_tensor(2, 3, 6, rng);
    Tensor<double> dx(2, 3, 6);
    relu.backward(x, r, &dx);
    CHECK(gradient_error(x.data, dx.data, [&] {
            Tensor<double> o;
            relu.forward(x, o);
            return dot(o, r);
          }) < kTolerance);
  }
  SECTION("PReLU to input and slopes") {
    PReLU<double> prelu("p", 3);
    prelu.slope.value = {0.1, -0.3, 0.7};
    Tensor<double> y;
    prelu.forward(x, y);
    const auto r = random_tensor(2, 3, 6, rng);
    Tensor<double> dx(2, 3, 6);
    prelu.backward(x, r, &dx);
    auto loss = [&] {
      Tensor<double> o;
      prelu.forward(x, o);
      return dot(o, r);
    };
    CHECK(gradient_error(x.data, dx.data, loss) < kTolerance);
    CHECK(gradient_error(prelu.slope.value, prelu.slope.grad, loss) < kTolerance);
  }
  SECTION("Dropout in training, and identity at inference") {
    Dropout<double> drop(0.25);
    Tensor<double> y;
    Rng masks(8);
    drop.forward(x, y, true, masks);
    int zeros = 0;
    for (std::size_t i = 0; i < y.size(); ++i) {
      if (y.data[i] == 0)
        ++zeros;
      else
        CHECK(y.data[i] == Approx(x.data[i] / 0.75));
    }
    CHECK(zeros > 0);
    const auto r = random_tensor(2, 3, 6, rng);
    Tensor<double> dx(2, 3, 6);
    drop.backward(r, &dx);
    CHECK(gradient_error(x.data, dx.data, [&] {
            Tensor<double> o;
            Rng m(8);
            Dropout<double> d(0.25);
            d.forward(x, o, true, m);
            return dot(o, r);
          }) < kTolerance);
    drop.forward(x, y, false, masks);
    CHECK(y.data == x.data);
  }
}

TEST_CASE("a batch in shards draws the whole batch's dropout and unpooling numbers", "[nn]") {
  // 3 samples of 1 x 3 values (odd: sample 1 starts in the low half of a 64-bit draw), split
  // 1 + 2 and 0 + 3: each part's masks are the whole batch's for its samples, and every part
  // leaves the generator where the whole batch does.
  Tensor<float> x(3, 1, 3);
  for (std::size_t i = 0; i < x.size(); ++i) x.data[i] = float(i + 1);
  Dropout<float> drop(0.5);
  Unpool2<float> unpool(UnpoolMode::RandomSlot);
  auto run = [&](int first, int count, BatchShard shard, Tensor<float>& dropped,
                 Tensor<float>& unpooled) {
    Tensor<float> part(count, 1, 3);
    std::copy(x.sample(first), x.sample(first) + part.size(), part.data.begin());
    Rng rng(11);
    set_batch_shard(shard);
    drop.forward(part, dropped, true, rng);
    unpool.forward(part, unpooled, rng);
    set_batch_shard({});
    return rng.next_u64();
  };
  Tensor<float> whole_d, whole_u, a_d, a_u, b_d, b_u, none_d, none_u;
  const auto after = run(0, 3, {}, whole_d, whole_u);
  CHECK(run(0, 1, {0, 3}, a_d, a_u) == after);
  CHECK(run(1, 2, {1, 3}, b_d, b_u) == after);
  CHECK(run(0, 0, {0, 3}, none_d, none_u) == after);  // an empty part draws too
  CHECK(none_d.size() == 0);
  for (int k = 0; k < 3; ++k) {
    const float* d = k == 0 ? a_d.sample(0) : b_d.sample(k - 1);
    const float* u = k == 0 ? a_u.sample(0) : b_u.sample(k - 1);
    for (int i = 0; i < 3; ++i) CHECK(d[i] == whole_d.sample(k)[i]);
    for (int i = 0; i < 6; ++i) CHECK(u[i] == whole_u.sample(k)[i]);
  }
  // Some values were dropped and some kept (scaled by 2), or the check would prove little.
  int dropped = 0, kept = 0;
  for (float v : whole_d.data) (v == 0 ? dropped : kept) += 1;
  CHECK(dropped > 0);
  CHECK(kept > 0);
  Tensor<float> too_many(3, 1, 3);
  Rng rng(1);
  set_batch_shard({1, 3});
  CHECK_THROWS_AS(drop.forward(too_many, whole_d, true, rng), std::invalid_argument);
  set_batch_shard({});
}

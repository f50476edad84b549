#include "strider/bench/nn.h"

#include "strider/common/timing.h"

#include <Eigen/Core>
#include <algorithm>
#include <chrono>

#include "strider/nn/adam.h"
#include "strider/nn/loss.h"
#include "strider/nn/modules.h"

namespace strider::bench {

using namespace strider::nn;

namespace {

// The median milliseconds of `repeats` runs after `warmup` untimed ones.
template <class F>
double median_ms_warm(int repeats, int warmup, F&& run) {
  return strider::median_ms(repeats, run, warmup);
}

Tensor<float> random_tensor(int b, int c, int f, Rng& rng) {
  Tensor<float> t(b, c, f);
  for (auto& v : t.data) v = float(rng.normal());
  return t;
}

// Multiply-adds of a "same" Conv1d forward pass, times 2 for FLOPs.
double conv_flops(int batch, int in, int out, int width, int frames) {
  return 2.0 * batch * double(out) * in * width * frames;
}

double gemm_gflops(int threads) {
  const int n = 1536;
  Eigen::setNbThreads(threads);
  Eigen::MatrixXf a = Eigen::MatrixXf::Random(n, n), b = Eigen::MatrixXf::Random(n, n), c(n, n);
  const double ms = median_ms_warm(5, 1, [&] { c.noalias() = a * b; });
  Eigen::setNbThreads(1);
  return 2.0 * n * n * double(n) / (ms * 1e6);
}

}  // namespace

NnBench bench_nn(const NnBenchOptions& o) {
  set_threads(o.threads);
  const int D = 73, T = 7, H = 256, N = 240, B = o.batch;
  Rng rng(0);
  Autoencoder<float> ae;
  Regressor<float> reg;
  ae.init(rng);
  reg.init(rng);
  Adam<float> opt_ae, opt_reg;
  const auto X = random_tensor(B, D, N, rng), Tr = random_tensor(B, T, N, rng);
  Tensor<float> dy;
  long long ae_step = 0, reg_step = 0;

  auto ae_params = ae.parameters();
  Tensor<float> dh;  // sized on the first step, reused after: no allocation in a step
  const double ae_ms = median_ms_warm(o.repeats, 3, [&] {
    zero_grad(ae_params);
    const auto& h = ae.encode(X, true, rng);
    const auto& y = ae.decode(h, true, rng);
    masked_mse(y, X, {}, &dy);
    l1_penalty(ae_params, 0.1);
    dh.resize_zero(h.batch, h.channels, h.frames);
    ae.backward_decode(dy, &dh);
    ae.backward_encode(dh, nullptr);
    opt_ae.step(ae_params, ++ae_step);
  });

  auto reg_params = reg.parameters();
  Tensor<float> dh_reg;
  const double reg_ms = median_ms_warm(o.repeats, 3, [&] {
    ae.set_frozen(true);
    zero_grad(reg_params);
    const auto& h = reg.forward(Tr, true, rng);
    const auto& y = ae.decode(h, true, rng);
    masked_mse(y, X, {}, &dy);
    l1_penalty(reg_params, 0.1);
    dh_reg.resize_zero(h.batch, h.channels, h.frames);
    ae.backward_decode(dy, &dh_reg);
    reg.backward(dh_reg, nullptr);
    opt_reg.step(reg_params, ++reg_step);
    ae.set_frozen(false);
  });

  const auto x1 = random_tensor(1, D, N, rng), t1 = random_tensor(1, T, N, rng);
  const double content_ms =
      median_ms_warm(50, 3, [&] { ae.decode(reg.forward(t1, false, rng), false, rng); });
  const double roundtrip_ms =
      median_ms_warm(50, 3, [&] { ae.decode(ae.encode(x1, false, rng), false, rng); });

  auto style_transfer = [&] {
    std::vector<float> gs;
    gram(ae.encode(random_tensor(1, D, N, rng), false, rng), gs);
    const Tensor<float> hc = reg.forward(t1, false, rng);
    ae.set_frozen(true);
    Parameter<float> hv("hidden", {1, H, N / 2});
    hv.value = hc.data;
    Adam<float> opt(AdamOptions{0.1, 0.9, 0.999, 1e-8});
    Tensor<float> h(1, H, N / 2), dh2, dyy, dhv;
    for (int it = 1; it <= o.style_iterations; ++it) {
      h.data = hv.value;
      const auto& y = ae.decode(h, false, rng);
      const auto& h2 = ae.encode(y, false, rng);
      dh2.resize_zero(1, H, N / 2);
      gram_loss(h2, gs, 0.01, &dh2);
      squared_distance(h2, hc, 0.1, &dh2);
      dyy.resize_zero(1, D, N);
      ae.backward_encode(dh2, &dyy);
      dhv.resize_zero(1, H, N / 2);
      ae.backward_decode(dyy, &dhv);
      hv.grad = dhv.data;
      opt.step({&hv}, it);
    }
    h.data = hv.value;
    ae.decode(h, false, rng);
    ae.set_frozen(false);
  };
  const double style_ms = median_ms_warm(3, 1, style_transfer);

  // FLOPs of one training step: forward, plus backward to weights and (but for the first
  // layer) to inputs, each as much as the forward product.
  const double ae_fwd = conv_flops(B, D, H, 25, N) + conv_flops(B, H, D, 25, N);
  const double ae_flops = ae_fwd + conv_flops(B, D, H, 25, N) + 2 * conv_flops(B, H, D, 25, N);
  const double r1 = conv_flops(B, T, 64, 45, N), r2 = conv_flops(B, 64, 128, 25, N),
               r3 = conv_flops(B, 128, H, 15, N), dec = conv_flops(B, H, D, 25, N);
  const double reg_flops =
      (r1 + r2 + r3 + dec) + (r1 + 2 * r2 + 2 * r3) + dec;  // decoder: input grad only
  const double roof = gemm_gflops(o.threads);
  set_threads(o.threads);
  NnBench r;
  r.threads = o.threads;
  r.batch = B;
  r.channels = D;
  r.ae_train_step_ms = ae_ms;
  r.reg_train_step_ms = reg_ms;
  r.content_from_path_ms = content_ms;
  r.ae_roundtrip_ms = roundtrip_ms;
  r.style_transfer_ms = style_ms;
  r.style_iters = o.style_iterations;
  r.gemm_gflops = roof;
  r.ae_train_step_gflop = ae_flops / 1e9;
  r.reg_train_step_gflop = reg_flops / 1e9;
  r.ae_train_gflops = ae_flops / (ae_ms * 1e6);
  r.reg_train_gflops = reg_flops / (reg_ms * 1e6);
  r.ae_train_roofline_share = ae_flops / (ae_ms * 1e6) / roof;
  r.reg_train_roofline_share = reg_flops / (reg_ms * 1e6) / roof;
  return r;
}

nlohmann::ordered_json to_json(const NnBench& b) {
  return {{"threads", b.threads},
          {"batch", b.batch},
          {"channels", b.channels},
          {"ae_train_step_ms", b.ae_train_step_ms},
          {"reg_train_step_ms", b.reg_train_step_ms},
          {"content_from_path_ms", b.content_from_path_ms},
          {"ae_roundtrip_ms", b.ae_roundtrip_ms},
          {"style_transfer_ms", b.style_transfer_ms},
          {"style_iters", b.style_iters},
          {"gemm_gflops", b.gemm_gflops},
          {"ae_train_step_gflop", b.ae_train_step_gflop},
          {"reg_train_step_gflop", b.reg_train_step_gflop},
          {"ae_train_gflops", b.ae_train_gflops},
          {"reg_train_gflops", b.reg_train_gflops},
          {"ae_train_roofline_share", b.ae_train_roofline_share},
          {"reg_train_roofline_share", b.reg_train_roofline_share}};
}

std::string to_text(const NnBench& b) {
  std::string out;
  for (const auto& [key, value] : to_json(b).items()) out += key + " " + value.dump() + "\n";
  return out;
}

}  // namespace strider::bench

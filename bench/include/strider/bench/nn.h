#pragma once
// The network measurements of motion-bench, with the shapes of the PyTorch peer
// (../shared/bench/torch_peer.py): window 240, 73 channels, hidden 256, batch 32.
#include <string>

#include <nlohmann/json.hpp>

namespace strider::bench {

struct NnBenchOptions {
  int threads = 2;
  int batch = 32;
  int style_iterations = 250;
  int repeats = 10;  // timed runs of each step; the median is reported
};

// The figures of bench_nn: milliseconds are medians of one call, GFLOP counts of one training
// step, rates in GFLOP/s.
struct NnBench {
  int threads = 0, batch = 0, channels = 0;
  double ae_train_step_ms = 0;
  double reg_train_step_ms = 0;     // decoder frozen
  double content_from_path_ms = 0;  // regressor + decoder, one clip
  double ae_roundtrip_ms = 0;       // one clip
  double style_transfer_ms = 0;     // style_iters Adam steps on one clip's hidden units
  int style_iters = 0;
  double gemm_gflops = 0;  // Eigen's float product on the same threads: the roofline
  double ae_train_step_gflop = 0, reg_train_step_gflop = 0;
  double ae_train_gflops = 0, reg_train_gflops = 0;
  double ae_train_roofline_share = 0, reg_train_roofline_share = 0;  // of gemm_gflops
};

// The fields as keys, in declaration order.
nlohmann::ordered_json to_json(const NnBench& b);
// One "key value" line per field, in declaration order (motion-bench nn).
std::string to_text(const NnBench& b);

// ae_train_step_ms, reg_train_step_ms (decoder frozen), content_from_path_ms (regressor +
// decoder, one clip), ae_roundtrip_ms (one clip), style_transfer_ms (Adam on the hidden units
// of one clip through decoder and encoder, Gram + content loss), gemm_gflops (Eigen's float
// product on the same threads: the roofline), and the FLOP counts and rates of the training
// steps.
NnBench bench_nn(const NnBenchOptions& options);

}  // namespace strider::bench

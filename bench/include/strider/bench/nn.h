#pragma once
// The network measurements of motion-bench, with the shapes of the PyTorch peer
// (../shared/bench/torch_peer.py): window 240, 73 channels, hidden 256, batch 32.
#include <nlohmann/json.hpp>

namespace strider::bench {

struct NnBenchOptions {
  int threads = 2;
  int batch = 32;
  int style_iterations = 250;
  int repeats = 10;  // timed runs of each step; the median is reported
};

// ae_train_step_ms, reg_train_step_ms (decoder frozen), content_from_path_ms (regressor +
// decoder, one clip), ae_roundtrip_ms (one clip), style_transfer_ms (Adam on the hidden units
// of one clip through decoder and encoder, Gram + content loss), gemm_gflops (Eigen's float
// product on the same threads: the roofline), and the FLOP counts and rates of the training
// steps.
nlohmann::ordered_json bench_nn(const NnBenchOptions& options);

}  // namespace strider::bench

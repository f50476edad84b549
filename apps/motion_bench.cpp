// motion-bench: throughput of strider's kernels on this machine.
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "cli.h"
#include "strider/motion/bench.h"
#include "strider/nn/bench.h"

int main(int argc, char** argv) {
  CLI::App app{"Measure strider's throughput on this machine.", "motion-bench"};
  app.require_subcommand(1);
  const char* env = std::getenv("STRIDER_DATA");
  strider::BvhBenchOptions bvh;
  bvh.data_dir = env ? env : "../shared/data";
  bool json = false;
  auto* bvh_cmd = app.add_subcommand("bvh", "BVH parse throughput against a std::from_chars baseline, "
                                            "and forward kinematics, on one core");
  bvh_cmd->add_option("--data", bvh.data_dir, "Data directory (default: $STRIDER_DATA or ../shared/data)");
  bvh_cmd->add_option("--repeats", bvh.repeats, "Runs per figure; the median is reported")
      ->check(CLI::PositiveNumber);
  bvh_cmd->add_flag("--json", json, "JSON output");
  strider::nn::NnBenchOptions nn;
  auto* nn_cmd = app.add_subcommand("nn", "Training steps, inference and style transfer of the two networks, "
                                          "with the shapes of the PyTorch peer, and the GEMM roofline");
  nn_cmd->add_option("--threads", nn.threads, "Threads (default 2)")->check(CLI::PositiveNumber);
  nn_cmd->add_option("--batch", nn.batch, "Training batch (default 32)")->check(CLI::PositiveNumber);
  nn_cmd->add_option("--iters", nn.style_iterations, "Style-transfer descent steps (default 250)")
      ->check(CLI::PositiveNumber);
  nn_cmd->add_option("--repeats", nn.repeats, "Timed training steps; the median is reported")
      ->check(CLI::PositiveNumber);
  nn_cmd->add_flag("--json", json, "JSON output");
  strider::cli::add_common(app, "motion-bench bvh --json; motion-bench nn --threads 2");
  return strider::cli::run(app, argc, argv, [&] {
    if (nn_cmd->parsed()) {
      const auto r = strider::nn::bench_nn(nn);
      if (json) {
        std::cout << r.dump(2) << '\n';
        return strider::cli::kOk;
      }
      for (const auto& [key, value] : r.items()) std::cout << key << " " << value.dump() << '\n';
      return strider::cli::kOk;
    }
    const auto r = strider::bench_bvh(bvh);
    if (json) {
      std::cout << r.dump(2) << '\n';
      return strider::cli::kOk;
    }
    for (const char* key : {"bandai_locomotion", "cmu_131_01"}) {
      const auto& c = r[key];
      std::printf("%-18s %4d files %7.1f MB  parse %7.1f MB/s  from_chars baseline %7.1f MB/s  "
                  "ratio %.2f  FK %.1f M joint-frames/s\n",
                  key, c["files"].get<int>(), c["megabytes"].get<double>(), c["parse_mb_s"].get<double>(),
                  c["from_chars_baseline_mb_s"].get<double>(), c["parse_to_baseline"].get<double>(),
                  c["fk_joint_frames_per_s"].get<double>() / 1e6);
    }
    return strider::cli::kOk;
  });
}

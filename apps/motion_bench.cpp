// motion-bench: throughput of strider's kernels on this machine.
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "cli.h"
#include "strider/common/parallel.h"
#include "strider/bench/bvh.h"
#include "strider/bench/nn.h"
#include "strider/bench/synth.h"

int main(int argc, char** argv) {
  CLI::App app{"Measure strider's throughput on this machine.", "motion-bench"};
  app.require_subcommand(1);
  const char* env = std::getenv("STRIDER_DATA");
  strider::bench::BvhBenchOptions bvh;
  bvh.data_dir = env ? env : "../shared/data";
  bool json = false;
  auto* bvh_cmd = app.add_subcommand("bvh",
                                     "BVH parse throughput against a std::from_chars baseline, "
                                     "and forward kinematics, on one core");
  bvh_cmd->add_option("--data", bvh.data_dir,
                      "Data directory (default: $STRIDER_DATA or ../shared/data)");
  bvh_cmd->add_option("--repeats", bvh.repeats, "Runs per figure; the median is reported")
      ->check(strider::cli::number_in(1, 1e6));
  bvh_cmd->add_flag("--json", json, "JSON output");
  strider::bench::NnBenchOptions nn;
  auto* nn_cmd =
      app.add_subcommand("nn",
                         "Training steps, inference and style transfer of the two networks, "
                         "with the shapes of the PyTorch peer, and the GEMM roofline");
  nn_cmd->add_option("--threads", nn.threads, "Threads (default 2)")
      ->check(strider::cli::number_in(1, 1e6));
  nn_cmd->add_option("--batch", nn.batch, "Training batch (default 32)")
      ->check(strider::cli::number_in(1, 1e6));
  nn_cmd->add_option("--iters", nn.style_iterations, "Style-transfer descent steps (default 250)")
      ->check(strider::cli::number_in(1, 1e6));
  nn_cmd->add_option("--repeats", nn.repeats, "Timed training steps; the median is reported")
      ->check(strider::cli::number_in(1, 1e6));
  nn_cmd->add_flag("--json", json, "JSON output");
  strider::bench::SynthBenchOptions sb;
  sb.model = strider::cli::default_model();
  sb.profiles_dir = strider::cli::config_dir() + "/skeletons";
  sb.content = bvh.data_dir + "/golden/dataset-2_walk_elderly_001.bvh";
  sb.path = bvh.data_dir + "/golden/dataset-2_walk-turn-left_normal_001.bvh";
  auto* synth_cmd = app.add_subcommand(
      "synth",
      "The seed's Table 2: style, content and constraint times of Holden's "
      "method and the seed's on the same inputs, with their style and path scores");
  synth_cmd->add_option("--model", sb.model, "Model written by motion-train")
      ->capture_default_str();
  synth_cmd->add_option("--content", sb.content, "Content clip (default: the golden elderly walk)");
  synth_cmd->add_option("--path", sb.path,
                        "Path clip (default: the golden normal walk turning left)");
  synth_cmd->add_option("--repeats", sb.repeats, "Runs per method; medians are reported")
      ->check(strider::cli::number_in(1, 1e6))
      ->capture_default_str();
  synth_cmd->add_option("--threads", sb.threads, "Threads")
      ->check(strider::cli::number_in(1, 1e6))
      ->capture_default_str();
  synth_cmd->add_flag("--json", json, "JSON output");
  std::size_t floats = 1650000;
  int allreduce_repeats = 50;
  auto* allreduce_cmd = app.add_subcommand(
      "allreduce",
      "Under mpirun: the median time of one gradient sum over the ranks (MPI_Allreduce)");
  allreduce_cmd
      ->add_option("--floats", floats,
                   "Floats summed (default 1650000: autoencoder + regressor, 6.6 MB)")
      ->check(strider::cli::number_in(1, 1e9));
  allreduce_cmd->add_option("--repeats", allreduce_repeats, "Timed sums; the median is reported")
      ->check(strider::cli::number_in(1, 100000));
  strider::cli::add_common(app,
                           "motion-bench bvh --json; motion-bench nn --threads 2; motion-bench "
                           "synth; mpirun -np 2 motion-bench allreduce");
  return strider::cli::run(app, argc, argv, [&] {
    if (allreduce_cmd->parsed()) {
      const double ms = strider::parallel::sum_ms(floats, allreduce_repeats);
      if (strider::parallel::rank() == 0)
        std::printf(
            "{\"ranks\": %d, \"floats\": %zu, \"megabytes\": %.3f, \"allreduce_ms\": %.4f}\n",
            strider::parallel::size(), floats, double(floats) * 4 / 1e6, ms);
      return strider::cli::kOk;
    }
    if (synth_cmd->parsed()) {
      const auto r = strider::bench::bench_synth(sb);
      if (json) {
        std::cout << r.dump(2) << '\n';
        return strider::cli::kOk;
      }
      std::printf("%-7s %9s %11s %15s %9s %11s %10s %14s %13s %10s\n", "method", "style ms",
                  "content ms", "constraints ms", "total ms", "style iter", "style dist",
                  "(path clip's)", "root path m", "heading °");
      for (const char* m : {"holden", "seed"}) {
        const auto& x = r["methods"][m];
        std::printf("%-7s %9.1f %11.1f %15.1f %9.1f %11d %10.3f %14.3f %13.3f %10.2f\n", m,
                    x["style_ms"].get<double>(), x["content_ms"].get<double>(),
                    x["constraints_ms"].get<double>(), x["total_ms"].get<double>(),
                    x["style_iterations"].get<int>(), x["style_distance"].get<double>(),
                    x["path_clip_style_distance"].get<double>(),
                    x["root_path_error_m"].get<double>(),
                    x["heading_error_median_deg"].get<double>());
      }
      std::printf("seed total / holden total = %.3f (the paper: 16.7 / 29.2 ms = 0.572)\n",
                  r["seed_to_holden_total"].get<double>());
      return strider::cli::kOk;
    }
    if (nn_cmd->parsed()) {
      const auto r = strider::bench::bench_nn(nn);
      if (json) {
        std::cout << r.dump(2) << '\n';
        return strider::cli::kOk;
      }
      for (const auto& [key, value] : r.items()) std::cout << key << " " << value.dump() << '\n';
      return strider::cli::kOk;
    }
    const auto r = strider::bench::bench_bvh(bvh);
    if (json) {
      std::cout << r.dump(2) << '\n';
      return strider::cli::kOk;
    }
    for (const char* key : {"bandai_locomotion", "cmu_131_01"}) {
      const auto& c = r[key];
      std::printf(
          "%-18s %4d files %7.1f MB  parse %7.1f MB/s  from_chars baseline %7.1f MB/s  "
          "ratio %.2f  FK %.1f M joint-frames/s  humanoid mapping %.0f us/file (parse %.0f)\n",
          key, c["files"].get<int>(), c["megabytes"].get<double>(), c["parse_mb_s"].get<double>(),
          c["from_chars_baseline_mb_s"].get<double>(), c["parse_to_baseline"].get<double>(),
          c["fk_joint_frames_per_s"].get<double>() / 1e6, c["humanoid_us_per_file"].get<double>(),
          c["parse_us_per_file"].get<double>());
    }
    return strider::cli::kOk;
  });
}

// motion-bench: throughput of strider's kernels on this machine.
#include <cstdio>
#include <cstdlib>

#include "cli.h"
#include "strider/bench/command.h"

int main(int argc, char** argv) {
  using strider::cli::number_in;
  CLI::App app{"Measure strider's throughput on this machine.", "motion-bench"};
  app.require_subcommand(1);
  const char* env = std::getenv("STRIDER_DATA");
  strider::bench::BenchRequest r;
  r.bvh.data_dir = env ? env : "../shared/data";
  auto* bvh = app.add_subcommand("bvh",
                                 "BVH parse throughput against a std::from_chars baseline, and "
                                 "forward kinematics, on one core");
  bvh->add_option("--data", r.bvh.data_dir,
                  "Data directory (default: $STRIDER_DATA or ../shared/data)");
  bvh->add_option("--repeats", r.bvh.repeats, "Runs per figure; the median is reported")
      ->check(number_in(1, 1e6));
  bvh->add_flag("--json", r.json, "JSON output");
  auto* nn = app.add_subcommand("nn",
                                "Training steps, inference and style transfer of the two "
                                "networks, with the shapes of the PyTorch peer, and the GEMM "
                                "roofline");
  nn->add_option("--threads", r.nn.threads, "Threads (default 2)")->check(number_in(1, 1e6));
  nn->add_option("--batch", r.nn.batch, "Training batch (default 32)")->check(number_in(1, 1e6));
  nn->add_option("--iters", r.nn.style_iterations, "Style-transfer descent steps (default 250)")
      ->check(number_in(1, 1e6));
  nn->add_option("--repeats", r.nn.repeats, "Timed training steps; the median is reported")
      ->check(number_in(1, 1e6));
  nn->add_flag("--json", r.json, "JSON output");
  auto& sb = r.synth;
  sb.model = strider::cli::default_model();
  sb.profiles_dir = strider::cli::config_dir() + "/skeletons";
  sb.content = r.bvh.data_dir + "/golden/dataset-2_walk_elderly_001.bvh";
  sb.path = r.bvh.data_dir + "/golden/dataset-2_walk-turn-left_normal_001.bvh";
  auto* synth = app.add_subcommand("synth",
                                   "The seed's Table 2: style, content and constraint times of "
                                   "Holden's method and the seed's on the same inputs, with their "
                                   "style and path scores");
  synth->add_option("--model", sb.model, "Model written by motion-train")->capture_default_str();
  synth->add_option("--content", sb.content, "Content clip (default: the golden elderly walk)");
  synth->add_option("--path", sb.path, "Path clip (default: the golden normal walk turning left)");
  synth->add_option("--repeats", sb.repeats, "Runs per method; medians are reported")
      ->check(number_in(1, 1e6))
      ->capture_default_str();
  synth->add_option("--threads", sb.threads, "Threads")
      ->check(number_in(1, 1e6))
      ->capture_default_str();
  synth->add_flag("--json", r.json, "JSON output");
  auto* allreduce = app.add_subcommand(
      "allreduce",
      "Under mpirun: the median time of one gradient sum over the ranks (MPI_Allreduce)");
  allreduce
      ->add_option("--floats", r.allreduce.floats,
                   "Floats summed (default 1650000: autoencoder + regressor, 6.6 MB)")
      ->check(number_in(1, 1e9));
  allreduce->add_option("--repeats", r.allreduce.repeats, "Timed sums; the median is reported")
      ->check(number_in(1, 100000));
  strider::cli::add_common(app,
                           "motion-bench bvh --json; motion-bench nn --threads 2; motion-bench "
                           "synth; mpirun -np 2 motion-bench allreduce");
  return strider::cli::run(app, argc, argv, [&] {
    using strider::bench::Benchmark;
    r.benchmark = allreduce->parsed() ? Benchmark::allreduce
                  : synth->parsed()   ? Benchmark::synth
                  : nn->parsed()      ? Benchmark::nn
                                      : Benchmark::bvh;
    std::fputs(strider::bench::bench_command(r).c_str(), stdout);
    return strider::cli::kOk;
  });
}

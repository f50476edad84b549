#pragma once
// What motion-bench does once its command line is parsed: the one benchmark asked for, as a table
// or as JSON. The tool keeps only its options.
#include <cstddef>
#include <string>

#include "strider/bench/bvh.h"
#include "strider/bench/nn.h"
#include "strider/bench/synth.h"

namespace strider::bench {

// The gradient sum over the ranks of an MPI run (motion-bench allreduce).
struct AllreduceOptions {
  std::size_t floats = 1650000;  // autoencoder + regressor, 6.6 MB
  int repeats = 50;              // timed sums; the median is reported
};

enum class Benchmark { bvh, nn, synth, allreduce };

struct BenchRequest {
  Benchmark benchmark = Benchmark::bvh;
  BvhBenchOptions bvh;
  NnBenchOptions nn;
  SynthBenchOptions synth;
  AllreduceOptions allreduce;
  bool json = false;  // JSON (to_json, indented by 2) instead of the table (to_text)
};

// Runs the benchmark `request` names and returns what motion-bench prints on stdout: its JSON or
// its table, ending in a newline. allreduce is collective (every rank calls it) and returns one
// JSON line {"ranks", "floats", "megabytes", "allreduce_ms"} on rank 0, "" on the others.
// Throws what the benchmark throws (missing data, a model that does not load).
std::string bench_command(const BenchRequest& request);

}  // namespace strider::bench

#include "strider/bench/command.h"

#include "strider/common/parallel.h"
#include "text.h"

namespace strider::bench {

namespace {

std::string allreduce(const AllreduceOptions& o) {
  const double ms = parallel::sum_ms(o.floats, o.repeats);
  if (parallel::rank() != 0) return "";
  return printf_text(
      "{\"ranks\": %d, \"floats\": %zu, \"megabytes\": %.3f, \"allreduce_ms\": %.4f}\n",
      parallel::size(), o.floats, double(o.floats) * 4 / 1e6, ms);
}

template <class Result>
std::string shown(const Result& r, bool json) {
  return json ? to_json(r).dump(2) + "\n" : to_text(r);
}

}  // namespace

std::string bench_command(const BenchRequest& r) {
  switch (r.benchmark) {
    case Benchmark::allreduce:
      return allreduce(r.allreduce);
    case Benchmark::synth:
      return shown(bench_synth(r.synth), r.json);
    case Benchmark::nn:
      return shown(bench_nn(r.nn), r.json);
    case Benchmark::bvh:
      break;
  }
  return shown(bench_bvh(r.bvh), r.json);
}

}  // namespace strider::bench

#pragma once
// Wall-clock timing shared by the tools' reports and benchmarks: a stopwatch, named stage times
// with their total, and the median of repeated measurements.
#include <algorithm>
#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace strider {

// Milliseconds of wall-clock time (steady clock) since construction or the last lap().
class Stopwatch {
 public:
  Stopwatch() : start_(Clock::now()) {}
  // Milliseconds since the start or the previous lap; starts the next lap.
  double lap_ms() {
    const auto now = Clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - start_).count();
    start_ = now;
    return ms;
  }
  double elapsed_ms() const {
    return std::chrono::duration<double, std::milli>(Clock::now() - start_).count();
  }
  double elapsed_s() const { return elapsed_ms() / 1000; }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_;
};

// Milliseconds per named stage, in the order they ran.
struct StageTimes {
  std::vector<std::pair<std::string, double>> stages;
  void add(std::string name, double ms) { stages.emplace_back(std::move(name), ms); }
  // The stage's milliseconds, 0 if it did not run.
  double of(const std::string& name) const {
    for (const auto& [n, ms] : stages)
      if (n == name) return ms;
    return 0;
  }
  double total() const {
    double t = 0;
    for (const auto& s : stages) t += s.second;
    return t;
  }
  // {"stage": ms, ..., "total": ms}
  nlohmann::ordered_json to_json() const {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (const auto& [n, ms] : stages) j[n] = ms;
    j["total"] = total();
    return j;
  }
};

// The median of `values` (the mean of the middle two for an even count); 0 for none.
inline double median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : (values[n / 2 - 1] + values[n / 2]) / 2;
}

// The median wall-clock milliseconds of `repeats` calls of `run` (at least one), after `warmup`
// untimed calls.
template <class F>
double median_ms(int repeats, F&& run, int warmup = 0) {
  for (int i = 0; i < warmup; ++i) run();
  std::vector<double> t;
  for (int r = 0; r < std::max(repeats, 1); ++r) {
    Stopwatch watch;
    run();
    t.push_back(watch.elapsed_ms());
  }
  return median(std::move(t));
}

}  // namespace strider

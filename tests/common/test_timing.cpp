// common/timing.h: stage times and their total, the median, and the stopwatch's laps.
#include <catch2/catch.hpp>

#include <chrono>
#include <thread>
#include <vector>

#include "strider/common/timing.h"

using namespace strider;

TEST_CASE("stage times: in the order they ran, a total that is their sum", "[timing]") {
  StageTimes t;
  t.add("parse", 1.5);
  t.add("solve", 4.25);
  t.add("write", 0.25);
  CHECK(t.of("solve") == 4.25);
  CHECK(t.of("never ran") == 0);
  CHECK(t.total() == 6);
  const auto j = t.to_json();
  std::vector<std::string> keys;
  for (const auto& [key, value] : j.items()) keys.push_back(key);
  CHECK(keys == std::vector<std::string>{"parse", "solve", "write", "total"});
  CHECK(j["total"] == 6.0);
  CHECK(StageTimes{}.to_json() == nlohmann::ordered_json{{"total", 0.0}});
}

TEST_CASE("median: the middle value, the mean of the middle two, 0 for none", "[timing]") {
  CHECK(median({}) == 0);
  CHECK(median({3, 1, 2}) == 2);
  CHECK(median({4, 1, 3, 2}) == 2.5);
  CHECK(median({7}) == 7);
}

TEST_CASE("median_ms runs the warm-up calls untimed, then at least one timed call", "[timing]") {
  int calls = 0;
  CHECK(median_ms(
            3, [&] { ++calls; }, 2) >= 0);
  CHECK(calls == 5);
  calls = 0;
  median_ms(0, [&] { ++calls; });
  CHECK(calls == 1);
}

TEST_CASE("a stopwatch's laps follow each other and add up to at most the time elapsed",
          "[timing]") {
  const Stopwatch outer;
  Stopwatch watch;
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const double first = watch.lap_ms();  // sleep_for waits at least as long on the steady clock
  CHECK(first >= 20);
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const double second = watch.lap_ms();
  CHECK(second >= 5);
  CHECK(first + second <= outer.elapsed_ms());
  CHECK(outer.elapsed_s() * 1000 >= first + second);
}

// The timed stepping loop of the benchmarks: both engines of `bench --compare enki` are timed by
// the same code.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>

namespace swarm::cli {

struct TimedSteps {
  int64_t steps = 0;
  double seconds = 0.0;
};

// Calls run(k) (k control steps) in chunks of 50 until `seconds` of wall time have passed, or
// exactly `steps` steps when steps > 0.
template <class Run>
TimedSteps run_timed(double seconds, int64_t steps, Run&& run) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  TimedSteps t;
  while (steps > 0 ? t.steps < steps : t.seconds < seconds) {
    const int64_t chunk = steps > 0 ? std::min<int64_t>(50, steps - t.steps) : 50;
    run(chunk);
    t.steps += chunk;
    t.seconds = std::chrono::duration<double>(clock::now() - t0).count();
  }
  return t;
}

}  // namespace swarm::cli

// `swarmmap bench`: robot-steps per second on the `bench` arena, one thread.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli/args.h"
#include "cli/commands.h"
#include "config/arena_json.h"
#include "swarm/simulation.h"

namespace swarm::cli {

namespace {

struct RunResult {
  double robot_steps_per_s = 0.0;
  int64_t steps = 0;
  double max_penetration_m = 0.0;
  int64_t unresolved = 0;
};

RunResult run_once(const SimulationSpec& spec, double seconds) {
  auto created = Simulation::create(spec, braitenberg_controllers(spec.epuck));
  if (!created.ok()) throw UsageError(to_string(created.problems.front()));
  Simulation& sim = *created.value;
  sim.run(20);  // warm-up: caches, first allocations
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  double elapsed = 0.0;
  int64_t steps = 0;
  while (elapsed < seconds) {
    sim.run(50);
    steps += 50;
    elapsed = std::chrono::duration<double>(clock::now() - t0).count();
  }
  return {spec.robots * steps / elapsed, steps, sim.health().max_penetration_m,
          sim.health().unresolved_contacts};
}

}  // namespace

int bench_main(const std::vector<std::string>& argv) {
  const Args args(argv, {"robots", "rab", "seconds", "runs"}, {"json"});
  const auto counts = args.integer_list("robots", {4, 20, 100}, 1, 400, 16);
  const bool rab = args.on_off("rab", false);
  const double seconds = args.number("seconds", 3.0, 0.01, 600.0);
  const int runs = static_cast<int>(args.integer("runs", 3, 1, 51));
  const bool as_json = args.flag("json");
  auto arena = config::load_arena("bench");
  if (!arena.ok()) throw std::runtime_error("built-in arena 'bench' is broken");

  if (!as_json)
    std::printf(
        "bench arena, Braitenberg, dt 0.1 s, 8 IR, R&B %s, 1 thread, median of %d runs of "
        ">= %g s\n%8s %18s %12s %14s\n",
        rab ? "on" : "off", runs, seconds, "robots", "robot-steps/s", "steps/run",
        "max overlap mm");
  for (int64_t n : counts) {
    SimulationSpec spec;
    spec.arena = arena.value;
    spec.robots = static_cast<int>(n);
    spec.rab.enabled = rab;
    std::vector<RunResult> results;
    for (int r = 0; r < runs; ++r) {
      spec.seed = 1 + static_cast<uint64_t>(r);
      results.push_back(run_once(spec, seconds));
    }
    std::vector<double> rates;
    double max_pen = 0.0;
    int64_t unresolved = 0;
    for (const auto& r : results) {
      rates.push_back(r.robot_steps_per_s);
      max_pen = std::max(max_pen, r.max_penetration_m);
      unresolved += r.unresolved;
    }
    std::vector<double> sorted = rates;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted[sorted.size() / 2];
    if (as_json) {
      nlohmann::json j = {{"robots", n},
                          {"rab", rab},
                          {"robot_steps_per_s", median},
                          {"runs", rates},
                          {"seconds_per_run", seconds},
                          {"steps_per_run", results.front().steps},
                          {"max_overlap_m", max_pen},
                          {"unresolved_contacts", unresolved}};
      std::printf("%s\n", j.dump().c_str());
    } else {
      std::printf("%8lld %18.0f %12lld %14.3f\n", static_cast<long long>(n), median,
                  static_cast<long long>(results.front().steps), max_pen * 1e3);
    }
    std::fflush(stdout);
  }
  return kExitOk;
}

}  // namespace swarm::cli

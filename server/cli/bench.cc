// `swarmmap bench`: robot-steps per second on the `bench` arena, one thread.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli/args.h"
#include "cli/commands.h"
#include "config/arena_json.h"
#include "config/job_json.h"
#include "jobs/generation_loop.h"
#include "jobs/thread_pool_evaluator.h"
#include "swarm/evolution.h"
#include "swarm/mapper.h"
#include "swarm/simulation.h"

namespace swarm::cli {

namespace {

struct RunResult {
  double robot_steps_per_s = 0.0;
  int64_t steps = 0;
  double max_penetration_m = 0.0;
  int64_t unresolved = 0;
};

RunResult run_once(const SimulationSpec& spec, double seconds, bool mapping) {
  auto created = Simulation::create(spec, braitenberg_controllers(spec.epuck));
  if (!created.ok()) throw UsageError(to_string(created.problems.front()));
  Simulation& sim = *created.value;
  std::unique_ptr<SharedMapper> mapper;
  if (mapping) {
    mapper = std::make_unique<SharedMapper>(spec.arena, MappingParams{}, spec.epuck, spec.ir);
    mapper->mark_footprints(sim.poses());
    sim.add_observer(mapper.get());
  }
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

// Generations 0..G-1 of a job on all cores, each timed as the job loop runs it (evaluation,
// breeding, recording the best trial); per generation the median of `runs` evolutions.
int bench_generation(const std::string& job_arg, int runs, int threads, int generations,
                     bool as_json) {
  auto job = config::load_job(job_arg);
  if (!job.ok()) throw UsageError("--generation: " + to_string(job.problems.front()));
  Experiment e = job.value;
  e.generations = std::max(e.generations, generations);
  jobs::ThreadPoolEvaluator evaluator(threads);
  const double robot_steps =
      static_cast<double>(e.ga.population) * e.trials * e.steps * e.sim.robots;
  std::vector<std::vector<double>> times(generations);
  for (int r = 0; r < runs; ++r) {
    Evolution evo(e);
    for (int g = 0; g < generations; ++g)
      times[g].push_back(jobs::run_generation(evo, evaluator)->wall_s);
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  if (!as_json)
    std::printf(
        "'%s': %.0f robot-steps per generation, R&B %s, mapping in evaluation %s, %d threads, "
        "median of %d runs\n%10s %12s %16s\n",
        e.name.c_str(), robot_steps, e.sim.rab.enabled ? "on" : "off",
        fitness_reads_map(e.fitness.kind) ? "on" : "off", evaluator.threads(), runs, "generation",
        "seconds", "robot-steps/s");
  for (int g = 0; g < generations; ++g) {
    const double m = median(times[g]);
    if (as_json) {
      nlohmann::json j = {{"job", e.name},
                          {"generation", g},
                          {"threads", evaluator.threads()},
                          {"generation_s", m},
                          {"runs_s", times[g]},
                          {"robot_steps", robot_steps},
                          {"robot_steps_per_s", robot_steps / m}};
      std::printf("%s\n", j.dump().c_str());
    } else {
      std::printf("%10d %12.3f %16.0f\n", g, m, robot_steps / m);
    }
  }
  return kExitOk;
}

int bench_main(const std::vector<std::string>& argv) {
  const Args args(
      argv, {"robots", "rab", "seconds", "runs", "mapping", "generation", "generations", "threads"},
      {"json"});
  if (args.has("generation"))
    return bench_generation(
        args.str("generation", ""), static_cast<int>(args.integer("runs", 3, 1, 51)),
        static_cast<int>(args.integer("threads", 0, 0, 256)),
        static_cast<int>(args.integer("generations", 1, 1, 1000)), args.flag("json"));
  const bool mapping = args.on_off("mapping", false);
  const auto counts = args.integer_list("robots", {4, 20, 100}, 1, 400, 16);
  const bool rab = args.on_off("rab", false);
  const double seconds = args.number("seconds", 3.0, 0.01, 600.0);
  const int runs = static_cast<int>(args.integer("runs", 3, 1, 51));
  const bool as_json = args.flag("json");
  auto arena = config::load_arena("bench");
  if (!arena.ok()) throw std::runtime_error("built-in arena 'bench' is broken");

  if (!as_json)
    std::printf(
        "bench arena, Braitenberg, dt 0.1 s, 8 IR, R&B %s, mapping %s, 1 thread, median of %d "
        "runs of >= %g s\n%8s %18s %12s %14s\n",
        rab ? "on" : "off", mapping ? "on" : "off", runs, seconds, "robots", "robot-steps/s",
        "steps/run", "max overlap mm");
  for (int64_t n : counts) {
    SimulationSpec spec;
    spec.arena = arena.value;
    spec.robots = static_cast<int>(n);
    spec.rab.enabled = rab;
    std::vector<RunResult> results;
    for (int r = 0; r < runs; ++r) {
      spec.seed = 1 + static_cast<uint64_t>(r);
      results.push_back(run_once(spec, seconds, mapping));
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
                          {"mapping", mapping},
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

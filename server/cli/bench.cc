// `swarmmap bench`: robot-steps per second on the `bench` arena, one thread.
#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "app/args.h"
#include "app/mpi_run.h"
#include "cli/commands.h"
#include "cli/http_load.h"
#include "config/arena_json.h"
#include "config/job_json.h"
#include "enki/enki_workload.h"
#include "enki/timed_steps.h"
#include "jobs/generation_loop.h"
#include "jobs/thread_pool_evaluator.h"
#include "swarm/arena.h"
#include "swarm/controller.h"
#include "swarm/evolution.h"
#include "swarm/mapping.h"
#include "swarm/rng.h"
#include "swarm/simulation.h"

namespace swarm::cli {

namespace {

struct RunResult {
  double robot_steps_per_s = 0.0;
  int64_t steps = 0;
  double max_penetration_m = 0.0;
  int64_t unresolved = 0;
  double mean_speed_m_s = 0.0;          // path length per robot and simulated second
  double contact_steps_fraction = 0.0;  // robot-steps touching something
  double collisions_per_robot_s = 0.0;  // contacts begun
};

// Braitenberg that also reads the map inputs every step (and drives as Braitenberg does): what
// the inputs cost, apart from anything a network does with them.
class MapReadingBraitenberg final : public Controller {
 public:
  MapReadingBraitenberg(const EpuckParams& e, const MapInputsSpec& m) : drive_(e), inputs_(m) {
    values_.resize(m.sectors);
  }
  WheelCommand act(const SensorFrame& f) override {
    inputs_.compute(f, values_.data());
    sink_ += values_[0];
    return drive_.act(f);
  }
  std::unique_ptr<Controller> clone() const override {
    return std::make_unique<MapReadingBraitenberg>(*this);
  }

 private:
  BraitenbergController drive_;
  MapInputs inputs_;
  std::vector<double> values_;
  volatile double sink_ = 0.0;  // (so that the reads are not optimised away)
};

// `steps` > 0: exactly that many timed steps instead of `seconds` of wall time; map_sectors > 0
// (with mapping): the controllers read that many map inputs every step.
RunResult run_once(const SimulationSpec& spec, double seconds, bool mapping, int64_t steps = 0,
                   MapInputsSpec map_inputs = {}) {
  ControllerFactory controllers = braitenberg_controllers(spec.epuck);
  if (map_inputs.sectors > 0)
    controllers = [&](int, uint64_t) {
      return std::make_unique<MapReadingBraitenberg>(spec.epuck, map_inputs);
    };
  auto created = Simulation::create(spec, controllers);
  if (!created.ok()) throw UsageError(to_string(created.problems.front()));
  Simulation& sim = *created.value;
  std::unique_ptr<SharedMapper> mapper;
  if (mapping) {
    mapper = std::make_unique<SharedMapper>(spec.arena, MappingParams{}, spec.epuck, spec.ir);
    mapper->mark_footprints(sim.poses());
    sim.add_observer(mapper.get());
    sim.set_shared_map(mapper.get());
  }
  sim.run(20);  // warm-up: caches, first allocations
  std::vector<RobotStats> before = sim.robot_stats();
  const TimedSteps timed = run_timed(seconds, steps, [&](int64_t k) { sim.run(k); });
  const int64_t done = timed.steps;
  const double elapsed = timed.seconds;
  RunResult r{spec.robots * done / elapsed, done, sim.health().max_penetration_m,
              sim.health().unresolved_contacts};
  double path = 0.0, contact = 0.0, collisions = 0.0;
  for (int i = 0; i < spec.robots; ++i) {
    path += sim.robot_stats()[i].distance_m - before[i].distance_m;
    contact += static_cast<double>(sim.robot_stats()[i].contact_steps - before[i].contact_steps);
    collisions += static_cast<double>(sim.robot_stats()[i].collisions - before[i].collisions);
  }
  const double robot_steps = static_cast<double>(spec.robots) * done;
  r.mean_speed_m_s = path / (robot_steps * spec.physics.control_period_s);
  r.contact_steps_fraction = contact / robot_steps;
  r.collisions_per_robot_s = collisions / (robot_steps * spec.physics.control_period_s);
  return r;
}

// The bench arena tiled nx x ny (no walls between the tiles): the density of the original.
ArenaSpec tiled(const ArenaSpec& a, int nx, int ny) {
  ArenaSpec t = a;
  const double w = a.x_max_m - a.x_min_m, h = a.y_max_m - a.y_min_m;
  t.name = a.name + "_" + std::to_string(nx) + "x" + std::to_string(ny);
  t.x_max_m = a.x_min_m + nx * w;
  t.y_max_m = a.y_min_m + ny * h;
  t.obstacles.clear();
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      for (ObstacleSpec o : a.obstacles) {
        o.center_m = o.center_m + Vec2{i * w, j * h};
        t.obstacles.push_back(o);
      }
  t.spawn = {t.x_min_m, t.x_max_m, t.y_min_m, t.y_max_m, a.spawn.yaw_min_rad, a.spawn.yaw_max_rad};
  return t;
}

// This process's CPU time (all its threads), user and system.
double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

ArenaSpec bench_arena() {
  auto arena = config::load_arena("bench");
  if (!arena.ok()) throw std::runtime_error("built-in arena 'bench' is broken");
  return arena.value;
}

// The bench workload's swarm of n robots, started from the placement of run r (seed 1 + r).
SimulationSpec bench_swarm(const ArenaSpec& bench, int64_t n, int r) {
  SimulationSpec spec;
  spec.arena = n > 250 ? tiled(bench, 5, 2) : bench;
  spec.robots = static_cast<int>(n);
  spec.motors.wheel_noise_fraction = 0.05;  // Enki's e-puck: 5% per wheel
  spec.seed = 1 + static_cast<uint64_t>(r);
  auto start = place_robots(spec.arena, spec.robots, spec.epuck.body_radius_m,
                            derive_seed(spec.seed, {stream_id(Stream::kPlacement)}));
  if (!start.ok()) throw UsageError(to_string(start.problems.front()));
  spec.start_poses = start.value;
  return spec;
}

// Ours and Enki's on the same workload, interleaved run by run in this process, one thread
// each: N = 4, 20, 100 in the bench arena, N = 1000 in the bench arena tiled 5 x 2.
int bench_compare_enki(const std::vector<int64_t>& counts, double seconds, int64_t steps, int runs,
                       bool as_json) {
  if (!enki_available()) {
    std::fprintf(stderr,
                 "bench --compare enki: this swarmmap was built without Enki; install "
                 "libenki-dev (scripts/setup-deps does) and rebuild\n");
    return kExitFailure;
  }
  const ArenaSpec bench = bench_arena();
  if (!as_json)
    std::printf(
        "Braitenberg, dt 0.1 s, IR and wheel noise on, R&B off, 1 thread each, interleaved, "
        "median of %d runs%s\n%6s %10s %14s %14s %7s %12s %12s %9s %9s\n",
        runs, steps > 0 ? "" : (" of >= " + format_double(seconds) + " s").c_str(), "robots",
        "arena", "swarmmap r-s/s", "Enki r-s/s", "ratio", "speed m/s", "Enki m/s", "rays",
        "Enki rays");
  for (int64_t n : counts) {
    std::vector<double> ours, theirs, speed, enki_speed;
    int enki_rays = 0;
    SimulationSpec spec;
    for (int r = 0; r < runs; ++r) {
      spec = bench_swarm(bench, n, r);
      const RunResult a = run_once(spec, seconds, false, steps);
      const EnkiRun b = run_enki(spec.arena, spec.start_poses, seconds, steps);
      ours.push_back(a.robot_steps_per_s);
      theirs.push_back(b.robot_steps_per_s);
      speed.push_back(a.mean_speed_m_s);
      enki_speed.push_back(b.mean_speed_m_s);
      enki_rays = b.rays_per_robot_step;
      if (as_json) {
        nlohmann::json j = {{"robots", n},
                            {"arena", spec.arena.name},
                            {"run", r},
                            {"swarmmap",
                             {{"robot_steps_per_s", a.robot_steps_per_s},
                              {"steps", a.steps},
                              {"mean_speed_m_s", a.mean_speed_m_s},
                              {"rays_per_robot_step", kNumIr},
                              {"contact_steps_fraction", a.contact_steps_fraction},
                              {"collisions_per_robot_s", a.collisions_per_robot_s},
                              {"max_overlap_m", a.max_penetration_m}}},
                            {"enki",
                             {{"robot_steps_per_s", b.robot_steps_per_s},
                              {"steps", b.steps},
                              {"mean_speed_m_s", b.mean_speed_m_s},
                              {"rays_per_robot_step", b.rays_per_robot_step}}},
                            {"ratio", a.robot_steps_per_s / b.robot_steps_per_s}};
        std::printf("%s\n", j.dump().c_str());
        std::fflush(stdout);
      }
    }
    if (!as_json)
      std::printf("%6lld %10s %14.0f %14.0f %6.2fx %12.3f %12.3f %9d %9d\n",
                  static_cast<long long>(n), spec.arena.name.c_str(), median_of(ours),
                  median_of(theirs), median_of(ours) / median_of(theirs), median_of(speed),
                  median_of(enki_speed), kNumIr, enki_rays);
    std::fflush(stdout);
  }
  return kExitOk;
}

}  // namespace

// Generations 0..G-1 of a job, each timed as the job loop runs it (evaluation, breeding,
// recording the best trial); per generation the median of `runs` evolutions. With MPI (`mpi`
// given: rank 0 of an mpirun), also what went over the wire per genome, the coordinator's own
// CPU and rank 0's CPU per generation, and how busy the workers' threads were.
int bench_generation(const std::string& job_arg, int runs, int generations, bool as_json,
                     Evaluator& evaluator, int threads, const std::string& evaluator_text,
                     const app::MpiRun* mpi, double enki_seconds) {
  auto job = config::load_job(job_arg);
  if (!job.ok()) throw UsageError("--generation: " + to_string(job.problems.front()));
  if (enki_seconds > 0 && !enki_available())
    throw UsageError("--compare enki: this swarmmap was built without Enki (libenki-dev)");
  Experiment e = job.value;
  e.generations = std::max(e.generations, generations);
  // a generation's robot-steps: every trial at its own swarm size (a job may draw sizes)
  std::vector<double> robot_steps(generations, 0.0);
  for (int g = 0; g < generations; ++g)
    for (int t = 0; t < e.trials; ++t)
      robot_steps[g] += static_cast<double>(e.ga.population) * e.steps * trial_robots(e, g, t);
  // Enki's robot-steps/s on the bench workload, N = 4, one thread, run after each generation
  // (interleaved, so that both see the same machine)
  const ArenaSpec bench = enki_seconds > 0 ? bench_arena() : ArenaSpec{};
  std::vector<double> enki;
  std::vector<std::vector<double>> times(generations), record(generations);
  std::vector<double> busy, rank0_cpu;  // per timed generation (MPI)
  const mpi::CoordinatorStats before = mpi ? mpi->stats() : mpi::CoordinatorStats{};
  const double cpu_before = process_cpu_s();
  for (int r = 0; r < runs; ++r) {
    Evolution evo(e);
    for (int g = 0; g < generations; ++g) {
      const mpi::CoordinatorStats s0 = mpi ? mpi->stats() : mpi::CoordinatorStats{};
      const double c0 = process_cpu_s();
      const auto result = jobs::run_generation(evo, evaluator);
      const double wall = result->wall_s;
      times[g].push_back(wall);
      record[g].push_back(result->record_s);
      if (mpi) {
        const mpi::CoordinatorStats s1 = mpi->stats();
        busy.push_back((s1.busy_s - s0.busy_s) / (wall * s1.worker_threads));
        rank0_cpu.push_back(process_cpu_s() - c0);
      }
      if (enki_seconds > 0) {
        const SimulationSpec spec = bench_swarm(bench, 4, static_cast<int>(enki.size()) % 5);
        enki.push_back(run_enki(spec.arena, spec.start_poses, enki_seconds, 0).robot_steps_per_s);
      }
    }
  }
  const double enki_rate = enki.empty() ? 0.0 : median_of(enki);
  const int timed = runs * generations;
  nlohmann::json wire;
  if (mpi) {
    const mpi::CoordinatorStats s = mpi->stats();
    const double genomes = std::max<double>(1.0, static_cast<double>(s.genomes - before.genomes));
    wire = {
        {"workers", s.workers},
        {"worker_threads", s.worker_threads},
        {"bytes_sent_per_genome", static_cast<double>(s.bytes_sent - before.bytes_sent) / genomes},
        {"bytes_received_per_genome",
         static_cast<double>(s.bytes_received - before.bytes_received) / genomes},
        {"batches_per_generation", static_cast<double>(s.batches - before.batches) / timed},
        {"coordinator_thread_cpu_s_per_generation", (s.thread_cpu_s - before.thread_cpu_s) / timed},
        {"rank0_cpu_s_per_generation", median_of(rank0_cpu)},
        {"rank0_cpu_s_total", process_cpu_s() - cpu_before},
        {"worker_busy_fraction", median_of(busy)},
        {"worker_eval_s_per_genome", (s.busy_s - before.busy_s) / genomes}};
  }
  if (!as_json) {
    std::printf(
        "'%s': %.0f robot-steps in generation 0, R&B %s, mapping in evaluation %s, %s, median "
        "of %d runs\n",
        e.name.c_str(), robot_steps[0], e.sim.rab.enabled ? "on" : "off",
        reads_map(e) ? "on" : "off", evaluator_text.c_str(), runs);
    if (enki_seconds > 0)
      std::printf(
          "Enki, bench workload, N = 4, 1 thread, after each generation: %.0f "
          "robot-steps/s (median of %zu runs of %s s)\n",
          enki_rate, enki.size(), format_double(enki_seconds).c_str());
    std::printf("%10s %12s %16s %12s%s\n", "generation", "seconds", "robot-steps/s", "recording s",
                enki_seconds > 0 ? "   x Enki N=4" : "");
  }
  std::vector<double> ratios;
  for (int g = 0; g < generations; ++g) {
    const double m = median_of(times[g]);
    const double rate = robot_steps[g] / m;
    if (enki_rate > 0) ratios.push_back(rate / enki_rate);
    if (as_json) {
      nlohmann::json j = {{"job", e.name},
                          {"generation", g},
                          {"threads", threads},
                          {"evaluator", evaluator_text},
                          {"generation_s", m},
                          {"record_s", median_of(record[g])},
                          {"runs_s", times[g]},
                          {"robot_steps", robot_steps[g]},
                          {"robot_steps_per_s", rate}};
      if (mpi) j["mpi"] = wire;
      if (enki_rate > 0) {
        j["enki_n4_robot_steps_per_s"] = enki_rate;
        j["ratio_to_enki_n4"] = rate / enki_rate;
      }
      std::printf("%s\n", j.dump().c_str());
    } else {
      std::printf("%10d %12.3f %16.0f %12.3f", g, m, rate, median_of(record[g]));
      if (enki_rate > 0) std::printf("   %10.2fx", rate / enki_rate);
      std::printf("\n");
    }
  }
  if (!ratios.empty() && !as_json)
    std::printf("median over generations: %.2fx Enki N = 4 on one thread\n", median_of(ratios));
  if (mpi && !as_json)
    std::printf(
        "MPI: %.0f B sent and %.0f B received per genome, %.1f batches per generation; "
        "coordinator thread CPU %.2f ms and rank 0 CPU %.1f ms per generation (median); worker "
        "threads busy %.1f%% (median), %.2f ms per genome\n",
        wire["bytes_sent_per_genome"].get<double>(),
        wire["bytes_received_per_genome"].get<double>(),
        wire["batches_per_generation"].get<double>(),
        1e3 * wire["coordinator_thread_cpu_s_per_generation"].get<double>(),
        1e3 * wire["rank0_cpu_s_per_generation"].get<double>(),
        100 * wire["worker_busy_fraction"].get<double>(),
        1e3 * wire["worker_eval_s_per_genome"].get<double>());
  return kExitOk;
}

int bench_main(const std::vector<std::string>& argv) {
  std::vector<std::string> with_value = {
      "robots",      "rab",         "seconds",  "runs",       "mapping",    "generation",
      "generations", "threads",     "compare",  "steps",      "http",       "rate",
      "paths",       "connections", "sleep-ms", "map-inputs", "map-radius", "simd"};
  with_value.insert(with_value.end(), app::kEvaluatorOptions.begin(), app::kEvaluatorOptions.end());
  const Args args(argv, with_value, {"json"});
  if (args.has("simd")) {
    // the engine's kernels at a narrower level than the CPU's best (every level: same results)
    const std::string want = args.str("simd", "");
    SimdLevel level = SimdLevel::kScalar;
    if (want == "sse2")
      level = SimdLevel::kSse2;
    else if (want == "avx2")
      level = SimdLevel::kAvx2;
    else if (want != "scalar")
      throw UsageError("--simd: scalar, sse2 or avx2");
    if (set_simd_level(level) != level)
      throw UsageError(std::string("--simd: this CPU and build have at most ") +
                       simd_level_name(best_simd_level()));
  }
  // --generation with --evaluator mpi under mpirun: the workers serve rank 0's generations
  app::MpiRun mpi(args);
  if (mpi.mpi() && !args.has("generation"))
    throw UsageError("--evaluator mpi: only with --generation");
  if (args.has("sleep-ms") && !mpi.mpi()) throw UsageError("--sleep-ms: needs --evaluator mpi");
  const int threads = static_cast<int>(args.integer("threads", 0, 0, 256));
  if (mpi.worker()) return mpi.serve(threads, 1e-3 * args.number("sleep-ms", 0.0, 0.0, 600000.0));
  if (args.has("http")) {
    std::vector<std::string> paths;
    const std::string list = args.str("paths", "/healthz");
    for (size_t at = 0; at <= list.size();) {
      const size_t comma = std::min(list.find(',', at), list.size());
      paths.push_back(list.substr(at, comma - at));
      at = comma + 1;
    }
    return bench_http(args.str("http", ""), paths, args.number("rate", 500, 1, 100000),
                      args.number("seconds", 30, 1, 3600),
                      static_cast<int>(args.integer("connections", 8, 1, 1000)), args.flag("json"));
  }
  if (args.has("compare") && args.str("compare", "") != "enki")
    throw UsageError("--compare: only 'enki' is known");
  if (args.has("compare") && !args.has("generation")) {
    return bench_compare_enki(args.integer_list("robots", {4, 20, 100, 1000}, 1, 1000, 16),
                              args.number("seconds", 3.0, 0.01, 600.0),
                              args.integer("steps", 0, 0, 1000000),
                              static_cast<int>(args.integer("runs", 3, 1, 51)), args.flag("json"));
  }
  if (args.has("generation")) {
    const int runs = static_cast<int>(args.integer("runs", 3, 1, 51));
    const int generations = static_cast<int>(args.integer("generations", 1, 1, 1000));
    // with --compare enki: Enki's N = 4 run after each generation lasts --seconds (default 2)
    const double enki_s = args.has("compare") ? args.number("seconds", 2.0, 0.01, 600.0) : 0.0;
    if (mpi.mpi()) {
      auto evaluator = mpi.evaluator(nullptr);
      std::string text = "MPI: " + mpi.describe();
      if (args.has("sleep-ms"))
        text += ", workers sleep " + format_double(args.number("sleep-ms", 0, 0, 600000)) +
                " ms per genome instead of evaluating";
      return bench_generation(args.str("generation", ""), runs, generations, args.flag("json"),
                              *evaluator, mpi.stats().worker_threads, text, &mpi, enki_s);
    }
    jobs::ThreadPoolEvaluator evaluator(threads);
    return bench_generation(args.str("generation", ""), runs, generations, args.flag("json"),
                            evaluator, evaluator.threads(),
                            std::to_string(evaluator.threads()) + " threads", nullptr, enki_s);
  }
  const bool mapping = args.on_off("mapping", false);
  MapInputsSpec map_inputs;
  map_inputs.sectors = static_cast<int>(args.integer("map-inputs", 0, 0, kMaxMapSectors));
  map_inputs.radius_m = args.number("map-radius", map_inputs.radius_m, 0.05, 2.0);
  if (map_inputs.sectors > 0 && !mapping) throw UsageError("--map-inputs: needs --mapping on");
  if (map_inputs.sectors == 1) throw UsageError("--map-inputs: 0 (off) or 2 to 16 sectors");
  const auto counts = args.integer_list("robots", {4, 20, 100}, 1, 400, 16);
  const bool rab = args.on_off("rab", false);
  const double seconds = args.number("seconds", 3.0, 0.01, 600.0);
  const int64_t steps = args.integer("steps", 0, 0, 1000000);
  const int runs = static_cast<int>(args.integer("runs", 3, 1, 51));
  const bool as_json = args.flag("json");
  const ArenaSpec arena = bench_arena();

  if (!as_json)
    std::printf(
        "bench arena, Braitenberg, dt 0.1 s, 8 IR (%s), R&B %s, mapping %s, map inputs %d, 1 "
        "thread, median of %d runs%s\n%8s %18s %12s %14s\n",
        simd_level_name(simd_level()), rab ? "on" : "off", mapping ? "on" : "off",
        map_inputs.sectors, runs,
        steps > 0 ? "" : (" of >= " + format_double(seconds) + " s").c_str(), "robots",
        "robot-steps/s", "steps/run", "max overlap mm");
  for (int64_t n : counts) {
    SimulationSpec spec;
    spec.arena = arena;
    spec.robots = static_cast<int>(n);
    spec.rab.enabled = rab;
    std::vector<RunResult> results;
    for (int r = 0; r < runs; ++r) {
      spec.seed = 1 + static_cast<uint64_t>(r);
      results.push_back(run_once(spec, seconds, mapping, steps, map_inputs));
    }
    std::vector<double> rates;
    double max_pen = 0.0;
    int64_t unresolved = 0;
    for (const auto& r : results) {
      rates.push_back(r.robot_steps_per_s);
      max_pen = std::max(max_pen, r.max_penetration_m);
      unresolved += r.unresolved;
    }
    const double median = median_of(rates);
    if (as_json) {
      nlohmann::json j = {{"robots", n},
                          {"rab", rab},
                          {"mapping", mapping},
                          {"map_inputs", map_inputs.sectors},
                          {"simd", simd_level_name(simd_level())},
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

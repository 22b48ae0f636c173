// Google Benchmark micro-benchmarks of the step's stages on the bench workload, to see where the
// time goes: `build/tests/engine_bench` (add --benchmark_filter=... to pick).
#include <benchmark/benchmark.h>

#include "bullet_world.h"
#include "config/arena_json.h"
#include "swarm/simulation.h"

namespace swarm {
namespace {

std::unique_ptr<Simulation> bench_sim(int robots, bool rab) {
  SimulationSpec spec;
  spec.arena = config::load_arena("bench").value;
  spec.robots = robots;
  spec.rab.enabled = rab;
  spec.seed = 1;
  auto sim = Simulation::create(spec, braitenberg_controllers(spec.epuck));
  sim.value->run(20);  // spread out from the start positions
  return std::move(sim.value);
}

// A whole control step: sense, control, actuate, physics.
void BM_Step(benchmark::State& state) {
  auto sim = bench_sim(static_cast<int>(state.range(0)), state.range(1) != 0);
  for (auto _ : state) sim->step();
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["robot_steps_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * state.range(0)), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Step)->ArgsProduct({{4, 20, 100}, {0, 1}})->ArgNames({"robots", "rab"});

// The sense stage alone: IR rays, table, noise (and R&B when on).
void BM_Sense(benchmark::State& state) {
  auto sim = bench_sim(static_cast<int>(state.range(0)), state.range(1) != 0);
  for (auto _ : state) sim->sense();
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_Sense)->ArgsProduct({{4, 20, 100}, {0, 1}})->ArgNames({"robots", "rab"});

// Bullet contact detection alone, at the poses of a running swarm.
void BM_ContactDetection(benchmark::State& state) {
  auto sim = bench_sim(static_cast<int>(state.range(0)), false);
  const auto& statics = sim->static_geometry();
  BulletWorld world(statics, sim->num_robots(), 0.037, {{-0.7, -0.1}, {0.7, 2.1}});
  std::vector<Vec2> p;
  for (const Pose2& q : sim->poses()) p.push_back(q.position());
  std::vector<Contact> contacts;
  for (auto _ : state) {
    world.detect(p, contacts);
    benchmark::DoNotOptimize(contacts.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_ContactDetection)->Arg(4)->Arg(20)->Arg(100)->ArgName("robots");

// Building a trial's simulation in a floor plan of many boxes (a cluttered `rooms` arena): with
// a model of its own (arg 0) or in one every trial shares (arg 1, as an ExperimentModel does).
void BM_CreateSimulation(benchmark::State& state) {
  SimulationSpec spec;
  RoomsParams rooms;
  rooms.seed = 5;
  rooms.boxes_max = 12;
  spec.arena = generate_rooms(rooms, 0);
  spec.robots = 4;
  const bool shared = state.range(0) != 0;
  const std::shared_ptr<const SimulationModel> model =
      shared ? SimulationModel::create(spec).value : nullptr;
  const ControllerFactory controllers = braitenberg_controllers(spec.epuck);
  for (auto _ : state) {
    ++spec.seed;
    auto sim = Simulation::create(spec, controllers, model);
    benchmark::DoNotOptimize(sim.value.get());
  }
  state.counters["boxes"] = static_cast<double>(static_boxes(spec.arena).size());
}
BENCHMARK(BM_CreateSimulation)->Arg(0)->Arg(1)->ArgName("shared_model");

}  // namespace
}  // namespace swarm

BENCHMARK_MAIN();

// Determinism: the same spec and seed give bit-identical trajectories, on every run and whatever
// runs on other threads; a golden hash catches unintended changes to the physics.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <thread>

#include "swarm/base.h"
#include "swarm/simulation.h"
#include "swarm/trajectory.h"
#include "test_util.h"

namespace swarm {
namespace {

SimulationSpec busy_spec(uint64_t seed) {
  SimulationSpec s;
  s.arena = testing::open_room(0.6);
  s.arena.obstacles = {{"a", {0.2, 0.1}, {0.15, 0.1}, 0.4}, {"b", {-0.3, -0.2}, {0.1, 0.25}, -0.2}};
  s.robots = 12;
  s.seed = seed;
  s.rab.enabled = true;
  s.rab.loss_probability = 0.1;
  s.motors.wheel_noise_fraction = 0.05;
  return s;
}

// Folds every R&B message (sender, noisy range and bearing) into a hash.
struct RabHasher : StepObserver {
  uint64_t h = kFnv1aBasis;
  int64_t messages = 0;
  void mix(const void* p, size_t n) { h = fnv1a(h, p, n); }
  void on_step(const Simulation& sim) override {
    for (const SensorFrame& f : sim.frames())
      for (const RabMessage& m : f.rab) {
        mix(&m.sender, sizeof m.sender);
        mix(&m.range_m, sizeof m.range_m);
        mix(&m.bearing_rad, sizeof m.bearing_rad);
        ++messages;
      }
  }
};

uint64_t run_hash(const SimulationSpec& spec, const ControllerFactory& f, int steps,
                  std::shared_ptr<const SimulationModel> model = nullptr) {
  auto sim = Simulation::create(spec, f, std::move(model));
  EXPECT_TRUE(sim.ok());
  TrajectoryRecorder rec;
  RabHasher rab;
  sim.value->add_observer(&rec);
  sim.value->add_observer(&rab);
  sim.value->run(steps);
  EXPECT_GT(rab.messages, steps);  // R&B really ran
  return rec.hash() ^ (rab.h * 31);
}

TEST(Determinism, SameSeedSameTrajectory) {
  const auto spec = busy_spec(17);
  const auto f = random_walk_controllers(spec.epuck, 0.1);
  const uint64_t a = run_hash(spec, f, 400);
  const uint64_t b = run_hash(spec, f, 400);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, run_hash(busy_spec(18), f, 400));
}

TEST(Determinism, UnaffectedByASimulationOnAnotherThread) {
  const auto spec = busy_spec(5);
  const auto f = braitenberg_controllers(spec.epuck);
  const uint64_t alone = run_hash(spec, f, 400);
  uint64_t other = 0, mine = 0;
  std::thread t(
      [&] { other = run_hash(busy_spec(6), random_walk_controllers(spec.epuck, 0.1), 800); });
  mine = run_hash(spec, f, 400);
  t.join();
  EXPECT_EQ(mine, alone);
  EXPECT_NE(other, 0u);
  // and two copies of the same run in parallel agree
  uint64_t p1 = 0, p2 = 0;
  std::thread t1([&] { p1 = run_hash(spec, f, 400); });
  std::thread t2([&] { p2 = run_hash(spec, f, 400); });
  t1.join();
  t2.join();
  EXPECT_EQ(p1, alone);
  EXPECT_EQ(p2, alone);
}

TEST(Determinism, OneModelSharedByTwoThreadsGivesWhatEachOwnModelGives) {
  // one SimulationModel (boxes, indexes, Bullet's shapes) read by simulations of other seeds,
  // swarm sizes and noise on two threads at once, against each with a model of its own
  auto built = SimulationModel::create(busy_spec(0));
  ASSERT_TRUE(built.ok());
  const std::shared_ptr<const SimulationModel> shared = std::move(built.value);
  std::vector<SimulationSpec> specs;
  for (uint64_t seed = 40; seed < 46; ++seed) {
    SimulationSpec s = busy_spec(seed);
    s.robots = 6 + static_cast<int>(seed % 3) * 10;  // 6, 16, 26 (the grids of a big swarm)
    s.ir.gain = 1.0 + 0.05 * static_cast<double>(seed % 2);
    s.motors.wheel_noise_fraction = 0.02 * static_cast<double>(seed % 4);
    specs.push_back(s);
  }
  const auto f = random_walk_controllers(specs[0].epuck, 0.1);
  std::vector<uint64_t> own, with_shared(specs.size());
  for (const SimulationSpec& s : specs) own.push_back(run_hash(s, f, 300));
  auto half = [&](size_t first) {
    for (size_t k = first; k < specs.size(); k += 2)
      with_shared[k] = run_hash(specs[k], f, 300, shared);
  };
  std::thread a(half, 0), b(half, 1);
  a.join();
  b.join();
  EXPECT_EQ(with_shared, own);
  EXPECT_EQ(shared.use_count(), 1);  // no simulation kept it
}

TEST(Determinism, EverySimdLevelGivesTheSameTrajectory) {
  // the IR kernels of each level this CPU has (ray_lanes.h), over a whole busy run: rotated
  // obstacles, team-mates in each other's rays, R&B
  const SimdLevel was = simd_level();
  const auto spec = busy_spec(36);
  const auto f = random_walk_controllers(spec.epuck, 0.1);
  set_simd_level(best_simd_level());
  const uint64_t best = run_hash(spec, f, 600);
  for (SimdLevel level : {SimdLevel::kScalar, SimdLevel::kSse2}) {
    if (set_simd_level(level) != level) continue;  // (a CPU without SSE2: scalar only)
    EXPECT_EQ(run_hash(spec, f, 600), best)
        << simd_level_name(level) << " against " << simd_level_name(best_simd_level());
  }
  set_simd_level(was);
#if defined(__x86_64__)
  EXPECT_NE(best_simd_level(), SimdLevel::kScalar);  // the comparison compared two paths
#endif
}

TEST(Determinism, GoldenTrajectoryHash) {
  // Update deliberately when the physics, the sensors or the RNG change on purpose; the printed
  // value is the new golden. A change here without such an intent is a regression.
  const auto spec = busy_spec(2026);
  const uint64_t h = run_hash(spec, random_walk_controllers(spec.epuck, 0.1), 300);
  std::printf("golden trajectory hash: 0x%016llx\n", static_cast<unsigned long long>(h));
  EXPECT_EQ(h, 0xf63a2904b4aacd02ULL);
}

}  // namespace
}  // namespace swarm

// Micro-benchmarks of swarmmapd's persistence: what committing a generation costs (statistics,
// best genome and checkpoint in one synchronous SQLite transaction).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>

#include "config/job_json.h"
#include "dds/publisher.h"
#include "dds/subscriber.h"
#include "render/gl_renderer.h"
#include "render/map_scene.h"
#include "store/store.h"
#include "store/trial_record_codec.h"
#include "swarm/evolution.h"

namespace {

// A report generation's best trial recorded once (record_trial: the map, 4 paths of 1000 steps),
// then what the store does with it (encode + deflate) and what the API does on a cache miss
// (inflate + decode).
swarm::TrialRecord report_record() {
  const auto job = swarm::config::load_job("report");
  swarm::Rng rng(1);
  const auto g = swarm::random_population(1, swarm::weight_count(job.value.network), rng);
  return swarm::record_trial(swarm::ExperimentModel(job.value), g[0], 0, 0, 0);
}

void BM_CommitGeneration(benchmark::State& state) {
  const int population = static_cast<int>(state.range(0));
  const auto dir =
      std::filesystem::temp_directory_path() / ("swarmmap_bench_store_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  {
    auto store = swarm::store::Store::open(dir);
    const auto job = store->create_job("bench", "{}", "", 1000000, "t");
    std::vector<swarm::Genome> pop(population, swarm::Genome(43, 0.123456789));
    swarm::store::GenerationRecord g;
    g.best_genes.assign(43, 0.123456789);  // a report genome's genes
    g.metrics_json = std::string(1500, 'm');
    const std::string record =
        state.range(1) ? swarm::store::encode_trial_record(report_record()) : "";
    for (auto _ : state) {
      store->commit_generation(job.id, g, pop, record);
      ++g.generation;
    }
  }
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_CommitGeneration)
    ->Args({100, 0})
    ->Args({100, 1})
    ->Args({1000, 1})
    ->ArgNames({"population", "record"})
    ->Unit(benchmark::kMillisecond);

// Publishing one map (swarmmap/map and rt/swarmmap/map): ROS conversion, serialisation and
// delivery; with_reader 1 adds a matched reader in another participant of this process (local
// delivery; between processes see README.md for the measured latency).
void BM_PublishMap(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  swarm::dds::DdsOptions o;
  o.domain_id = 200 + static_cast<int>(getpid() % 20);
  std::string error;
  auto pub = swarm::dds::Publisher::create(o, error);
  if (!pub) {
    state.SkipWithError(error.c_str());
    return;
  }
  std::unique_ptr<swarm::dds::Subscriber> sub;
  if (state.range(2)) sub = swarm::dds::Subscriber::create(o, swarm::dds::Topic::kMap, error);
  swarm::OccupancyGrid g;
  g.width = w;
  g.height = h;
  g.log_odds.assign(g.size(), 0);
  g.visited.assign(g.size(), 0);
  for (size_t k = 0; k < g.size(); k += 3) g.log_odds[k] = static_cast<int16_t>(k % 7000 - 3500);
  swarm::dds::MapSample m;
  m.job_id = "job-000001";
  m.grid = &g;
  std::vector<swarm::dds::Sample> got;
  for (auto _ : state) {
    pub->publish(m);
    ++m.generation;
    if (sub) {
      got.clear();
      sub->take(0.0, got);
    }
  }
  state.SetLabel(std::to_string(w) + "x" + std::to_string(h));
}
BENCHMARK(BM_PublishMap)
    ->Args({120, 200, 0})
    ->Args({120, 200, 1})
    ->Args({1000, 1000, 0})
    ->Args({1000, 1000, 1})
    ->ArgNames({"w", "h", "with_reader"})
    ->Unit(benchmark::kMillisecond);

void BM_RecordTrialReport(benchmark::State& state) {
  const auto job = swarm::config::load_job("report");
  const swarm::ExperimentModel model(job.value);
  swarm::Rng rng(1);
  const auto g = swarm::random_population(1, swarm::weight_count(job.value.network), rng);
  for (auto _ : state) benchmark::DoNotOptimize(swarm::record_trial(model, g[0], 0, 0, 0));
}
BENCHMARK(BM_RecordTrialReport)->Unit(benchmark::kMillisecond);

void BM_EncodeTrialRecord(benchmark::State& state) {
  const swarm::TrialRecord t = report_record();
  size_t bytes = 0;
  for (auto _ : state) bytes = swarm::store::encode_trial_record(t).size();
  state.SetLabel(std::to_string(bytes) + " bytes");
}
BENCHMARK(BM_EncodeTrialRecord)->Unit(benchmark::kMillisecond);

void BM_DecodeTrialRecord(benchmark::State& state) {
  const std::string bytes = swarm::store::encode_trial_record(report_record());
  for (auto _ : state) benchmark::DoNotOptimize(swarm::store::decode_trial_record(bytes));
}
BENCHMARK(BM_DecodeTrialRecord)->Unit(benchmark::kMillisecond);

// Render + encode of a map image (the report arena's map with 4 trajectories of 1000 steps, the
// overlay and poses), as GET /v1/jobs/{id}/map.png does on a cache miss, without the trial.
void BM_RenderMapPng(benchmark::State& state) {
  const auto job = swarm::config::load_job("report");
  const swarm::TrialRecord t = report_record();
  swarm::render::MapScene scene = swarm::render::map_scene(t.grid);
  scene.arena = job.value.sim.arena;
  scene.has_arena = true;
  swarm::render::set_paths(scene, t.paths);
  std::string error;
  auto gl = swarm::render::GlRenderer::create(error);
  if (!gl) {
    state.SkipWithError(error.c_str());
    return;
  }
  swarm::render::MapImageOptions o;
  o.long_side_px = static_cast<int>(state.range(0));
  size_t bytes = 0;
  for (auto _ : state) bytes = swarm::render::encode_png(gl->map(scene, o)).size();
  state.SetLabel(std::to_string(bytes) + " bytes");
}
BENCHMARK(BM_RenderMapPng)->Arg(512)->Arg(2048)->ArgName("px")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

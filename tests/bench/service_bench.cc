// Micro-benchmarks of swarmmapd's persistence: what committing a generation costs (statistics,
// best genome and checkpoint in one synchronous SQLite transaction).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>

#include "store/store.h"

namespace {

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
    g.best_genome_json = std::string(5000, 'g');  // a report genome file is about 5 KB
    g.metrics_json = std::string(1500, 'm');
    for (auto _ : state) {
      store->commit_generation(job.id, g, pop);
      ++g.generation;
    }
  }
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_CommitGeneration)
    ->Arg(100)
    ->Arg(1000)
    ->ArgName("population")
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

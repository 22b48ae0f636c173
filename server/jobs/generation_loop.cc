#include "jobs/generation_loop.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <optional>
#include <thread>

#include "jobs/thread_pool_evaluator.h"
#include "mcap/run_recorder.h"

namespace swarm::jobs {

void run_in_parallel(const std::vector<std::function<void()>>& tasks) {
  run_on_threads(tasks, 0);
}

void run_on_threads(const std::vector<std::function<void()>>& tasks, int threads) {
  const size_t cores = threads > 0 ? static_cast<size_t>(threads)
                                   : std::max(1u, std::thread::hardware_concurrency());
  const size_t n = std::min<size_t>(tasks.size(), cores);
  std::atomic<size_t> next{0};
  std::vector<std::exception_ptr> errors(tasks.size());
  auto work = [&] {
    for (size_t k; (k = next++) < tasks.size();) {
      try {
        tasks[k]();
      } catch (...) {
        errors[k] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> helpers;
  for (size_t t = 1; t < n; ++t) helpers.emplace_back(work);
  work();
  for (auto& t : helpers) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

namespace {

// The best genome's trial 0 as record_trial() runs it, recorded into a string
struct TrialRecording {
  TrialRecording(const Experiment& e, const GenerationStats& s, const RecordingSettings& r,
                 int64_t map_cells) {
    const int robots = trial_robots(e, s.generation, 0);
    mcap::RecordingOptions o = mcap::bounded_options(
        robots, e.steps, e.sim.physics.control_period_s, map_cells, r.max_poses, r.max_map_cells);
    mcap::Metadata id = r.identity;
    id["generation"] = std::to_string(s.generation);
    id["genome_index"] = std::to_string(s.best_index);
    id["trial"] = "0";
    id["genes"] = mcap::genes_text(s.best_genome);
    recorder.emplace(
        [this](std::string_view b) {
          bytes.append(b);
          return true;
        },
        o, e.steps, std::move(id));
  }
  TrialRecording(const TrialRecording&) = delete;
  std::string bytes;
  std::optional<mcap::RunRecorder> recorder;
};

}  // namespace

std::shared_ptr<const GenerationResult> run_generation(Evolution& evo, Evaluator& evaluator,
                                                       const RecordingSettings& recording) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  GenerationStats stats = evo.step(evaluator);
  const auto t1 = clock::now();
  std::unique_ptr<TrialRecording> rec;
  const Experiment& e = evo.model().experiment();
  const int g = stats.generation;
  if (recording.enabled &&
      (g % std::max(1, recording.every_generations) == 0 || g + 1 == e.generations)) {
    const int arena = trial_arena(e, g, 0);
    const int64_t cells =
        static_cast<int64_t>(make_grid(evo.model().arena(arena), e.mapping.resolution_m).size());
    rec = std::make_unique<TrialRecording>(e, stats, recording, cells);
  }
  auto result = std::make_shared<GenerationResult>(record_generation(
      evo.model(), std::move(stats), run_in_parallel, rec ? &*rec->recorder : nullptr));
  if (rec) {
    rec->recorder->finish();
    result->recording = std::make_shared<const std::string>(std::move(rec->bytes));
  }
  result->record_s = std::chrono::duration<double>(clock::now() - t1).count();
  // the generation's time includes its recording (the best genome's trials again, with maps,
  // each on its own thread: the evaluator's threads, here or on other machines, wait meanwhile)
  result->wall_s = std::chrono::duration<double>(clock::now() - t0).count();
  result->end_unix_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                            std::chrono::system_clock::now().time_since_epoch())
                            .count();
  return result;
}

LoopEnd run_generations(Evolution& evo, Evaluator& evaluator, const std::atomic<bool>& stop,
                        GenerationSink& sink, const RecordingSettings& recording) {
  while (!evo.done()) {
    if (stop.load()) return LoopEnd::kStopped;
    std::shared_ptr<const GenerationResult> result;
    try {
      result = run_generation(evo, evaluator, recording);
    } catch (const EvaluationCancelled&) {
      return LoopEnd::kStopped;
    }
    sink.on_generation(result, evo);
  }
  return LoopEnd::kFinished;
}

}  // namespace swarm::jobs

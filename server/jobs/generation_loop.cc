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

// What the recording of the best genome's trial 0 says it is: the identity given and the
// generation's own
mcap::Metadata trial_identity(const GenerationStats& s, const RecordingSettings& r) {
  mcap::Metadata id = r.identity;
  id["generation"] = std::to_string(s.generation);
  id["genome_index"] = std::to_string(s.best_index);
  id["trial"] = "0";
  id["genes"] = mcap::genes_text(s.best_genome);
  return id;
}

}  // namespace

std::shared_ptr<const GenerationResult> run_generation(Evolution& evo, Evaluator& evaluator,
                                                       const RecordingSettings& recording) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  GenerationStats stats = evo.step(evaluator);
  const auto t1 = clock::now();
  std::optional<mcap::MemoryRecording> rec;
  const Experiment& e = evo.model().experiment();
  const int g = stats.generation;
  if (recording.enabled &&
      (g % std::max(1, recording.every_generations) == 0 || g + 1 == e.generations))
    rec.emplace(mcap::stored_recording_options(), e.steps, trial_identity(stats, recording));
  auto result = std::make_shared<GenerationResult>(record_generation(
      evo.model(), std::move(stats), run_in_parallel, rec ? rec->observer() : nullptr));
  if (rec) result->recording = std::make_shared<const std::string>(rec->finish());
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

#include "jobs/generation_loop.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <thread>

#include "jobs/thread_pool_evaluator.h"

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

std::shared_ptr<const GenerationResult> run_generation(Evolution& evo, Evaluator& evaluator) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  GenerationStats stats = evo.step(evaluator);
  const auto t1 = clock::now();
  auto result = std::make_shared<GenerationResult>(
      record_generation(evo.model(), std::move(stats), run_in_parallel));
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
                        GenerationSink& sink) {
  while (!evo.done()) {
    if (stop.load()) return LoopEnd::kStopped;
    std::shared_ptr<const GenerationResult> result;
    try {
      result = run_generation(evo, evaluator);
    } catch (const EvaluationCancelled&) {
      return LoopEnd::kStopped;
    }
    sink.on_generation(result, evo);
  }
  return LoopEnd::kFinished;
}

}  // namespace swarm::jobs

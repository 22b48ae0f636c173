#include "jobs/generation_loop.h"

#include <chrono>

#include "jobs/thread_pool_evaluator.h"

namespace swarm::jobs {

std::shared_ptr<const GenerationResult> run_generation(Evolution& evo, Evaluator& evaluator) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  GenerationStats stats = evo.step(evaluator);
  auto result =
      std::make_shared<GenerationResult>(record_generation(evo.model(), std::move(stats)));
  // the generation's time includes its recording (the best genome's trials again, with maps:
  // 2-4% of a `report` generation)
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

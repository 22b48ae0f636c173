// The one generation loop, shared by `swarmmap evolve` and swarmmapd: evaluate a generation,
// breed the next, record the best genome's first trial once (GenerationResult), and hand the
// immutable result to a sink. The CLI and the daemon differ only in their sinks (files and a
// console line; the store, the event hub and DDS).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "swarm/evolution.h"

namespace swarm::jobs {

class GenerationSink {
 public:
  virtual ~GenerationSink() = default;
  // After generation `result->stats.generation`; `evo` has bred the next one already (its
  // population is the checkpoint to resume from). Exceptions end the loop and propagate.
  virtual void on_generation(const std::shared_ptr<const GenerationResult>& result,
                             const Evolution& evo) = 0;
};

// A sink that calls f(const GenerationResult&), for a listener written as a lambda.
template <class F>
class CallbackSink final : public GenerationSink {
 public:
  explicit CallbackSink(F f) : f_(std::move(f)) {}
  void on_generation(const std::shared_ptr<const GenerationResult>& r, const Evolution&) override {
    f_(*r);
  }

 private:
  F f_;
};

enum class LoopEnd { kFinished, kStopped };

// Runs tasks on up to one thread per core (the calling one among them); rethrows the first
// task's exception after all have ended. (record_generation()'s TaskRunner.)
void run_in_parallel(const std::vector<std::function<void()>>& tasks);
// The same on up to `threads` threads (0: one per core).
void run_on_threads(const std::vector<std::function<void()>>& tasks, int threads);

// The recorded trial also as an MCAP file (GenerationResult::recording, server/mcap/): off
// unless enabled, thinned as the server stores recordings (mcap::stored_recording_options).
struct RecordingSettings {
  bool enabled = false;
  int every_generations = 1;  // generations 0, k, 2k, ... and the last are recorded
  std::map<std::string, std::string> identity;  // beside the generation's own (its metadata)
};

// One generation: evaluated, bred, recorded and timed. Throws EvaluationCancelled when the
// evaluator was cancelled (the generation is dropped; the population is unchanged).
std::shared_ptr<const GenerationResult> run_generation(Evolution& evo, Evaluator& evaluator,
                                                       const RecordingSettings& recording = {});

// Generations until the job is done (kFinished) or `stop` is raised (kStopped: between two
// generations, or in one through the evaluator's cancel flag, which drops that generation).
LoopEnd run_generations(Evolution& evo, Evaluator& evaluator, const std::atomic<bool>& stop,
                        GenerationSink& sink, const RecordingSettings& recording = {});

}  // namespace swarm::jobs

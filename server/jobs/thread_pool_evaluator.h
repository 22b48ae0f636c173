// Evaluates a generation's genomes on a pool of worker threads (all cores by default).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "swarm/evaluation.h"

namespace swarm::jobs {

// Thrown by evaluate() when its cancel flag was raised: the batch's results are incomplete.
struct EvaluationCancelled : std::runtime_error {
  EvaluationCancelled() : std::runtime_error("evaluation cancelled") {}
};

class ThreadPoolEvaluator final : public Evaluator {
 public:
  // threads = 0: one per hardware thread.
  explicit ThreadPoolEvaluator(int threads = 0);
  ~ThreadPoolEvaluator() override;
  ThreadPoolEvaluator(const ThreadPoolEvaluator&) = delete;
  ThreadPoolEvaluator& operator=(const ThreadPoolEvaluator&) = delete;

  // Genomes are handed out one at a time; each result depends only on its genome's identity,
  // so the output is the same whatever the thread count or the scheduling.
  std::vector<GenomeResult> evaluate(const ExperimentModel& m, int generation,
                                     const std::vector<Genome>& genomes) override;
  int threads() const { return static_cast<int>(workers_.size()); }
  // While *flag is true, workers take no new genome and evaluate() throws EvaluationCancelled
  // (genomes already running finish first). nullptr: never cancelled.
  void set_cancel_flag(const std::atomic<bool>* flag) { cancel_ = flag; }

 private:
  void work();
  bool cancelled() const { return cancel_ && cancel_->load(); }

  std::vector<std::thread> workers_;
  std::mutex mu_;
  std::condition_variable wake_, done_;
  bool stop_ = false;
  // the current batch
  const ExperimentModel* model_ = nullptr;
  const std::vector<Genome>* genomes_ = nullptr;
  std::vector<GenomeResult>* results_ = nullptr;
  int generation_ = 0;
  size_t next_ = 0;
  size_t finished_ = 0;
  uint64_t batch_ = 0;
  const std::atomic<bool>* cancel_ = nullptr;
};

}  // namespace swarm::jobs

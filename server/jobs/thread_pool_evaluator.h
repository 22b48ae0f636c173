// Evaluates a generation's genomes on a pool of worker threads (all cores by default).
#pragma once

#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <thread>
#include <vector>

#include "swarm/evaluation.h"

namespace swarm::jobs {

class ThreadPoolEvaluator final : public Evaluator {
 public:
  // threads = 0: one per hardware thread.
  explicit ThreadPoolEvaluator(int threads = 0);
  ~ThreadPoolEvaluator() override;
  ThreadPoolEvaluator(const ThreadPoolEvaluator&) = delete;
  ThreadPoolEvaluator& operator=(const ThreadPoolEvaluator&) = delete;

  // Genomes are handed out one at a time; each result depends only on its genome's identity,
  // so the output is the same whatever the thread count or the scheduling.
  std::vector<GenomeResult> evaluate(const Experiment& e, int generation,
                                     const std::vector<Genome>& genomes) override;
  int threads() const { return static_cast<int>(workers_.size()); }

 private:
  void work();

  std::vector<std::thread> workers_;
  std::mutex mu_;
  std::condition_variable wake_, done_;
  bool stop_ = false;
  // the current batch
  const Experiment* experiment_ = nullptr;
  const std::vector<Genome>* genomes_ = nullptr;
  std::vector<GenomeResult>* results_ = nullptr;
  int generation_ = 0;
  size_t next_ = 0;
  size_t finished_ = 0;
  uint64_t batch_ = 0;
};

}  // namespace swarm::jobs

// The Evaluator of one job on the MPI workers (through rank 0's shared Coordinator), with the
// thread pool's cancel flag semantics: while the flag is up, evaluate() throws
// jobs::EvaluationCancelled.
#pragma once

#include <atomic>

#include "mpi/coordinator.h"

namespace swarm::mpi {

class MpiEvaluator final : public Evaluator {
 public:
  explicit MpiEvaluator(Coordinator& c, const std::atomic<bool>* cancel = nullptr)
      : c_(c), cancel_(cancel) {}
  std::vector<GenomeResult> evaluate(const ExperimentModel& m, int generation,
                                     const std::vector<Genome>& genomes) override {
    return c_.evaluate(m, generation, genomes, cancel_);
  }
  void set_cancel_flag(const std::atomic<bool>* flag) { cancel_ = flag; }

 private:
  Coordinator& c_;
  const std::atomic<bool>* cancel_;
};

}  // namespace swarm::mpi

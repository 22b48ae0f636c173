#include "jobs/thread_pool_evaluator.h"

namespace swarm::jobs {

ThreadPoolEvaluator::ThreadPoolEvaluator(int threads) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (int t = 0; t < threads; ++t) workers_.emplace_back([this] { work(); });
}

ThreadPoolEvaluator::~ThreadPoolEvaluator() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& w : workers_) w.join();
}

std::vector<GenomeResult> ThreadPoolEvaluator::evaluate(const ExperimentModel& m, int generation,
                                                        const std::vector<Genome>& genomes) {
  std::vector<GenomeResult> results(genomes.size());
  std::unique_lock<std::mutex> lock(mu_);
  model_ = &m;
  genomes_ = &genomes;
  results_ = &results;
  generation_ = generation;
  next_ = 0;
  finished_ = 0;
  ++batch_;
  wake_.notify_all();
  done_.wait(lock, [&] { return finished_ == genomes.size(); });
  genomes_ = nullptr;
  if (cancelled()) throw EvaluationCancelled();
  return results;
}

void ThreadPoolEvaluator::work() {
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || (genomes_ && next_ < genomes_->size()); });
    if (stop_) return;
    if (cancelled()) {
      // skip the rest of the batch; evaluate() reports it
      finished_ += genomes_->size() - next_;
      next_ = genomes_->size();
      if (finished_ == genomes_->size()) done_.notify_all();
      continue;
    }
    const size_t i = next_++;
    const ExperimentModel& m = *model_;
    const Genome& g = (*genomes_)[i];
    const int generation = generation_;
    std::vector<GenomeResult>& results = *results_;
    lock.unlock();
    GenomeResult r = evaluate_genome(m, g, generation, static_cast<int>(i));
    lock.lock();
    results[i] = std::move(r);
    if (++finished_ == genomes_->size()) done_.notify_all();
  }
}

}  // namespace swarm::jobs

#include "mpi/worker.h"

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "config/job_json.h"
#include "mpi/wire.h"

namespace swarm::mpi {

namespace {

using clock = std::chrono::steady_clock;

struct Batch {
  BatchMessage message;
  std::shared_ptr<const ExperimentModel> model;
  ResultsMessage results;
  size_t done = 0;
};

// The worker's evaluation threads: they take genomes from the batches in the order the batches
// came, across batch boundaries (no thread waits for the rest of a batch to finish).
class Pool {
 public:
  Pool(int threads, double sleep_s) : sleep_s_(sleep_s) {
    for (int t = 0; t < threads; ++t) threads_.emplace_back([this] { work(); });
  }
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& t : threads_) t.join();
  }
  void add(std::shared_ptr<Batch> b) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      for (size_t k = 0; k < b->message.genomes.size(); ++k) tasks_.push_back({b, k});
    }
    wake_.notify_all();
  }
  // The batches finished since the last call; waits up to `wait` for one when there are none.
  std::vector<std::shared_ptr<Batch>> finished(std::chrono::microseconds wait) {
    std::unique_lock<std::mutex> lock(mu_);
    if (finished_.empty()) finished_cv_.wait_for(lock, wait);
    return std::exchange(finished_, {});
  }

 private:
  struct Task {
    std::shared_ptr<Batch> batch;
    size_t k;
  };
  void work() {
    std::unique_lock<std::mutex> lock(mu_);
    for (;;) {
      wake_.wait(lock, [&] { return stop_ || !tasks_.empty(); });
      if (stop_) return;
      Task t = std::move(tasks_.front());
      tasks_.pop_front();
      lock.unlock();
      const auto t0 = clock::now();
      const BatchMessage& m = t.batch->message;
      GenomeResult r;
      if (sleep_s_ > 0) {
        std::this_thread::sleep_for(std::chrono::duration<double>(sleep_s_));
        const Experiment& e = t.batch->model->experiment();
        r.trials.resize(e.trials);
        for (TrialResult& tr : r.trials) tr.path_length_m.assign(e.sim.robots, 0.0);
      } else {
        r = evaluate_genome(*t.batch->model, m.genomes[t.k], m.generation, m.indices[t.k]);
      }
      const double s = std::chrono::duration<double>(clock::now() - t0).count();
      lock.lock();
      Batch& b = *t.batch;
      b.results.results[t.k] = std::move(r);
      b.results.eval_s[t.k] = s;
      if (++b.done == m.genomes.size()) {
        finished_.push_back(std::move(t.batch));
        finished_cv_.notify_one();
      }
    }
  }

  const double sleep_s_;
  std::mutex mu_;
  std::condition_variable wake_, finished_cv_;
  std::deque<Task> tasks_;
  std::vector<std::shared_ptr<Batch>> finished_;
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

// The CPUs this process may run on (its affinity mask), at least 1.
int usable_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0)
    return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, CPU_COUNT(&set));
}

}  // namespace

int serve_worker(const Session& session, const WorkerOptions& options) {
  // "all its cores" are the CPUs this process may run on: mpirun binds each rank to one core by
  // default when it starts 2 ranks or fewer, to a socket above that (--bind-to none frees it)
  const int cpus = usable_cpus();
  const int threads = options.threads > 0 ? options.threads : cpus;
  if (threads > cpus)
    std::fprintf(stderr,
                 "swarmmap: MPI worker rank %d: %d threads on %d CPU%s (mpirun binds ranks to "
                 "cores by default): run mpirun with --bind-to none, or give each rank its cores "
                 "with --map-by ppr:1:node:PE=%d\n",
                 session.rank(), threads, cpus, cpus == 1 ? "" : "s", threads);
  std::fprintf(stderr, "swarmmap: MPI worker rank %d of %d on %s, pid %d, %d threads\n",
               session.rank(), session.size(), session.host().c_str(), static_cast<int>(getpid()),
               threads);
  std::fflush(stderr);
  Outbox out;
  out.send(0, kHello, encode(Hello{threads, session.host()}));
  std::map<uint64_t, std::shared_ptr<const ExperimentModel>> specs;
  Pool pool(threads, options.sleep_per_genome_s);
  PollPause pause;
  for (;;) {
    bool busy = false;
    while (auto m = try_receive(0)) {
      busy = true;
      if (m->tag == kStop) {
        // rank 0 receives until every worker has said so: what is in flight can still land
        out.send(0, kStop, "");
        while (!out.progress()) std::this_thread::sleep_for(std::chrono::microseconds(200));
        return 0;  // (the pool drops the genomes it has not started)
      }
      if (m->tag == kSpec) {
        auto spec = decode_spec(m->bytes);
        if (!spec) Session::abort("a malformed job spec message from rank 0");
        auto job = config::read_stored_job(spec->spec_json);
        if (!job.ok())
          Session::abort("the job spec from rank 0 cannot be read here (" +
                         to_string(job.problems.front()) +
                         "): are the same swarmmap binaries on every node?");
        specs[spec->spec_id] = std::make_shared<const ExperimentModel>(job.value);
        if (spec->forget_id) specs.erase(spec->forget_id);
      } else if (m->tag == kBatch) {
        auto batch = std::make_shared<Batch>();
        auto decoded = decode_batch(m->bytes);
        if (!decoded) Session::abort("a malformed batch message from rank 0");
        batch->message = std::move(*decoded);
        auto it = specs.find(batch->message.spec_id);
        if (it == specs.end())
          Session::abort("a batch for spec " + std::to_string(batch->message.spec_id) +
                         " that rank 0 never sent");
        batch->model = it->second;
        const size_t genes = static_cast<size_t>(weight_count(it->second->experiment().network));
        for (const Genome& g : batch->message.genomes)
          if (g.size() != genes)
            Session::abort("a genome of " + std::to_string(g.size()) + " genes for a network of " +
                           std::to_string(genes) + " weights");
        batch->results.batch_id = batch->message.batch_id;
        batch->results.indices = batch->message.indices;
        batch->results.results.resize(batch->message.genomes.size());
        batch->results.eval_s.resize(batch->message.genomes.size());
        if (batch->message.genomes.empty()) {
          out.send(0, kResults, encode(batch->results));
          continue;
        }
        pool.add(std::move(batch));
      } else {
        Session::abort("an unknown message (tag " + std::to_string(m->tag) + ") from rank 0");
      }
    }
    for (const auto& b : pool.finished(busy ? std::chrono::microseconds(0) : pause.next(false))) {
      busy = true;
      for (double s : b->results.eval_s) pause.observe(s);
      out.send(0, kResults, encode(b->results));
    }
    out.progress();
    if (busy) pause.next(true);
  }
}

}  // namespace swarm::mpi

#include "mpi/coordinator.h"

#include <pthread.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "config/job_json.h"
#include "jobs/thread_pool_evaluator.h"
#include "mpi/wire.h"

namespace swarm::mpi {

namespace {

constexpr size_t kWorkerSpecs = 8;  // job specs a worker holds at once
constexpr size_t kKeptSpecs = 128;  // spec texts rank 0 keeps to send again
using std::chrono::microseconds;

double thread_cpu_s(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

struct Coordinator::Request {
  uint64_t spec_id = 0;
  int generation = 0;
  const std::vector<Genome>* genomes = nullptr;  // read only while it is being handed out
  size_t count = 0;
  size_t next = 0;      // genomes handed out
  size_t answered = 0;  // results back
  std::vector<GenomeResult> results;
  const std::atomic<bool>* cancel = nullptr;
  bool cancelled = false;
  bool finished() const { return answered == count; }
};

Coordinator::Coordinator(Session& session, CoordinatorOptions options)
    : session_(session), options_(options) {
  if (session.rank() != 0) throw std::runtime_error("the MPI coordinator runs on rank 0");
  if (session.size() < 2)
    throw std::runtime_error(
        "--evaluator mpi: no worker ranks (run it under mpirun -np K with K >= 2: rank 0 "
        "coordinates, ranks 1..K-1 evaluate)");
  workers_.resize(session.size() - 1);
  hosts_.resize(workers_.size());
  for (size_t said = 0; said < workers_.size();) {
    auto m = try_receive();
    if (!m) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    auto hello = decode_hello(m->bytes);
    if (m->tag != kHello || !hello)
      Session::abort("rank " + std::to_string(m->source) + " sent something else than its hello");
    Worker& w = workers_[m->source - 1];
    w.rank = m->source;
    w.threads = hello->threads;
    hosts_[m->source - 1] = hello->host;
    total_threads_ += w.threads;
    ++said;
  }
  stats_.workers = static_cast<int>(workers_.size());
  stats_.worker_threads = total_threads_;
  thread_ = std::thread([this] { loop(); });
}

Coordinator::~Coordinator() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

std::vector<GenomeResult> Coordinator::evaluate(const ExperimentModel& m, int generation,
                                                const std::vector<Genome>& genomes,
                                                const std::atomic<bool>* cancel) {
  if (genomes.empty()) return {};
  // (compact JSON of the resolved spec: its doubles round-trip exactly)
  const std::string spec = config::job_to_json(m.experiment()).dump();
  auto r = std::make_shared<Request>();
  r->generation = generation;
  r->genomes = &genomes;
  r->count = genomes.size();
  r->results.resize(genomes.size());
  r->cancel = cancel;
  std::unique_lock<std::mutex> lock(mu_);
  r->spec_id = spec_id(spec);
  requests_.push_back(r);
  wake_.notify_all();
  done_.wait(lock, [&] { return r->cancelled || r->finished(); });
  if (r->cancelled) throw jobs::EvaluationCancelled();
  return std::move(r->results);
}

CoordinatorStats Coordinator::stats() const {
  std::lock_guard<std::mutex> lock(mu_);
  return stats_;
}

uint64_t Coordinator::spec_id(const std::string& spec_json) {
  auto it = spec_ids_.find(spec_json);
  if (it != spec_ids_.end()) return it->second;
  const uint64_t id = next_spec_++;
  spec_ids_.emplace(spec_json, id);
  specs_.emplace(id, spec_json);
  // forget the oldest texts no waiting request uses
  for (auto old = specs_.begin(); specs_.size() > kKeptSpecs && old != specs_.end();) {
    const bool used = std::any_of(requests_.begin(), requests_.end(),
                                  [&](const auto& q) { return q->spec_id == old->first; });
    if (used || old->first == id) {
      ++old;
      continue;
    }
    spec_ids_.erase(old->second);
    old = specs_.erase(old);
  }
  return id;
}

void Coordinator::send_spec_if_needed(Worker& w, uint64_t id) {
  auto held = std::find(w.specs.begin(), w.specs.end(), id);
  if (held != w.specs.end()) {
    w.specs.erase(held);
    w.specs.push_front(id);
    return;
  }
  SpecMessage m;
  m.spec_id = id;
  m.spec_json = specs_.at(id);
  if (w.specs.size() >= kWorkerSpecs) {
    m.forget_id = w.specs.back();
    w.specs.pop_back();
  }
  w.specs.push_front(id);
  std::string bytes = encode(m);
  stats_.bytes_sent += bytes.size();
  ++stats_.specs_sent;
  out_.send(w.rank, kSpec, std::move(bytes));
}

void Coordinator::loop() {
  clockid_t cpu_clock{};
  pthread_getcpuclockid(pthread_self(), &cpu_clock);
  std::unique_lock<std::mutex> lock(mu_);
  while (!stop_) {
    lock.unlock();
    bool busy = receive();
    lock.lock();
    busy = drop_cancelled() || busy;
    busy = dispatch() || busy;
    out_.progress();
    stats_.thread_cpu_s = thread_cpu_s(cpu_clock);
    const auto pause = pause_.next(busy);
    if (busy) continue;
    if (requests_.empty() && in_flight_.empty())
      wake_.wait(lock, [&] { return stop_ || !requests_.empty(); });
    else
      wake_.wait_for(lock, pause);
  }
  // stop: a request still waiting (its evaluator outlived the coordinator) ends as cancelled;
  // every worker replies to kStop with its last message; results in flight are dropped
  for (auto& r : requests_) r->cancelled = true;
  requests_.clear();
  done_.notify_all();
  for (const Worker& w : workers_) out_.send(w.rank, kStop, "");
  lock.unlock();
  // (bounded: a worker that died never replies, and mpirun is then ending the run anyway)
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  size_t replied = 0;
  while (replied < workers_.size() && std::chrono::steady_clock::now() < until) {
    if (auto m = try_receive())
      replied += m->tag == kStop;
    else
      std::this_thread::sleep_for(microseconds(200));
    out_.progress();
  }
  while (!out_.progress() && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(microseconds(200));
  if (replied < workers_.size())
    std::fprintf(stderr,
                 "swarmmap mpi rank 0: %zu of %zu worker ranks did not answer the stop within "
                 "10 s\n",
                 workers_.size() - replied, workers_.size());
}

bool Coordinator::receive() {
  bool any = false;
  while (auto m = try_receive()) {
    any = true;
    auto res = m->tag == kResults ? decode_results(m->bytes) : std::nullopt;
    if (!res)
      Session::abort("rank 0: a malformed message (tag " + std::to_string(m->tag) + ") from rank " +
                     std::to_string(m->source));
    std::lock_guard<std::mutex> lock(mu_);
    stats_.bytes_received += m->bytes.size();
    auto it = in_flight_.find(res->batch_id);
    if (it == in_flight_.end() || workers_[it->second.worker].rank != m->source)
      Session::abort("rank 0: results for a batch rank " + std::to_string(m->source) +
                     " was not given");
    const InFlight& sent = it->second;
    const size_t n = res->results.size();
    bool as_sent = n == sent.count;
    for (size_t k = 0; as_sent && k < n; ++k)
      as_sent = static_cast<size_t>(res->indices[k]) == sent.first + k;
    if (!as_sent)
      Session::abort("rank 0: rank " + std::to_string(m->source) +
                     " answered a batch with other genomes than it was sent");
    Worker& w = workers_[sent.worker];
    Request& r = *sent.request;
    w.outstanding -= static_cast<int>(n);
    stats_.genomes += n;
    ++stats_.batches;
    for (double s : res->eval_s) {
      stats_.busy_s += s;
      pause_.observe(s);
    }
    if (!r.cancelled) {
      for (size_t k = 0; k < n; ++k) r.results[sent.first + k] = std::move(res->results[k]);
      r.answered += n;
      if (r.finished()) {
        requests_.erase(std::find(requests_.begin(), requests_.end(), sent.request));
        done_.notify_all();
      }
    }
    in_flight_.erase(it);
  }
  return any;
}

bool Coordinator::drop_cancelled() {
  bool any = false;
  for (auto it = requests_.begin(); it != requests_.end();) {
    Request& r = **it;
    if (r.cancel && r.cancel->load()) {
      r.cancelled = true;
      r.genomes = nullptr;
      it = requests_.erase(it);
      any = true;
    } else {
      ++it;
    }
  }
  if (any) done_.notify_all();
  return any;
}

bool Coordinator::dispatch() {
  bool any = false;
  size_t turn = 0;  // the request to take from, in turns (jobs share the workers)
  for (size_t n = 0; n < workers_.size(); ++n) {
    const size_t wi = (next_worker_ + n) % workers_.size();
    Worker& w = workers_[wi];
    const int cap = options_.max_batch > 0 ? options_.max_batch : w.threads;
    // a genome for each thread and one batch more, queued behind them
    const int hold = w.threads + cap;
    for (;;) {
      if (w.outstanding >= hold) break;
      // the next request with genomes left to hand out
      std::shared_ptr<Request> r;
      for (size_t k = 0; k < requests_.size() && !r; ++k) {
        auto& q = requests_[(turn + k) % requests_.size()];
        if (q->next < q->count) {
          r = q;
          turn = (turn + k + 1) % requests_.size();
        }
      }
      if (!r) break;
      const size_t left = r->count - r->next;
      const auto share = static_cast<size_t>(std::ceil(
          static_cast<double>(left) * w.threads / (2.0 * static_cast<double>(total_threads_))));
      const size_t size = std::min({left, static_cast<size_t>(cap), std::max<size_t>(1, share),
                                    static_cast<size_t>(hold - w.outstanding)});
      BatchMessage b;
      b.batch_id = next_batch_++;
      b.spec_id = r->spec_id;
      b.generation = r->generation;
      for (size_t k = 0; k < size; ++k) {
        b.indices.push_back(static_cast<int>(r->next + k));
        b.genomes.push_back((*r->genomes)[r->next + k]);
      }
      send_spec_if_needed(w, r->spec_id);
      std::string bytes = encode(b);
      stats_.bytes_sent += bytes.size();
      out_.send(w.rank, kBatch, std::move(bytes));
      in_flight_[b.batch_id] = {r, wi, r->next, size};
      w.outstanding += static_cast<int>(size);
      r->next += size;
      any = true;
    }
  }
  next_worker_ = (next_worker_ + 1) % workers_.size();
  return any;
}

}  // namespace swarm::mpi

#include "service/job_manager.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "config/genome_json.h"
#include "config/job_json.h"
#include "jobs/generation_loop.h"
#include "jobs/results.h"
#include "jobs/thread_pool_evaluator.h"
#include "service/log.h"
#include "store/trial_record_codec.h"
#include "swarm/evolution.h"

namespace swarm::service {

using jobs::archive_metrics_json;
using jobs::front_json;
using jobs::GenerationSink;
using jobs::genome_metrics_json;
using jobs::LoopEnd;
using jobs::run_generations;
using jobs::ThreadPoolEvaluator;
using jobs::validation_candidates_json;
using store::JobAction;
using store::JobRecord;
using store::JobState;

namespace {
JobManagerOptions resolved(JobManagerOptions o) {
  if (o.workers <= 0)
    o.workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // (a thread pool's workers are split between the running jobs; an evaluator from a factory,
  // MPI's, shares its workers instead)
  o.max_running_jobs =
      std::max(1, o.evaluator ? o.max_running_jobs : std::min(o.max_running_jobs, o.workers));
  return o;
}
}  // namespace

JobManager::JobManager(store::Store& store, EventHub& hub, JobManagerOptions options)
    : store_(store),
      hub_(hub),
      options_(resolved(std::move(options))),
      queue_(options_.max_running_jobs, "job") {
  const int n = queue_.slots();
  for (int r = 0; r < n; ++r) {
    Slot& slot = queue_.slot(r);
    // the workers split as evenly as they go; the first slots get the remainder
    const int threads = options_.workers / n + (r < options_.workers % n ? 1 : 0);
    if (options_.evaluator) {
      evaluators_.push_back(options_.evaluator(threads, &slot.interrupt));
    } else {
      auto evaluator = std::make_unique<ThreadPoolEvaluator>(threads);
      evaluator->set_cancel_flag(&slot.interrupt);
      evaluators_.push_back(std::move(evaluator));
    }
  }
}

JobManager::~JobManager() {
  stop();
}

void JobManager::start() {
  // jobs that were running when the last process ended come first, then the queue
  std::vector<std::string> first;
  for (JobState s : {JobState::kRunning, JobState::kQueued})
    for (int64_t after = 0;;) {
      auto page = store_.jobs(after, 1000, s);
      for (const JobRecord& j : page.records) first.push_back(j.id);
      if (!page.more) break;
      after = page.last_key;
    }
  queue_.start(
      first,
      [this](Slot& slot, const std::string& id) {
        try {
          run_job(slot, id);
        } catch (const store::DataLoss& e) {
          // its record was damaged under the running server: it is not run, and reads of it
          // answer DATA_LOSS (the slot goes on with the next job)
          log_event("job_not_run", id, {{"reason", e.what()}});
        }
      },
      [this](const std::string& id) {
        hub_.notify(id);
        tell_state(id);
      });
}

void JobManager::stop() {
  queue_.stop();
}

void JobManager::tell_state(const std::string& id) {
  if (listeners_.empty()) return;
  if (auto j = store_.job(id))
    for (JobListener* l : listeners_) l->on_job_state(*j);
}

ActionResult JobManager::submit(const Experiment& e, const std::string& request_id, JobRecord& out,
                                bool& created) {
  const std::string spec_json = config::job_to_json(e).dump();
  created = false;
  {
    std::lock_guard<std::mutex> lock(queue_.mutex());
    if (!request_id.empty()) {
      if (auto j = store_.job_by_request_id(request_id)) {
        out = *j;
        return ActionResult::kOk;
      }
    }
    // every job that has not ended counts: paused ones too (submit-then-pause went around a
    // cap on the queue alone)
    if (store_.count_unfinished_jobs() >= options_.max_queued_jobs) return ActionResult::kQueueFull;
    out = store_.create_job(e.name.empty() ? "job" : e.name, spec_json, request_id, e.generations,
                            store::now_rfc3339());
    created = true;
    queue_.push_locked(out.id);
  }
  hub_.notify(out.id);
  tell_state(out.id);
  return ActionResult::kOk;
}

ActionResult JobManager::act(const std::string& id, JobAction action, JobRecord& out) {
  {
    std::lock_guard<std::mutex> lock(queue_.mutex());
    auto j = store_.job(id);
    if (!j) return ActionResult::kNotFound;
    const auto next = store::apply(action, j->state);
    if (!next) {
      out = *j;
      return ActionResult::kIllegal;
    }
    // (a resume needs no room: the paused job counts against the cap already)
    const std::string ended = store::is_terminal(*next) ? store::now_rfc3339() : std::string();
    store_.set_job_state(id, *next, j->started_at, ended, "");
    if (j->state == JobState::kQueued) queue_.erase_locked(id);
    if (j->state == JobState::kRunning)
      if (Slot* r = queue_.slot_of_locked(id)) r->interrupt = true;  // after its running genomes
    if (*next == JobState::kQueued) queue_.push_locked(id);
    out = *store_.job(id);
  }
  hub_.notify(id);
  tell_state(id);
  return ActionResult::kOk;
}

ActionResult JobManager::remove(const std::string& id) {
  {
    std::lock_guard<std::mutex> lock(queue_.mutex());
    auto j = store_.job(id);
    if (!j) return ActionResult::kNotFound;
    if (j->state == JobState::kRunning) return ActionResult::kIllegal;
    queue_.erase_locked(id);
    store_.delete_job(id);
  }
  hub_.notify(id);
  return ActionResult::kOk;
}

int JobManager::queue_position(const std::string& id) {
  std::lock_guard<std::mutex> lock(queue_.mutex());
  return queue_.position_locked(id);
}

int JobManager::running_jobs() {
  std::lock_guard<std::mutex> lock(queue_.mutex());
  return queue_.busy_locked();
}

std::string JobManager::waiting_for_storage(const std::string& id) {
  std::lock_guard<std::mutex> lock(queue_.mutex());
  Slot* r = queue_.slot_of_locked(id);
  return r ? r->waiting : std::string();
}

namespace {
// Thrown out of the generation loop when the runner is stopped while a commit waits for the
// storage: the generation is not committed, the job resumes from its last checkpoint.
struct StorageWaitInterrupted {};
}  // namespace

// Commits each generation (statistics, best genome, checkpoint, recorded trial) in one
// transaction, then tells the event hub and the listeners.
class JobManager::CommitSink final : public GenerationSink {
 public:
  CommitSink(JobManager& m, Slot& slot, const std::string& id) : m_(m), slot_(slot), id_(id) {}
  void on_generation(const std::shared_ptr<const GenerationResult>& r,
                     const Evolution& evo) override {
    const GenerationStats& s = r->stats;
    const Experiment& e = evo.model().experiment();
    store::GenerationRecord g;
    g.generation = s.generation;
    g.best = s.best;
    g.mean = s.mean;
    g.worst = s.worst;
    g.std = s.std;
    g.wall_s = r->wall_s;
    g.evals_per_s =
        r->wall_s > 0 ? static_cast<double>(e.ga.population) * e.trials / r->wall_s : 0.0;
    g.best_index = s.best_index;
    g.failed_genomes = s.failed_genomes;
    g.best_genes = s.best_genome;
    nlohmann::json m = genome_metrics_json(s.best_result);
    m["generation"] = s.generation;
    m["index"] = s.best_index;
    m["reproduced"] = r->reproduced;
    if (e.optimizer.algorithm == Algorithm::kNsga2) m["pareto_front"] = front_json(s.front);
    std::optional<std::string> archive;  // MAP-Elites: what the generation changed in it
    if (s.archive) {
      m["archive"] = archive_metrics_json(*s.archive);
      archive = encode_changes(s.archive->changes);
    }
    g.metrics_json = m.dump();
    if (!r->reproduced)
      log_event("not_reproduced", id_,
                {{"generation", s.generation},
                 {"reason",
                  "the recorded best trial did not reproduce its evaluated fitness "
                  "(nondeterminism)"}});
    const std::string record = store::encode_trial_record(r->best_trial);
    std::optional<store::ValidationRecord> validation;
    if (r->validation) {
      const ValidationCandidate& c = r->validation->champion();
      validation = store::ValidationRecord{s.generation,
                                           c.eligible,
                                           c.score,
                                           c.connected,
                                           c.index,
                                           c.genes,
                                           validation_candidates_json(*r->validation).dump()};
    }
    if (!m_.queue_.write_or_wait(slot_, [&] {
          m_.store_.commit_generation(id_, g, evo.population(), record, evo.optimizer_state(),
                                      validation ? &*validation : nullptr,
                                      archive ? &*archive : nullptr, r->recording.get());
        }))
      throw StorageWaitInterrupted{};
    ++m_.generations_committed_;
    const int every = m_.options_.log_every_generations;
    if (every > 0 && ((s.generation + 1) % every == 0 || s.generation + 1 == e.generations))
      log_event("generation", id_,
                {{"generation", s.generation},
                 {"of", e.generations},
                 {"best", s.best},
                 {"mean", s.mean},
                 {"seconds", r->wall_s}});
    m_.hub_.notify(id_);
    if (!m_.listeners_.empty())
      if (auto rec = m_.store_.job(id_))
        for (JobListener* l : m_.listeners_) l->on_generation(*rec, r);
  }

 private:
  JobManager& m_;
  Slot& slot_;
  const std::string& id_;
};

void JobManager::run_job(Slot& slot, const std::string& id) {
  std::optional<JobRecord> job;
  Experiment e;
  bool go = false;
  // (under the lock, so that no action interleaves; a write the storage refuses is retried
  // outside it)
  const bool written = queue_.write_or_wait(slot, [&] {
    std::lock_guard<std::mutex> lock(queue_.mutex());
    job = store_.job(id);
    // cancelled, paused or deleted while it waited
    if (!job || (job->state != JobState::kQueued && job->state != JobState::kRunning)) return;
    // (through the stored-spec upgrades, not the validator of new submissions)
    auto parsed = config::read_stored_job(job->spec_json);
    if (!parsed.ok()) {
      // a damaged spec, or one of a newer swarmmap: say so
      store_.set_job_state(id, JobState::kFailed, job->started_at, store::now_rfc3339(),
                           "the stored spec cannot be read: " + to_string(parsed.problems.front()));
      return;
    }
    e = parsed.value;
    store_.set_job_state(id, JobState::kRunning,
                         job->started_at.empty() ? store::now_rfc3339() : job->started_at, "", "");
    go = true;
  });
  hub_.notify(id);
  if (!written || !go) return;
  log_event(job->generations_done > 0 ? "job_resumed" : "job_started", id,
            {{"name", job->name}, {"generation", job->generations_done}, {"of", e.generations}});

  std::string error, stated = "internal error while evolving (see the server log)";
  bool finished = false;
  try {
    auto model = std::make_shared<const ExperimentModel>(e);
    std::unique_ptr<Evolution> evo;
    if (job->generations_done > 0) {
      auto pop = store_.checkpoint(id, weight_count(e.network));
      if (!pop) throw store::StoreError("job " + id + " has generations but no checkpoint");
      evo = std::make_unique<Evolution>(model, job->generations_done, std::move(*pop),
                                        store_.optimizer_state(id));
    } else {
      evo = std::make_unique<Evolution>(model);
    }
    CommitSink sink(*this, slot, id);
    jobs::RecordingSettings recording;  // each generation's recorded trial as an MCAP file
    recording.enabled = options_.record_mcap;
    recording.every_generations = options_.record_every_generations;
    recording.identity = {
        {"job", id}, {"spec_hash", config::spec_hash(e)}, {"job_seed", std::to_string(e.seed)}};
    finished = run_generations(*evo, *evaluators_[slot.index], slot.interrupt, sink, recording) ==
               LoopEnd::kFinished;
  } catch (const StorageWaitInterrupted&) {
    return;  // stopped while waiting for the storage: it resumes from its last checkpoint
  } catch (const store::DataLoss& ex) {
    error = ex.what();
    stated = error;  // (its checkpoint: the job says why it cannot go on)
  } catch (const std::exception& ex) {
    error = ex.what();
  }
  // (a stop while this waits for the storage leaves it RUNNING: it ends at the next start)
  queue_.write_or_wait(slot, [&] {
    std::lock_guard<std::mutex> lock(queue_.mutex());
    auto now = store_.job(id);
    // an action (cancel, pause) or a delete decided the state meanwhile: it stands
    if (!now || now->state != JobState::kRunning) return;
    if (!error.empty())
      store_.set_job_state(id, JobState::kFailed, now->started_at, store::now_rfc3339(), stated);
    else if (finished)
      store_.set_job_state(id, JobState::kSucceeded, now->started_at, store::now_rfc3339(), "");
    // else: stopping; it stays RUNNING and resumes from its checkpoint at the next start
  });
  if (auto end = store_.job(id)) {
    if (!error.empty())
      log_event("job_failed", id, {{"reason", error}, {"generation", end->generations_done}});
    else if (end->state != JobState::kRunning)
      log_event("job_ended", id,
                {{"state", store::state_name(end->state)},
                 {"generation", end->generations_done},
                 {"best", end->best_fitness}});
    else
      log_event("job_stopped", id, {{"generation", end->generations_done}});
  }
}

}  // namespace swarm::service

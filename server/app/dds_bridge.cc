#include "app/dds_bridge.h"

#include <thread>

#include "dds/best_map.h"
#include "jobs/results.h"
#include "store/trial_record_codec.h"

namespace swarm::app {

static_assert(config::kMaxDdsDomainId == dds::kMaxDomainId, "one domain limit");

dds::DdsOptions dds_options(const config::DdsSettings& s) {
  dds::DdsOptions o;
  o.enabled = s.enabled;
  o.domain_id = s.domain_id;
  o.config_uri = s.config_uri;
  o.ros2 = s.ros2;
  o.poses_every_steps = s.poses_every_steps;
  o.poses_realtime_factor = s.poses_realtime_factor;
  return o;
}

DdsBridge::DdsBridge(dds::Publisher& publisher, store::Store& store)
    : publisher_(publisher), store_(store) {}

namespace {
dds::ProgressSample job_progress(const store::JobRecord& j) {
  dds::ProgressSample p;
  p.job_id = j.id;
  p.name = j.name;
  p.state = store::state_name(j.state);
  p.generation = j.generations_done;
  p.generations = j.total_generations;
  p.best_so_far = j.best_fitness;
  p.mean = j.last_mean_fitness;
  p.evaluations_per_second = j.evals_per_s;
  return p;
}
}  // namespace

dds::ProgressSample DdsBridge::progress_of(const store::JobRecord& j) {
  dds::ProgressSample p = job_progress(j);
  try {
    if (auto c = store_.champion(j.id)) {
      p.champion_generation = c->generation;
      p.champion_score = c->score;
      p.champion_connected_fraction = c->connected;
    }
  } catch (const store::DataLoss&) {
    // (a damaged validation is not served: the progress goes out without a champion)
  }
  // MAP-Elites: the archive's figures, as the latest generation's metrics keep them
  try {
    if (j.generations_done > 0)
      if (auto g = store_.generation(j.id, j.generations_done - 1))
        if (const auto a = jobs::archive_figures(g->metrics_json)) {
          p.qd_score = a->qd_score;
          p.filled_share = a->filled_share;
        }
  } catch (const store::DataLoss&) {
    // (a damaged generation is not served either)
  }
  return p;
}

void DdsBridge::republish(int max_jobs) {
  std::vector<store::JobRecord> jobs;
  for (int64_t after = 0;;) {
    auto page = store_.jobs(after, 1000, std::nullopt);
    for (auto& j : page.records)
      if (j.generations_done > 0) jobs.push_back(std::move(j));
    if (!page.more) break;
    after = page.last_key;
  }
  const size_t from = jobs.size() > static_cast<size_t>(max_jobs) ? jobs.size() - max_jobs : 0;
  for (size_t k = from; k < jobs.size(); ++k) {
    const store::JobRecord& j = jobs[k];
    on_job_state(j);
    const int g = j.generations_done - 1;
    try {
      auto bytes = store_.trial_record(j.id, g);
      if (!bytes) continue;  // a generation recorded before schema 2
      if (auto t = store::decode_trial_record(*bytes))
        dds::publish_recorded_map(publisher_, j.id, *t, 0);
    } catch (const store::DataLoss&) {
      // (a damaged record is not served, here either: the start-up scan has named it; it
      // ended swarmmapd at every start with DDS on)
    }
  }
}

void DdsBridge::on_job_state(const store::JobRecord& job) {
  dds::ProgressSample p = progress_of(job);
  try {
    if (job.generations_done > 0)
      if (auto g = store_.generation(job.id, job.generations_done - 1)) {
        p.best = g->best;
        p.mean = g->mean;
        p.worst = g->worst;
      }
  } catch (const store::DataLoss&) {
    // (the latest generation is damaged: the progress goes out with the job's own figures)
  }
  publisher_.publish(p);
}

void DdsBridge::on_generation(const store::JobRecord& job,
                              const std::shared_ptr<const GenerationResult>& result) {
  const GenerationStats& s = result->stats;
  dds::ProgressSample p = progress_of(job);
  p.best = s.best;
  p.mean = s.mean;
  p.worst = s.worst;
  publisher_.publish(p);
  dds::publish_best_map(publisher_, job.id, *result);
}

void DdsBridge::on_replay_step(const std::string& replay_id, int run, const std::string& arena,
                               int64_t seed, const Step& st) {
  const dds::DdsOptions& o = publisher_.options();
  const int64_t step = st.step;
  if (o.poses_every_steps > 1 && step % o.poses_every_steps != 0) return;
  if (o.poses_realtime_factor > 0) {
    // step k goes out at run start + k dt / factor
    std::unique_lock<std::mutex> lock(mu_);
    const std::string key = replay_id + "/" + std::to_string(run);
    if (key != run_key_) {
      run_key_ = key;
      run_start_ = std::chrono::steady_clock::now();
    }
    const auto due =
        run_start_ +
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(step * st.control_period_s / o.poses_realtime_factor));
    cv_.wait_until(lock, due, [&] { return shutdown_; });
  }
  dds::PosesSample p;
  p.replay_id = replay_id;
  p.run = run;
  p.arena = arena;
  p.seed = seed;
  p.step = step;
  p.poses = st.poses;
  p.frames = st.frames;
  publisher_.publish(p);
}

void DdsBridge::shutdown() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    shutdown_ = true;
  }
  cv_.notify_all();
}

}  // namespace swarm::app

#include "service/replay_runner.h"

#include "jobs/benchmark_report.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>

#include "config/genome_json.h"
#include "jobs/results.h"
#include "mcap/run_recorder.h"
#include "service/log.h"
#include "store/replay_run_codec.h"
#include "swarm/trajectory.h"

namespace swarm::service {

using jobs::benchmark_json;
using jobs::replay_mean_json;
using jobs::replay_run_json;
using store::JobState;

namespace {

struct ReplayStopped : std::runtime_error {
  ReplayStopped() : std::runtime_error("replay stopped") {}
};

ControllerFactory controllers_for(const config::ReplayRequest& q, const Experiment& e) {
  if (is_baseline(q.controller)) return baseline_controllers(q.controller, e, e.connectivity);
  return genome_controllers(e, q.genome->genes);
}

// Records the trajectory (if asked) and tells the listener (if any) of each step.
class RunObserver final : public StepObserver {
 public:
  RunObserver(TrajectoryRecorder* recorder, ReplayListener* listener, const std::string& id,
              int run, const std::string& arena, int64_t seed, StepObserver* recording)
      : recorder_(recorder),
        listener_(listener),
        id_(id),
        run_(run),
        arena_(arena),
        seed_(seed),
        recording_(recording) {}
  void on_step(const Simulation& sim) override {
    if (recorder_) recorder_->on_step(sim);
    if (recording_) recording_->on_step(sim);
    if (listener_)
      listener_->on_replay_step(
          id_, run_, arena_, seed_,
          {sim.steps_done(), sim.spec().physics.control_period_s, &sim.poses(), &sim.frames()});
  }

 private:
  TrajectoryRecorder* recorder_;
  ReplayListener* listener_;
  const std::string& id_;
  int run_;
  const std::string& arena_;
  int64_t seed_;
  StepObserver* recording_;
};

// a replay holds its runs until it stores them: the runs after this many bytes of recordings
// have none
constexpr size_t kMaxReplayRecordingBytes = 256u << 20;

mcap::Metadata run_identity(const config::ReplayRequest& q, const Experiment& e,
                            const std::string& replay_id, int run) {
  mcap::Metadata m{{"replay", replay_id},
                   {"run", std::to_string(run)},
                   {"controller", q.controller},
                   {"spec_hash", config::spec_hash(e)}};
  if (!q.job_id.empty())
    m["genome"] = q.job_id + (q.generation ? " generation " + std::to_string(*q.generation)
                                           : std::string(" (its best)"));
  else if (q.genome)
    m["genome"] = "inline (generation " + std::to_string(q.genome->generation) + " index " +
                  std::to_string(q.genome->index) + ")";
  if (q.genome) m["genes"] = mcap::genes_text(q.genome->genes);
  return m;
}

nlohmann::json trajectory_json(const std::vector<TrajectoryRow>& rows, int robots) {
  // poses[step][robot] = [x, y, yaw]
  nlohmann::json steps = nlohmann::json::array();
  nlohmann::json current = nlohmann::json::array();
  for (const TrajectoryRow& r : rows) {
    current.push_back({r.pose.x_m, r.pose.y_m, r.pose.yaw_rad});
    if (static_cast<int>(current.size()) == robots) {
      steps.push_back(std::move(current));
      current = nlohmann::json::array();
    }
  }
  return {{"robots", robots}, {"steps", steps.size()}, {"poses", std::move(steps)}};
}

// What is stored of one run: its map (and its trajectory, when kept). Never what cannot be read
// back: the replay fails instead, saying why.
store::ReplayRunBlobs run_blobs(const OccupancyGrid& grid, const TrialResult& r,
                                const std::vector<TrajectoryRow>& rows, const Experiment& e,
                                bool trajectories, int index, int64_t seed) {
  store::ReplayRunBlobs blobs;
  blobs.map = store::encode_ros_map(store::ros_map_of(grid));
  if (!store::decode_ros_map(blobs.map))
    throw std::runtime_error("run " + std::to_string(index) + " (arena " + e.sim.arena.name +
                             ", seed " + std::to_string(seed) +
                             ") left no map to store (failure: " + failure_name(r.failure) + ")");
  if (trajectories)
    blobs.trajectory = store::deflate_text(trajectory_json(rows, e.sim.robots).dump());
  return blobs;
}

}  // namespace

namespace {

// A suite replay: the controller and the baselines on the suite's arenas and seeds, paired;
// the summary is the benchmark (no maps or trajectories are kept).
ReplayOutput run_suite(const config::ReplayRequest& q, const std::atomic<bool>* stop) {
  const Experiment base = config::replay_base(q);
  // (the request's connectivity puts every contender under the layer; without it the genome
  // runs as evolved and the baselines bare)
  ConnectivityParams layer;
  if (q.connectivity) layer.mode = *q.connectivity;
  std::vector<Contender> contenders{q.genome ? genome_contender(q.genome->genes)
                                             : baseline_contender(q.controller, layer)};
  for (const std::string& b : q.baselines)
    if (b != contenders.front().name) contenders.push_back(baseline_contender(b, layer));
  const BenchmarkResults results =
      run_benchmark(base, *q.suite, contenders, [stop] { return !(stop && stop->load()); });
  if (stop && stop->load()) throw ReplayStopped();
  ReplayOutput out;
  nlohmann::json bench = benchmark_json(results, summarize(results));
  out.summary = {
      {"runs", nlohmann::json::array()}, {"suite", q.suite->name}, {"benchmark", std::move(bench)}};
  return out;
}

}  // namespace

ReplayOutput run_replay(const config::ReplayRequest& q, const std::atomic<bool>* stop,
                        ReplayListener* listener, const std::string& replay_id, bool record) {
  if (q.suite) return run_suite(q, stop);
  ReplayOutput out;
  size_t recorded = 0;  // bytes of recordings so far (kMaxReplayRecordingBytes)
  auto recording_on = [&] { return record && recorded < kMaxReplayRecordingBytes; };
  auto keep = [&](std::optional<mcap::MemoryRecording>& r) {
    if (!r) return;
    out.runs.back().recording = r->finish();
    recorded += out.runs.back().recording.size();
  };
  nlohmann::json runs = nlohmann::json::array();
  nlohmann::json matrix = nlohmann::json::array();
  nlohmann::json trunks = nlohmann::json::array();  // the runs without their branches (the means)
  for (size_t a = 0; a < q.arenas.size(); ++a) {
    const Experiment e = config::replay_experiment(q, q.arenas[a]);
    const ControllerFactory factory = controllers_for(q, e);
    nlohmann::json arena_runs = nlohmann::json::array();
    const ExperimentModel model(e);
    ControllerFactory then;
    if (q.branch && !q.branch->then.empty())
      then = baseline_controllers(q.branch->then, e, e.connectivity);
    for (int64_t seed : q.seeds) {
      if (stop && stop->load()) throw ReplayStopped();
      TrajectoryRecorder recorder;
      const int index = static_cast<int>(runs.size());
      std::optional<mcap::MemoryRecording> recording;
      if (recording_on())
        recording.emplace(mcap::stored_recording_options(), e.steps,
                          run_identity(q, e, replay_id, index));
      RunObserver observer(q.trajectories ? &recorder : nullptr, listener, replay_id, index,
                           e.sim.arena.name, seed, recording ? recording->observer() : nullptr);
      TrialOutputs outputs;
      outputs.map_metrics = true;  // (every run keeps its map)
      outputs.observer = &observer;
      Trial trial(model, factory, static_cast<uint64_t>(seed), outputs);
      const int64_t at = q.branch ? q.branch->from_step : 0;
      trial.run_to(at);
      // the state the branches start from (none when the run ended before the step)
      std::optional<Trial> snapshot;
      if (at > 0 && !trial.done()) snapshot.emplace(trial);
      trial.run();
      const TrialResult r = trial.result();
      // (none when its robots could not be placed: run_blobs then says so)
      const OccupancyGrid grid = trial.mapper() ? trial.mapper()->grid() : OccupancyGrid{};
      nlohmann::json run = replay_run_json(seed, r);
      arena_runs.push_back(run);
      trunks.push_back(run);
      run["arena"] = e.sim.arena.name;
      run["arena_index"] = a;
      runs.push_back(std::move(run));
      out.runs.push_back(run_blobs(grid, r, recorder.rows(), e, q.trajectories, index, seed));
      keep(recording);
      for (int b = 1; snapshot && b <= q.branch->branches; ++b) {
        if (stop && stop->load()) throw ReplayStopped();
        const int bindex = static_cast<int>(runs.size());
        // a branch's trajectory is the run's up to the step, then its own: it plays as a run
        TrajectoryRecorder own;
        // (its recording starts at the branch's step: the run's holds what came before)
        mcap::Metadata bid = run_identity(q, e, replay_id, bindex);
        bid["branch_of_run"] = std::to_string(index);
        bid["branch_at_step"] = std::to_string(at);
        std::optional<mcap::MemoryRecording> brec;
        if (recording_on()) brec.emplace(mcap::stored_recording_options(), e.steps, std::move(bid));
        RunObserver bobserver(q.trajectories ? &own : nullptr, listener, replay_id, bindex,
                              e.sim.arena.name, seed, brec ? brec->observer() : nullptr);
        Trial branch(*snapshot);
        branch.set_observer(&bobserver);
        branch.branch(then, q.branch->redraw_noise ? b : 0);
        branch.run();
        const TrialResult br = branch.result();
        nlohmann::json brun = replay_run_json(seed, br);
        brun["arena"] = e.sim.arena.name;
        brun["arena_index"] = a;
        brun["branch"] = {{"of_run", index},
                          {"from_step", at},
                          {"index", b},
                          {"controller", q.branch->then.empty() ? q.controller : q.branch->then},
                          {"noise", q.branch->redraw_noise ? "redrawn" : "the run's"}};
        runs.push_back(std::move(brun));
        std::vector<TrajectoryRow> rows;
        if (q.trajectories) {
          const size_t shared = static_cast<size_t>(at) * static_cast<size_t>(e.sim.robots);
          rows.assign(recorder.rows().begin(), recorder.rows().begin() + shared);
          rows.insert(rows.end(), own.rows().begin(), own.rows().end());
        }
        out.runs.push_back(
            run_blobs(branch.mapper()->grid(), br, rows, e, q.trajectories, bindex, seed));
        keep(brec);
      }
    }
    matrix.push_back({{"arena", e.sim.arena.name},
                      {"arena_index", a},
                      {"seeds", q.seeds.size()},
                      {"mean", replay_mean_json(arena_runs)}});
  }
  const nlohmann::json mean = replay_mean_json(trunks);
  out.summary = {{"runs", std::move(runs)}, {"matrix", std::move(matrix)}, {"mean", mean}};
  return out;
}

ReplayRunner::ReplayRunner(store::Store& store, EventHub& hub, int max_queued)
    : store_(store), hub_(hub), max_queued_(max_queued), queue_(1, "replay") {}

ReplayRunner::~ReplayRunner() {
  stop();
}

void ReplayRunner::start() {
  std::vector<std::string> first;
  for (JobState s : {JobState::kRunning, JobState::kQueued})
    for (const auto& r : store_.replays_in_state(s)) first.push_back(r.id);
  queue_.start(first, [this](WorkQueue::Slot& slot, const std::string& id) { run(slot, id); });
}

void ReplayRunner::stop() {
  queue_.stop();
}

bool ReplayRunner::submit(const config::ReplayRequest& request, store::ReplayRecord& out) {
  std::lock_guard<std::mutex> lock(queue_.mutex());
  if (queue_.queued_locked() >= max_queued_) return false;
  out = store_.create_replay(config::replay_request_to_json(request).dump(), store::now_rfc3339());
  queue_.push_locked(out.id);
  return true;
}

ReplayActionResult ReplayRunner::cancel(const std::string& id, store::ReplayRecord& out) {
  std::lock_guard<std::mutex> lock(queue_.mutex());
  auto rec = store_.replay(id);
  if (!rec) return ReplayActionResult::kNotFound;
  if (store::is_terminal(rec->state)) {
    out = *rec;
    return ReplayActionResult::kIllegal;
  }
  store_.finish_replay(id, JobState::kCancelled, "", {}, "", store::now_rfc3339());
  queue_.erase_locked(id);
  if (WorkQueue::Slot* running = queue_.slot_of_locked(id)) {
    running_cancelled_ = true;  // its result, if it ends first, is not stored over this
    running->interrupt = true;
  }
  out = *store_.replay(id);
  hub_.notify(id);
  return ReplayActionResult::kOk;
}

ReplayActionResult ReplayRunner::remove(const std::string& id) {
  std::lock_guard<std::mutex> lock(queue_.mutex());
  auto rec = store_.replay(id);
  if (!rec) return ReplayActionResult::kNotFound;
  if (rec->state == JobState::kRunning || queue_.slot_of_locked(id))
    return ReplayActionResult::kIllegal;
  queue_.erase_locked(id);
  store_.delete_replay(id);
  hub_.notify(id);
  return ReplayActionResult::kOk;
}

void ReplayRunner::run(WorkQueue::Slot& slot, const std::string& id) {
  {
    std::lock_guard<std::mutex> lock(queue_.mutex());
    running_cancelled_ = false;
  }
  std::optional<store::ReplayRecord> rec;
  try {
    rec = store_.replay(id);
  } catch (const store::DataLoss& e) {
    log_event("replay_not_run", id, {{"reason", e.what()}});  // (reads of it say DATA_LOSS)
    return;
  }
  if (!rec || store::is_terminal(rec->state)) return;
  // a write the storage refuses (full, I/O error) waits and is retried; a stop while it waits
  // leaves the replay as it was stored, to run again at the next start (a cancel, as cancelled)
  bool cancelled = false;
  if (!queue_.write_or_wait(slot, [&] {
        std::lock_guard<std::mutex> lock(queue_.mutex());
        cancelled = running_cancelled_;
        if (!cancelled) store_.start_replay(id, store::now_rfc3339());
      }))
    return;
  if (cancelled) return;
  hub_.notify(id);
  std::string result_json, error;
  std::vector<store::ReplayRunBlobs> run_blobs;
  try {
    auto parsed = config::replay_request_from_json(nlohmann::json::parse(rec->request_json));
    if (!parsed.ok()) throw std::runtime_error(to_string(parsed.problems.front()));
    ReplayOutput out = run_replay(parsed.value, &slot.interrupt, listener_, id, record_);
    result_json = out.summary.dump();
    run_blobs = std::move(out.runs);
  } catch (const ReplayStopped&) {
    // stopped: it stays RUNNING and runs again at the next start; cancelled: cancel() stored that
    hub_.notify(id);
    return;
  } catch (const std::exception& e) {
    log_event("replay_failed", id, {{"reason", e.what()}});
    error = "internal error while replaying";
  }
  const JobState state = error.empty() ? JobState::kSucceeded : JobState::kFailed;
  if (!queue_.write_or_wait(slot, [&] {
        std::lock_guard<std::mutex> lock(queue_.mutex());
        cancelled = running_cancelled_;
        if (!cancelled)
          store_.finish_replay(id, state, result_json, run_blobs, error, store::now_rfc3339());
      }))
    return;
  if (cancelled) return;
  if (error.empty()) {
    ++completed_;
    log_event("replay_ended", id, {{"state", "SUCCEEDED"}});
  }
  hub_.notify(id);
}

}  // namespace swarm::service

#include "swarm/evolution.h"

#include <algorithm>

#include "swarm/base.h"

namespace swarm {

namespace {

// Keeps every robot's pose after every stride-th step (the start pose is added before).
class PathRecorder final : public StepObserver {
 public:
  PathRecorder(TrialRecord& rec, StepObserver* next) : rec_(rec), next_(next) {}
  void on_step(const Simulation& sim) override {
    if (next_) next_->on_step(sim);
    // the simulation ends with the trial: keep what the last step left (a few poses)
    rec_.final_poses = sim.poses();
    rec_.steps = sim.steps_done();
    if (sim.steps_done() % rec_.path_stride_steps != 0) return;
    append(sim.poses());
    recorded_step_ = sim.steps_done();
  }
  // the last step's poses, if the stride skipped them
  void finish() {
    if (rec_.steps > 0 && recorded_step_ != rec_.steps) append(rec_.final_poses);
  }
  void append(const std::vector<Pose2>& poses) {
    if (rec_.paths.size() < poses.size()) rec_.paths.resize(poses.size());
    for (size_t r = 0; r < poses.size(); ++r) rec_.paths[r].push_back(poses[r]);
  }

 private:
  TrialRecord& rec_;
  StepObserver* next_;
  int64_t recorded_step_ = -1;
};

}  // namespace

TrialRecord record_trial(const ExperimentModel& model, const Genome& genes, int generation,
                         int genome_index, int trial, StepObserver* observer) {
  const Experiment& e = model.experiment();
  SWARM_ASSERT(genome_index >= 0 && trial >= 0 && trial < e.trials,
               "record_trial: no such genome or trial");
  TrialRecord rec;
  rec.generation = generation;
  rec.genome_index = genome_index;
  rec.trial = trial;
  rec.seed = trial_seed(e.seed, generation, genome_index, trial);
  const int64_t poses = static_cast<int64_t>(e.steps + 1) * trial_robots(e, generation, trial);
  rec.path_stride_steps =
      static_cast<int>(std::max<int64_t>(1, (poses + kMaxRecordedPoses - 1) / kMaxRecordedPoses));
  PathRecorder recorder(rec, observer);
  TrialOutputs out;
  out.grid = &rec.grid;
  out.observer = &recorder;
  out.map_metrics = true;
  std::vector<Pose2> start;
  out.initial_poses = &start;
  const int arena = trial_arena(e, generation, trial);
  rec.result = run_trial(model, genome_controllers(e, genes), rec.seed, out, arena,
                         trial_robots(e, generation, trial));
  recorder.finish();
  if (rec.paths.size() < start.size()) rec.paths.resize(start.size());
  for (size_t r = 0; r < start.size(); ++r) rec.paths[r].insert(rec.paths[r].begin(), start[r]);
  if (rec.final_poses.empty()) rec.final_poses = start;
  // a trial that could not place its robots has no map: record the blank one
  if (rec.grid.size() == 0) rec.grid = make_grid(model.arena(arena), e.mapping.resolution_m);
  return rec;
}

GenerationResult record_generation(const ExperimentModel& model, GenerationStats stats,
                                   const TaskRunner& run, StepObserver* best_trial_observer) {
  const Experiment& e = model.experiment();
  GenerationResult g;
  GenomeResult& best = stats.best_result;
  // trials whose maps were not built in the evaluation run again, scored
  const bool rescore = best.trials.size() > 1 && !best.trials[1].mapped;
  std::vector<TrialResult> scored(rescore ? best.trials.size() : 0);
  std::vector<std::function<void()>> tasks;
  tasks.push_back([&] {
    g.best_trial = record_trial(model, stats.best_genome, stats.generation, stats.best_index, 0,
                                best_trial_observer);
  });
  for (size_t t = 1; t < scored.size(); ++t)
    tasks.push_back([&, t] {
      const int trial = static_cast<int>(t);
      TrialOutputs out;
      out.map_metrics = true;
      scored[t] = run_trial(model, genome_controllers(e, stats.best_genome),
                            trial_seed(e.seed, stats.generation, stats.best_index, trial), out,
                            trial_arena(e, stats.generation, trial));
    });
  run_tasks(tasks, run);
  if (!best.trials.empty()) {
    g.reproduced = g.best_trial.result.fitness == best.trials[0].fitness;
    best.trials[0] = g.best_trial.result;
    for (size_t t = 1; t < scored.size(); ++t) {
      g.reproduced = g.reproduced && scored[t].fitness == best.trials[t].fitness;
      best.trials[t] = std::move(scored[t]);
    }
  }
  if (!stats.validation_candidates.empty())
    g.validation = run_validation(e, stats.generation, std::move(stats.validation_candidates), run);
  g.stats = std::move(stats);
  return g;
}

}  // namespace swarm

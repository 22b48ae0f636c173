// What a generation leaves behind: its statistics and its best genome's first trial recorded in
// full (map, paths, final poses, metrics). Made once, inside the job, right after the
// generation is evaluated; everything that shows a generation (HTTP, pictures, DDS) reads it.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "swarm/evolution.h"
#include "swarm/occupancy_grid.h"

namespace swarm {

// Recorded paths are thinned to at most this many poses in all (every k-th step, the last
// step always), so a big swarm's long trial still gives a bounded record.
constexpr int64_t kMaxRecordedPoses = 200'000;

struct TrialRecord {
  int generation = 0;
  int genome_index = 0;
  int trial = 0;
  uint64_t seed = 0;   // trial_seed(job seed, generation, genome, trial)
  TrialResult result;  // with its map scored
  OccupancyGrid grid;  // the shared map at the end
  int path_stride_steps = 1;
  // per robot: the start pose, then the pose after every path_stride_steps-th step, and always
  // the pose after the last step
  std::vector<std::vector<Pose2>> paths;
  std::vector<Pose2> final_poses;
  int64_t steps = 0;  // steps the trial ran (fewer than asked when it failed)
};

struct GenerationResult {
  GenerationStats stats;  // best_result: every trial of the best genome with its map scored
  TrialRecord best_trial;
  // the recording gave exactly the fitness the evaluation gave (it must: trials are seeded
  // from identities); false points at nondeterminism and is reported, not hidden
  bool reproduced = true;
  // the generation's validation (evolution.validation), when it was one of those validated
  std::optional<ValidationResult> validation;
  // set by the runner that timed it
  double wall_s = 0.0;
  double record_s = 0.0;  // of wall_s, the recording (after the evaluation, which waits for it)
  int64_t end_unix_ns = 0;
};

// Runs the trials of `stats`' best genome again where their maps were not built (fitness that
// does not read the map), scoring every map, and records the first trial in full; and runs
// stats.validation_candidates on the validation suite (validation.h): one task per trial and per
// candidate, given to `run` (empty: one after the other on this thread). The result does not
// depend on how they ran.
GenerationResult record_generation(const ExperimentModel& model, GenerationStats stats,
                                   const TaskRunner& run = {});

// Records one trial of a genome in full (what record_generation() does for trial 0).
TrialRecord record_trial(const ExperimentModel& model, const Genome& genes, int generation,
                         int genome_index, int trial);

}  // namespace swarm

// Who else hears of jobs and replays as they run (the DDS bridge): called on the runner threads,
// outside the managers' locks. A listener must not throw and should return quickly.
#pragma once

#include <cstdint>
#include <string>

#include "store/store.h"
#include "swarm/evaluation.h"
#include "swarm/evolution.h"

namespace swarm::jobs {

class JobListener {
 public:
  virtual ~JobListener() = default;
  // A job was created or changed state (`job` is the stored record after the change).
  virtual void on_job_state(const store::JobRecord& job) = 0;
  // A generation was committed; `end_ns` is the wall clock (Unix ns) when its evaluation ended.
  virtual void on_generation(const store::JobRecord& job, const Experiment& e,
                             const GenerationStats& stats, int64_t end_ns) = 0;
};

class ReplayListener {
 public:
  virtual ~ReplayListener() = default;
  // After every step of run `run` (arena-major, then seed) of a replay.
  virtual void on_replay_step(const std::string& replay_id, int run, const std::string& arena,
                              int64_t seed, const Simulation& sim) = 0;
};

}  // namespace swarm::jobs

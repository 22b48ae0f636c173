// Who else hears of jobs and replays as they run (the DDS bridge): called on the runner threads,
// outside the managers' locks. A listener must not throw and should return quickly.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "store/store.h"
#include "swarm/evaluation.h"
#include "swarm/evolution.h"

namespace swarm::service {

class JobListener {
 public:
  virtual ~JobListener() = default;
  // A job was created or changed state (`job` is the stored record after the change).
  virtual void on_job_state(const store::JobRecord& job) = 0;
  // A generation was committed (`job` after the commit); the result is the one the store holds.
  virtual void on_generation(const store::JobRecord& job,
                             const std::shared_ptr<const GenerationResult>& result) = 0;
};

class ReplayListener {
 public:
  virtual ~ReplayListener() = default;
  // After every step of run `run` (arena-major, then seed) of a replay: the state the replay's
  // simulation reached (the listener gets values, never the simulation).
  struct Step {
    int64_t step = 0;
    double control_period_s = 0.1;
    const std::vector<Pose2>* poses = nullptr;
    const std::vector<SensorFrame>* frames = nullptr;
  };
  virtual void on_replay_step(const std::string& replay_id, int run, const std::string& arena,
                              int64_t seed, const Step& step) = 0;
};

}  // namespace swarm::service

// Publishes evolution progress, shared maps and replay poses over DDS: swarmmap's own keyed types
// on swarmmap/*, and (unless switched off) the ROS 2 types on rt/swarmmap/* with frame "map". A
// failed write is logged and counted, never thrown: publishing must not stop a job.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dds/options.h"
#include "swarm/controller.h"
#include "swarm/geometry.h"
#include "swarm/mapping.h"

namespace swarm::dds {

struct ProgressSample {
  std::string job_id, name, state;
  int generation = 0, generations = 0;
  double best = 0, mean = 0, worst = 0, best_so_far = 0, evaluations_per_second = 0;
  // the validation champion (evolution.validation; generation -1: none)
  int champion_generation = -1;
  double champion_score = 0, champion_connected_fraction = 0;
  // MAP-Elites: the archive after the latest generation (0 for other jobs)
  double qd_score = 0, filled_share = 0;
};

struct MapSample {
  std::string job_id;
  int generation = 0, genome_index = 0;
  const OccupancyGrid* grid = nullptr;
  MapMetrics metrics;
  int64_t generation_end_ns = 0;
};

struct PosesSample {
  std::string replay_id;
  int run = 0;
  std::string arena;
  int64_t seed = 0, step = 0;
  const std::vector<Pose2>* poses = nullptr;
  const std::vector<SensorFrame>* frames = nullptr;  // for the R&B links; may be null
};

// Writes and failed writes since start, per kind.
struct PublishCounters {
  uint64_t progress = 0, maps = 0, poses = 0, failures = 0;
};

int64_t unix_ns();

class Publisher {
 public:
  // nullptr with `error` set when DDS cannot start (no participant, a bad config).
  static std::unique_ptr<Publisher> create(const DdsOptions& options, std::string& error);
  ~Publisher();
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  // Each returns false on a failed write (counted and logged to stderr).
  bool publish(const ProgressSample& s);
  bool publish(const MapSample& s);
  bool publish(const PosesSample& s);
  // Waits until every matched reliable reader has acknowledged what was written (before a
  // short-lived process such as `swarmmap evolve --dds` exits).
  void wait_for_acks(double timeout_s);
  PublishCounters counters() const;
  const DdsOptions& options() const { return options_; }

 private:
  Publisher() = default;
  bool check(int rc, const char* topic);
  struct Entities;
  std::unique_ptr<Entities> e_;
  DdsOptions options_;
  std::atomic<uint64_t> progress_{0}, maps_{0}, poses_{0}, failures_{0};
};

}  // namespace swarm::dds

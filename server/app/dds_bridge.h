// Connects swarmmapd's job manager and replay runner to the DDS publisher: progress after every
// generation and state change, the map of each generation's best genome, poses during replays
// (every k-th step, optionally slowed to the simulated rate).
#pragma once

#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>

#include "config/server_json.h"
#include "dds/publisher.h"
#include "service/listeners.h"
#include "store/store.h"

namespace swarm::app {

// The DDS module's options from the server file's section.
dds::DdsOptions dds_options(const config::DdsSettings& s);

class DdsBridge final : public service::JobListener, public service::ReplayListener {
 public:
  DdsBridge(dds::Publisher& publisher, store::Store& store);
  void on_job_state(const store::JobRecord& job) override;
  void on_generation(const store::JobRecord& job,
                     const std::shared_ptr<const GenerationResult>& result) override;
  void on_replay_step(const std::string& replay_id, int run, const std::string& arena, int64_t seed,
                      const Step& step) override;
  // At start: the progress and the recorded latest map of the `max_jobs` most recent jobs that
  // have generations, from the store (a late joiner after a restart gets them as before it).
  void republish(int max_jobs);
  // Ends every wait for the simulated rate (at shutdown).
  void shutdown();

 private:
  // the job's progress, with its validation champion (the job's result) when it has one
  dds::ProgressSample progress_of(const store::JobRecord& j);
  dds::Publisher& publisher_;
  store::Store& store_;
  std::mutex mu_;
  std::condition_variable cv_;
  bool shutdown_ = false;
  // per replay run: when its first step was published
  std::string run_key_;
  std::chrono::steady_clock::time_point run_start_;
};

}  // namespace swarm::app

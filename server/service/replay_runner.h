// Runs replay requests (a controller on seeds x arenas) one after another on a queue slot of
// its own, next to the evolution jobs. Requests are stored resolved, so one that was queued or
// running when the server stopped runs again from scratch at the next start, with the same
// result.
#pragma once

#include <atomic>
#include <nlohmann/json.hpp>
#include <string>

#include "config/replay_json.h"
#include "service/event_hub.h"
#include "service/listeners.h"
#include "service/work_queue.h"
#include "store/store.h"

namespace swarm::service {

// Runs a resolved request to its result: a summary document (per run (arena x seed) the
// metrics; per arena the means, the generalisation matrix; the overall mean) and per run its map
// in the ROS convention and, if asked, its trajectories, encoded as stored
// (store/replay_run_codec.h): a run's map is never held as a JSON value. `stop` is checked
// between runs (nullptr: never); `listener` hears of every step, as replay `replay_id`.
struct ReplayOutput {
  nlohmann::json summary;
  std::vector<store::ReplayRunBlobs> runs;
};
// `record`: each run also as an MCAP recording (ReplayRunBlobs::recording).
ReplayOutput run_replay(const config::ReplayRequest& request,
                        const std::atomic<bool>* stop = nullptr, ReplayListener* listener = nullptr,
                        const std::string& replay_id = "", bool record = true);

enum class ReplayActionResult { kOk, kNotFound, kIllegal };

class ReplayRunner {
 public:
  ReplayRunner(store::Store& store, EventHub& hub, int max_queued);
  ~ReplayRunner();  // stop()
  void start();     // re-queues stored QUEUED and RUNNING replays, starts the thread
  void stop();
  // Before start(): who hears of every step of every replay.
  void set_listener(ReplayListener* listener) { listener_ = listener; }
  // Before start(): whether runs are kept as MCAP recordings too (default yes).
  void set_recordings(bool on) { record_ = on; }
  // Stores a resolved request and queues it; false when the queue is full.
  bool submit(const config::ReplayRequest& request, store::ReplayRecord& out);
  int64_t completed() const { return completed_.load(); }
  // A queued replay is CANCELLED at once; a running one stops between its runs and is
  // CANCELLED; an ended one cannot be (kIllegal).
  ReplayActionResult cancel(const std::string& id, store::ReplayRecord& out);
  // Removes an ended or queued replay and its result; a running one cannot be (kIllegal).
  ReplayActionResult remove(const std::string& id);

 private:
  void run(WorkQueue::Slot& slot, const std::string& id);

  store::Store& store_;
  EventHub& hub_;
  int max_queued_;
  WorkQueue queue_;                 // one slot
  bool running_cancelled_ = false;  // guarded by queue_.mutex(): the running one was cancelled
  std::atomic<int64_t> completed_{0};
  ReplayListener* listener_ = nullptr;
  bool record_ = true;
};

}  // namespace swarm::service

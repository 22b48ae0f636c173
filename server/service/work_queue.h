// The one queue runner of the server: a FIFO of stored ids (jobs, replays) and a fixed number
// of slots, each a thread that takes the next id and runs it. The queue's mutex is also its
// owner's, so that an action (cancel, pause, delete) never interleaves with a slot taking or
// ending an item; and a store write that the storage refuses waits here, where stop() and the
// slot's interrupt can end the wait.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "service/storage_retry.h"

namespace swarm::service {

class WorkQueue {
 public:
  struct Slot {
    int index = 0;
    // set by stop() and by the owner (an action on the running item); cleared when an item is
    // taken. Long work polls it and stops.
    std::atomic<bool> interrupt{false};
    std::string id;       // guarded by mutex(): the item being run, "" = none
    std::string waiting;  // guarded by mutex(): why it waits for the storage, "" = it does not
  };
  // Runs one item on a slot, without the lock held.
  using Run = std::function<void(Slot& slot, const std::string& id)>;
  // After an item, once its slot is free again (to tell the world it ended).
  using Ended = std::function<void(const std::string& id)>;

  // `kind` names the items in the log ("job", "replay").
  WorkQueue(int slots, std::string kind);
  ~WorkQueue();  // stop()
  WorkQueue(const WorkQueue&) = delete;
  WorkQueue& operator=(const WorkQueue&) = delete;

  // The slots exist from construction (an owner hands their interrupt flags out before start).
  Slot& slot(int index) { return *slots_[index]; }
  int slots() const { return static_cast<int>(slots_.size()); }

  // Queues `first` (the items a restart recovers, in order) ahead of anything pushed so far,
  // and starts one thread per slot.
  void start(const std::vector<std::string>& first, Run run, Ended ended = {});
  // Interrupts every slot, wakes every wait and joins the threads (items being run end as their
  // Run decides: a stopped item stays as stored, to run again at the next start).
  void stop();

  // The owner's lock over the queue, the slots and whatever it keeps beside them.
  std::mutex& mutex() { return mu_; }
  // Under mutex():
  void push_locked(const std::string& id);
  void erase_locked(const std::string& id);
  int position_locked(const std::string& id) const;  // 1-based; 0 when not queued
  int queued_locked() const { return static_cast<int>(queue_.size()); }
  int busy_locked() const;
  Slot* slot_of_locked(const std::string& id);
  bool stopping_locked() const { return stopping_; }

  // Runs write() (which takes mutex() itself if it needs it); while the storage refuses it,
  // logs once, waits a second and retries, until it succeeds (true) or stop() or the slot's
  // interrupt ends the wait (false: the write did not happen).
  template <class Write>
  bool write_or_wait(Slot& slot, Write&& write) {
    const bool done = service::write_or_wait(write, [&](const std::string& reason, bool first) {
      return wait_for_storage(slot, reason, first);
    });
    storage_done(slot, done);
    return done;
  }

 private:
  bool wait_for_storage(Slot& slot, const std::string& reason, bool first);
  void storage_done(Slot& slot, bool done);
  void serve(Slot& slot);

  const std::string kind_;
  std::vector<std::unique_ptr<Slot>> slots_;
  std::vector<std::thread> threads_;
  Run run_;
  Ended ended_;
  mutable std::mutex mu_;
  std::condition_variable wake_;
  std::deque<std::string> queue_;
  bool stopping_ = false;
  bool started_ = false;
};

}  // namespace swarm::service

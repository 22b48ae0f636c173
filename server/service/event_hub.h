// Wakes the server's live streams (SSE, later DDS) when a job or replay changes: a version
// counter per resource and one condition variable. Waiters re-read the store; nothing is queued,
// so a slow client can never make the server hold memory for it.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

namespace swarm::service {

class EventHub {
 public:
  // The pseudo-id whose version changes with every resource's (for streams of all jobs).
  static constexpr const char* kAny = "*";

  // A resource changed (a generation committed, a state changed).
  void notify(const std::string& id) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      ++versions_[id];
      ++versions_[kAny];
    }
    cv_.notify_all();
  }
  uint64_t version(const std::string& id) {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = versions_.find(id);
    return it == versions_.end() ? 0 : it->second;
  }
  // Waits until the version of `id` differs from `seen`, the hub shuts down, or the timeout
  // passes; returns the current version.
  uint64_t wait(const std::string& id, uint64_t seen, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait_for(lock, timeout, [&] { return shutdown_ || versions_[id] != seen; });
    return versions_[id];
  }
  void shutdown() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      shutdown_ = true;
    }
    cv_.notify_all();
  }
  bool is_shutdown() {
    std::lock_guard<std::mutex> lock(mu_);
    return shutdown_;
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  std::map<std::string, uint64_t> versions_;
  bool shutdown_ = false;
};

}  // namespace swarm::service

#include "api/trial_cache.h"

namespace swarm::api {

size_t TrialCache::footprint(const TrialRecord& t) {
  size_t n = sizeof(TrialRecord) + t.grid.log_odds.size() * sizeof(int16_t) + t.grid.visited.size();
  for (const auto& p : t.paths) n += p.size() * sizeof(Pose2);
  return n + t.final_poses.size() * sizeof(Pose2);
}

std::shared_ptr<const TrialRecord> TrialCache::get(const std::string& key, const Loader& load) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    for (auto it = lru_.begin(); it != lru_.end(); ++it)
      if (it->key == key) {
        lru_.splice(lru_.begin(), lru_, it);
        return it->value;
      }
  }
  std::shared_ptr<const TrialRecord> value = load();
  if (!value) return value;
  const size_t bytes = footprint(*value);
  std::lock_guard<std::mutex> lock(mu_);
  if (bytes > max_bytes_) return value;  // served, not kept
  for (const Entry& e : lru_)
    if (e.key == key) return e.value;  // another request loaded it meanwhile
  lru_.push_front({key, value, bytes});
  bytes_ += bytes;
  while (bytes_ > max_bytes_) {
    bytes_ -= lru_.back().bytes;
    lru_.pop_back();
  }
  return value;
}

size_t TrialCache::bytes() const {
  std::lock_guard<std::mutex> lock(mu_);
  return bytes_;
}

}  // namespace swarm::api

// The decoded recorded trials the API serves (maps, pictures), shared read-only between
// requests and bounded in bytes: least recently used entries go first. A generation's record
// never changes, so an entry never goes stale.
#pragma once

#include <cstddef>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <string>

#include "swarm/generation_result.h"

namespace swarm::api {

class TrialCache {
 public:
  using Loader = std::function<std::shared_ptr<const TrialRecord>()>;
  explicit TrialCache(size_t max_bytes) : max_bytes_(max_bytes) {}
  // The entry for `key`, or load() (outside the lock) and keep it; nullptr if load() gives none.
  std::shared_ptr<const TrialRecord> get(const std::string& key, const Loader& load);
  size_t bytes() const;

  // What a record holds in memory, roughly (the grid and the paths).
  static size_t footprint(const TrialRecord& t);

 private:
  struct Entry {
    std::string key;
    std::shared_ptr<const TrialRecord> value;
    size_t bytes;
  };
  size_t max_bytes_;
  mutable std::mutex mu_;
  std::list<Entry> lru_;  // most recent first
  size_t bytes_ = 0;
};

}  // namespace swarm::api

// Values the API serves that are costly to make (decoded recorded trials, map cells), shared
// read-only between requests and bounded in bytes: least recently used entries go first. A key
// is loaded once however many requests want it at the same time (the others wait for it: 34
// concurrent first requests for one 4M-cell map decoded it 34 times, 900 MB). Values never go
// stale (a generation's record never changes).
#pragma once

#include <cstddef>
#include <functional>
#include <future>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace swarm::api {

template <class T>
class SharedCache {
 public:
  using Loader = std::function<std::shared_ptr<const T>()>;
  using Footprint = std::function<size_t(const T&)>;
  SharedCache(size_t max_bytes, Footprint footprint)
      : max_bytes_(max_bytes), footprint_(std::move(footprint)) {}

  // The entry for `key`, else what load() gives (run once, outside the lock, for all who ask
  // meanwhile; its exception reaches each of them); nullptr if load() gives none.
  std::shared_ptr<const T> get(const std::string& key, const Loader& load) {
    std::shared_future<std::shared_ptr<const T>> pending;
    std::promise<std::shared_ptr<const T>> mine;
    {
      std::lock_guard<std::mutex> lock(mu_);
      for (auto it = lru_.begin(); it != lru_.end(); ++it)
        if (it->key == key) {
          lru_.splice(lru_.begin(), lru_, it);
          return it->value;
        }
      auto l = loading_.find(key);
      if (l != loading_.end()) {
        pending = l->second;
        ++waiters_;
      } else {
        loading_.emplace(key, mine.get_future().share());
      }
    }
    if (pending.valid()) {
      struct Done {
        SharedCache* c;
        ~Done() {
          std::lock_guard<std::mutex> lock(c->mu_);
          --c->waiters_;
        }
      } done{this};
      return pending.get();
    }
    std::shared_ptr<const T> value;
    try {
      value = load();
    } catch (...) {
      mine.set_exception(std::current_exception());
      std::lock_guard<std::mutex> lock(mu_);
      loading_.erase(key);
      throw;
    }
    mine.set_value(value);
    std::lock_guard<std::mutex> lock(mu_);
    loading_.erase(key);
    if (!value) return value;
    const size_t bytes = footprint_(*value);
    if (bytes > max_bytes_) return value;  // served, not kept
    lru_.push_front({key, value, bytes});
    bytes_ += bytes;
    while (bytes_ > max_bytes_) {
      bytes_ -= lru_.back().bytes;
      lru_.pop_back();
    }
    return value;
  }

  size_t bytes() const {
    std::lock_guard<std::mutex> lock(mu_);
    return bytes_;
  }
  // Requests waiting for a load another one runs.
  int waiters() const {
    std::lock_guard<std::mutex> lock(mu_);
    return waiters_;
  }

 private:
  struct Entry {
    std::string key;
    std::shared_ptr<const T> value;
    size_t bytes;
  };
  size_t max_bytes_;
  Footprint footprint_;
  mutable std::mutex mu_;
  std::list<Entry> lru_;  // most recent first
  size_t bytes_ = 0;
  int waiters_ = 0;
  std::map<std::string, std::shared_future<std::shared_ptr<const T>>> loading_;
};

}  // namespace swarm::api

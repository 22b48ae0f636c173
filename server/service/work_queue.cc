#include "service/work_queue.h"

#include <algorithm>

#include "service/log.h"

namespace swarm::service {

namespace {
constexpr auto kStorageRetry = std::chrono::seconds(1);
}

WorkQueue::WorkQueue(int slots, std::string kind) : kind_(std::move(kind)) {
  for (int i = 0; i < std::max(1, slots); ++i) {
    slots_.push_back(std::make_unique<Slot>());
    slots_.back()->index = i;
  }
}

WorkQueue::~WorkQueue() {
  stop();
}

void WorkQueue::start(const std::vector<std::string>& first, Run run, Ended ended) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (started_ || stopping_) return;
    started_ = true;
    run_ = std::move(run);
    ended_ = std::move(ended);
    queue_.insert(queue_.begin(), first.begin(), first.end());  // before anything pushed since
  }
  for (auto& s : slots_) {
    Slot* raw = s.get();
    threads_.emplace_back([this, raw] { serve(*raw); });
  }
}

void WorkQueue::stop() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
    for (auto& s : slots_) s->interrupt = true;
  }
  wake_.notify_all();
  for (auto& t : threads_)
    if (t.joinable()) t.join();
}

void WorkQueue::push_locked(const std::string& id) {
  queue_.push_back(id);
  wake_.notify_all();
}

void WorkQueue::erase_locked(const std::string& id) {
  queue_.erase(std::remove(queue_.begin(), queue_.end(), id), queue_.end());
}

int WorkQueue::position_locked(const std::string& id) const {
  auto it = std::find(queue_.begin(), queue_.end(), id);
  return it == queue_.end() ? 0 : static_cast<int>(it - queue_.begin()) + 1;
}

int WorkQueue::busy_locked() const {
  int n = 0;
  for (const auto& s : slots_) n += !s->id.empty();
  return n;
}

WorkQueue::Slot* WorkQueue::slot_of_locked(const std::string& id) {
  for (auto& s : slots_)
    if (s->id == id) return s.get();
  return nullptr;
}

bool WorkQueue::wait_for_storage(Slot& slot, const std::string& reason, bool first) {
  std::unique_lock<std::mutex> lock(mu_);
  slot.waiting = reason;
  if (first) log_event("storage_wait", slot.id, {{"reason", reason}, {"retry_s", 1}});
  return !wake_.wait_for(lock, kStorageRetry, [&] { return stopping_ || slot.interrupt.load(); });
}

void WorkQueue::storage_done(Slot& slot, bool done) {
  std::lock_guard<std::mutex> lock(mu_);
  if (done && !slot.waiting.empty()) log_event("storage_recovered", slot.id);
  slot.waiting.clear();
}

void WorkQueue::serve(Slot& slot) {
  for (;;) {
    std::string id;
    {
      std::unique_lock<std::mutex> lock(mu_);
      wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      id = queue_.front();
      queue_.pop_front();
      slot.id = id;
      slot.interrupt = false;
    }
    try {
      run_(slot, id);
    } catch (const std::exception& e) {
      // a Run handles its own failures; one that escapes ends the item, never the slot
      log_event(kind_ + "_not_run", id, {{"reason", e.what()}});
    }
    {
      std::lock_guard<std::mutex> lock(mu_);
      slot.id.clear();
    }
    if (ended_) ended_(id);
  }
}

}  // namespace swarm::service

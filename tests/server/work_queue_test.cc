// Tests for server/service/work_queue.cc: the one queue runner of jobs and replays.
#include "service/work_queue.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace swarm::service {
namespace {

using namespace std::chrono_literals;

// Waits (bounded) until `done` holds under `mu`; false when it never did.
template <class Pred>
bool wait_until(std::mutex& mu, std::condition_variable& cv, Pred done) {
  std::unique_lock<std::mutex> lock(mu);
  return cv.wait_for(lock, 30s, done);
}

TEST(WorkQueue, OneSlotRunsTheRecoveredItemsFirstThenTheQueueInOrder) {
  WorkQueue q(1, "test");
  std::mutex mu;
  std::condition_variable cv;
  std::vector<std::string> ran, ended;
  {
    std::lock_guard<std::mutex> lock(q.mutex());
    q.push_locked("c");
    q.push_locked("d");
    EXPECT_EQ(q.position_locked("c"), 1);
    EXPECT_EQ(q.position_locked("d"), 2);
    EXPECT_EQ(q.position_locked("x"), 0);
    q.erase_locked("d");
    EXPECT_EQ(q.queued_locked(), 1);
  }
  q.start(
      {"a", "b"},
      [&](WorkQueue::Slot& slot, const std::string& id) {
        {
          std::lock_guard<std::mutex> lock(q.mutex());
          EXPECT_EQ(slot.id, id);  // the slot names what it runs
          EXPECT_EQ(q.busy_locked(), 1);
        }
        std::lock_guard<std::mutex> lock(mu);
        ran.push_back(id);
      },
      [&](const std::string& id) {
        {
          std::lock_guard<std::mutex> lock(q.mutex());
          EXPECT_EQ(q.slot_of_locked(id), nullptr);  // free again when told it ended
        }
        std::lock_guard<std::mutex> lock(mu);
        ended.push_back(id);
        cv.notify_all();
      });
  ASSERT_TRUE(wait_until(mu, cv, [&] { return ended.size() == 3; }));
  EXPECT_EQ(ran, (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(ended, ran);
}

TEST(WorkQueue, AnItemThatThrowsEndsItselfNotItsSlot) {
  WorkQueue q(1, "test");
  std::mutex mu;
  std::condition_variable cv;
  std::vector<std::string> ended;
  q.start(
      {"bad", "good"},
      [](WorkQueue::Slot&, const std::string& id) {
        if (id == "bad") throw std::runtime_error("broken");
      },
      [&](const std::string& id) {
        std::lock_guard<std::mutex> lock(mu);
        ended.push_back(id);
        cv.notify_all();
      });
  ASSERT_TRUE(wait_until(mu, cv, [&] { return ended.size() == 2; }));
  EXPECT_EQ(ended, (std::vector<std::string>{"bad", "good"}));
}

TEST(WorkQueue, StopInterruptsARunningItemAndAStorageWait) {
  WorkQueue q(2, "test");
  std::mutex mu;
  std::condition_variable cv;
  int waiting = 0, writes = 0;
  bool gave_up = false;
  q.start({"w"}, [&](WorkQueue::Slot& slot, const std::string&) {
    // a write the storage keeps refusing: it waits, retrying, until stop() ends the wait
    const bool done = q.write_or_wait(slot, [&] {
      {
        std::lock_guard<std::mutex> lock(mu);
        ++writes;
        waiting = 1;
        cv.notify_all();
      }
      throw store::StoreError("disk full", SQLITE_FULL);
    });
    std::lock_guard<std::mutex> lock(mu);
    gave_up = !done;
  });
  ASSERT_TRUE(wait_until(mu, cv, [&] { return waiting == 1; }));
  {
    std::unique_lock<std::mutex> lock(q.mutex());
    // (the reason is set once the first retry waits)
    const auto until = std::chrono::steady_clock::now() + 30s;
    while (q.slot(0).waiting.empty() && q.slot(1).waiting.empty() &&
           std::chrono::steady_clock::now() < until) {
      lock.unlock();
      std::this_thread::yield();
      lock.lock();
    }
    const std::string why = q.slot(0).waiting + q.slot(1).waiting;
    EXPECT_NE(why.find("disk full"), std::string::npos) << why;
  }
  q.stop();
  std::lock_guard<std::mutex> lock(mu);
  EXPECT_TRUE(gave_up);
  EXPECT_GE(writes, 1);
}

TEST(WorkQueue, AWriteThatFailsForAnotherReasonIsNotRetried) {
  WorkQueue q(1, "test");
  WorkQueue::Slot& slot = q.slot(0);
  int writes = 0;
  EXPECT_THROW(q.write_or_wait(slot,
                               [&] {
                                 ++writes;
                                 throw store::StoreError("constraint", SQLITE_CONSTRAINT);
                               }),
               store::StoreError);
  EXPECT_EQ(writes, 1);
  EXPECT_TRUE(q.write_or_wait(slot, [&] { ++writes; }));
  EXPECT_EQ(writes, 2);
}

}  // namespace
}  // namespace swarm::service

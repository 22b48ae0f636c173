// Tests for server/api/shared_cache.h: bounded in bytes, least recently used first out, one
// load per key however many ask at once, and a failed load reaches everyone who waited.
#include "api/shared_cache.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

namespace swarm::api {
namespace {

using Cache = SharedCache<std::string>;
size_t length(const std::string& s) {
  return s.size();
}

TEST(SharedCache, KeepsWhatFitsAndDropsTheLeastRecentlyUsed) {
  Cache c(10, length);
  int loads = 0;
  auto load = [&](const std::string& v) {
    return [&loads, v] {
      ++loads;
      return std::make_shared<const std::string>(v);
    };
  };
  EXPECT_EQ(*c.get("a", load("aaaa")), "aaaa");
  EXPECT_EQ(*c.get("b", load("bbbb")), "bbbb");
  EXPECT_EQ(*c.get("a", load("xxxx")), "aaaa");  // kept: not loaded again
  EXPECT_EQ(loads, 2);
  EXPECT_EQ(c.bytes(), 8u);
  c.get("c", load("cccc"));  // 12 bytes: b (least recent) goes
  EXPECT_EQ(c.bytes(), 8u);
  EXPECT_EQ(*c.get("a", load("yyyy")), "aaaa");
  EXPECT_EQ(*c.get("b", load("BBBB")), "BBBB");                                // loaded again
  EXPECT_EQ(*c.get("big", load(std::string(11, 'z'))), std::string(11, 'z'));  // served, not kept
  EXPECT_LE(c.bytes(), 10u);
  EXPECT_EQ(c.get("none", [] { return std::shared_ptr<const std::string>(); }), nullptr);
}

TEST(SharedCache, ConcurrentRequestsForOneKeyLoadItOnce) {
  Cache c(1 << 20, length);
  std::atomic<int> loads{0};
  std::atomic<bool> release{false};
  std::vector<std::thread> threads;
  std::vector<std::shared_ptr<const std::string>> got(16);
  for (int i = 0; i < 16; ++i)
    threads.emplace_back([&, i] {
      got[i] = c.get("k", [&] {
        ++loads;
        while (!release) std::this_thread::yield();  // held until all have asked
        return std::make_shared<const std::string>("v");
      });
    });
  // the first caller loads; the other 15 find it loading and wait
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (c.waiters() < 15 && std::chrono::steady_clock::now() < until) std::this_thread::yield();
  EXPECT_EQ(c.waiters(), 15);
  release = true;
  for (auto& t : threads) t.join();
  EXPECT_EQ(loads.load(), 1);
  for (const auto& g : got) EXPECT_EQ(g.get(), got[0].get());  // one shared value
}

TEST(SharedCache, AFailedLoadReachesEveryWaiterAndIsNotKept) {
  Cache c(1 << 20, length);
  std::atomic<bool> release{false};
  std::atomic<int> started{0}, failed{0};
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i)
    threads.emplace_back([&] {
      try {
        c.get("k", [&]() -> std::shared_ptr<const std::string> {
          ++started;
          while (!release) std::this_thread::yield();
          throw std::runtime_error("no such record");
        });
      } catch (const std::runtime_error&) {
        ++failed;
      }
    });
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (c.waiters() < 3 && std::chrono::steady_clock::now() < until) std::this_thread::yield();
  EXPECT_EQ(c.waiters(), 3);
  EXPECT_EQ(started.load(), 1);
  release = true;
  for (auto& t : threads) t.join();
  EXPECT_EQ(failed.load(), 4);
  EXPECT_EQ(c.waiters(), 0);
  EXPECT_EQ(*c.get("k", [] { return std::make_shared<const std::string>("later"); }), "later");
}

}  // namespace
}  // namespace swarm::api

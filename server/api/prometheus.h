// The server's own measurements for GET /metrics, in the Prometheus text format (0.0.4).
#pragma once

#include <array>
#include <atomic>
#include <map>
#include <mutex>
#include <string>

namespace swarm::api {

class HttpMetrics {
 public:
  void record(int status, double seconds, bool streaming);
  // The http_* families (requests by code, latency histogram).
  std::string text();

  static constexpr std::array<double, 12> kBuckets{0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025,
                                                   0.05,   0.1,   0.25,   0.5,   1.0,  2.5};

 private:
  std::mutex mu_;
  std::map<int, uint64_t> by_code_;
  std::array<uint64_t, kBuckets.size()> buckets_{};
  uint64_t count_ = 0;
  double sum_ = 0.0;
};

}  // namespace swarm::api

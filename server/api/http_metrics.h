// The HTTP side of GET /metrics: requests by status code and the latency histogram.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <mutex>

#include "metrics/registry.h"

namespace swarm::api {

class HttpMetrics {
 public:
  void record(int status, double seconds, bool streaming);
  // The http_* families (a metrics::Registry collector).
  void collect(metrics::Writer& out);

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

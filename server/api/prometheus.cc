#include "api/prometheus.h"

#include <cstdio>

namespace swarm::api {

void HttpMetrics::record(int status, double seconds, bool streaming) {
  std::lock_guard<std::mutex> lock(mu_);
  ++by_code_[status];
  if (streaming) return;  // an event stream lasts as long as its client: not a latency
  for (size_t b = 0; b < kBuckets.size(); ++b)
    if (seconds <= kBuckets[b]) ++buckets_[b];
  ++count_;
  sum_ += seconds;
}

std::string HttpMetrics::text() {
  std::lock_guard<std::mutex> lock(mu_);
  std::string out;
  char line[160];
  out += "# HELP swarmmap_http_requests_total HTTP requests served, by status code.\n";
  out += "# TYPE swarmmap_http_requests_total counter\n";
  for (const auto& [code, n] : by_code_) {
    std::snprintf(line, sizeof line, "swarmmap_http_requests_total{code=\"%d\"} %llu\n", code,
                  static_cast<unsigned long long>(n));
    out += line;
  }
  out +=
      "# HELP swarmmap_http_request_duration_seconds Time to serve a request (event "
      "streams excluded).\n";
  out += "# TYPE swarmmap_http_request_duration_seconds histogram\n";
  for (size_t b = 0; b < kBuckets.size(); ++b) {
    std::snprintf(line, sizeof line,
                  "swarmmap_http_request_duration_seconds_bucket{le=\"%g\"} %llu\n", kBuckets[b],
                  static_cast<unsigned long long>(buckets_[b]));
    out += line;
  }
  std::snprintf(line, sizeof line,
                "swarmmap_http_request_duration_seconds_bucket{le=\"+Inf\"} %llu\n",
                static_cast<unsigned long long>(count_));
  out += line;
  std::snprintf(line, sizeof line, "swarmmap_http_request_duration_seconds_sum %.9g\n", sum_);
  out += line;
  std::snprintf(line, sizeof line, "swarmmap_http_request_duration_seconds_count %llu\n",
                static_cast<unsigned long long>(count_));
  out += line;
  return out;
}

}  // namespace swarm::api

#include "api/http_metrics.h"

#include <string>
#include <vector>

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

void HttpMetrics::collect(metrics::Writer& out) {
  std::lock_guard<std::mutex> lock(mu_);
  out.family("swarmmap_http_requests_total", "HTTP requests served, by status code.",
             metrics::Type::kCounter);
  for (const auto& [code, n] : by_code_)
    out.sample(static_cast<double>(n), {{"code", std::to_string(code)}});
  out.histogram("swarmmap_http_request_duration_seconds",
                "Time to serve a request (event streams excluded).",
                std::vector<double>(kBuckets.begin(), kBuckets.end()),
                std::vector<uint64_t>(buckets_.begin(), buckets_.end()), sum_, count_);
}

}  // namespace swarm::api

// `swarmmap bench --http URL`: a fixed-rate HTTP load on a running server (http_load.cc).
#pragma once

#include <string>
#include <vector>

namespace swarm::cli {

// GETs `paths` round robin at `rate` per second for `seconds` over `connections` keep-alive
// connections; prints the latency quantiles (from each request's scheduled time), the statuses,
// reconnects and the kernel's listen overflows. Returns 0 if every answer was 2xx, else 1.
int bench_http(const std::string& url, const std::vector<std::string>& paths, double rate,
               double seconds, int connections, bool as_json);

}  // namespace swarm::cli

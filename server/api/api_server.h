// The REST API of swarmmapd (resource-oriented, Google AIP style) on cpp-httplib: jobs, their
// generations, genomes, maps and metrics, replays, arenas and presets, live events (SSE),
// health and Prometheus metrics. Every route is documented in README.md.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "config/server_json.h"
#include "dds/publisher.h"
#include "metrics/registry.h"
#include "render/render_service.h"
#include "service/event_hub.h"
#include "service/job_manager.h"
#include "service/replay_runner.h"
#include "store/store.h"

namespace swarm::api {

class ApiServer {
 public:
  // `dds` (may be null) for its counters in /metrics; `renderer` (may be null: images then
  // answer 503) for the PNG endpoints.
  ApiServer(const config::ServerConfig& config, store::Store& store, service::JobManager& jobs,
            service::ReplayRunner& replays, service::EventHub& hub,
            const dds::Publisher* dds = nullptr, render::RenderService* renderer = nullptr);
  ~ApiServer();
  ApiServer(const ApiServer&) = delete;
  ApiServer& operator=(const ApiServer&) = delete;

  // Binds the configured address and port (0 = any free one); returns the port, or -1.
  int bind();
  // Serves until stop() (from another thread or a signal handler's watcher).
  void serve();
  void stop();
  // Before serve(): more families for GET /metrics, appended to ours (e.g. the MPI
  // evaluator's counters), called on each scrape from an HTTP thread.
  void add_metrics(metrics::Registry::Collector collector);
  // Serves an already connected socket (one end of a socketpair) as if it had connected: for
  // in-process clients (the HTTP fuzzer). Works before serve() too.
  void adopt_connection(int fd);
  // The API's routes as registered, (method, path pattern as a regular expression): for the
  // tests that go over every route.
  std::vector<std::pair<std::string, std::string>> route_table() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarm::api

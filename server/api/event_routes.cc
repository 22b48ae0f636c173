// Server-Sent Events: one job's generations and states, the job list, one replay's states.
#include "api/server_impl.h"

#include <chrono>
#include <thread>

namespace swarm::api {

void ApiServer::Impl::events_route() {
  svr.Get(
      std::string("/v1/jobs/") + kId + "/events", wrap([this](const Request& req, Response& res) {
        const store::JobRecord j = job_or_404(req.matches[1]);
        int from = 0;
        if (req.has_header("Last-Event-ID")) {
          const std::string v = req.get_header_value("Last-Event-ID");
          int last = -1;
          const auto r = std::from_chars(v.data(), v.data() + v.size(), last);
          if (r.ec == std::errc() && r.ptr == v.data() + v.size() && last >= 0) from = last + 1;
        }
        const int max_streams = cfg.limits.max_event_streams;
        if (++streams > max_streams) {
          --streams;
          throw ApiError{429, "too many open event streams; retry later", {}};
        }
        res.set_header("Cache-Control", "no-cache");
        res.set_header("X-Accel-Buffering", "no");
        const std::string id = j.id;
        res.set_chunked_content_provider(
            "text/event-stream",
            [this, id, next = from, last_state = std::string()](size_t,
                                                                httplib::DataSink& sink) mutable {
              auto send = [&](const std::string& text) {
                return sink.write(text.data(), text.size());
              };
              // a retry hint for EventSource, then the backlog, then live events
              if (!send("retry: 2000\n\n")) return false;
              for (;;) {
                if (hub.is_shutdown()) break;
                const uint64_t seen = hub.version(id);
                auto job = store.job(id);
                if (!job) {
                  send("event: deleted\ndata: {\"id\":\"" + id + "\"}\n\n");
                  break;
                }
                for (;;) {
                  auto gens = store.generations(id, next, 100);
                  if (gens.empty()) break;
                  for (const auto& g : gens) {
                    if (!send("id: " + std::to_string(g.generation) +
                              "\nevent: generation\ndata: " + generation_json(g).dump() + "\n\n"))
                      return false;
                    next = g.generation + 1;
                  }
                }
                const std::string state = store::state_name(job->state);
                if (state != last_state) {
                  if (!send("event: state\ndata: " + job_resource(*job, false).dump() + "\n\n"))
                    return false;
                  last_state = state;
                }
                if (store::is_terminal(job->state) && next >= job->generations_done) {
                  send("event: end\ndata: {}\n\n");
                  break;
                }
                if (hub.wait(id, seen, std::chrono::seconds(15)) == seen && !hub.is_shutdown()) {
                  if (!send(": keep-alive\n\n")) return false;
                }
              }
              sink.done();
              return true;
            },
            [this](bool) { --streams; });
      }));
}

// The other event streams: every job (the dashboard's list) and one replay. Both re-read the
// store when the hub says something changed, like the job stream.
void ApiServer::Impl::more_event_routes() {
  auto open_stream = [this](Response& res) {
    if (++streams > cfg.limits.max_event_streams) {
      --streams;
      throw ApiError{429, "too many open event streams; retry later", {}};
    }
    res.set_header("Cache-Control", "no-cache");
    res.set_header("X-Accel-Buffering", "no");
  };
  svr.Get(
      "/v1/events", wrap([this, open_stream](const Request& req, Response& res) {
        const int size = page_size(req, cfg.limits);
        open_stream(res);
        res.set_chunked_content_provider(
            "text/event-stream",
            [this, size](size_t, httplib::DataSink& sink) {
              auto send = [&](const std::string& t) { return sink.write(t.data(), t.size()); };
              if (!send("retry: 2000\n\n")) return false;
              while (!hub.is_shutdown()) {
                const uint64_t seen = hub.version(jobs::EventHub::kAny);
                json list = json::array();
                for (const auto& j : store.jobs(0, size, std::nullopt))
                  list.push_back(job_resource(j, false));
                const json body = {{"jobs", list}, {"total_size", store.count_jobs(std::nullopt)}};
                if (!send("event: jobs\ndata: " + body.dump() + "\n\n")) return false;
                if (hub.wait(jobs::EventHub::kAny, seen, std::chrono::seconds(15)) == seen) {
                  if (!hub.is_shutdown() && !send(": keep-alive\n\n")) return false;
                } else {
                  // a burst of changes (generations of quick jobs) becomes one update
                  std::this_thread::sleep_for(std::chrono::milliseconds(200));
                }
              }
              sink.done();
              return true;
            },
            [this](bool) { --streams; });
      }));
  svr.Get(std::string("/v1/replays/") + kId + "/events",
          wrap([this, open_stream](const Request& req, Response& res) {
            const std::string id = req.matches[1];
            if (!store.replay(id)) throw not_found("replay " + id);
            open_stream(res);
            res.set_chunked_content_provider(
                "text/event-stream",
                [this, id, last = std::string()](size_t, httplib::DataSink& sink) mutable {
                  auto send = [&](const std::string& t) { return sink.write(t.data(), t.size()); };
                  if (!send("retry: 2000\n\n")) return false;
                  while (!hub.is_shutdown()) {
                    const uint64_t seen = hub.version(id);
                    auto r = store.replay(id);
                    if (!r) break;
                    const std::string state = store::state_name(r->state);
                    if (state != last) {
                      if (!send("event: state\ndata: " + replay_json(*r, false).dump() + "\n\n"))
                        return false;
                      last = state;
                    }
                    if (store::is_terminal(r->state)) {
                      send("event: end\ndata: {}\n\n");
                      break;
                    }
                    if (hub.wait(id, seen, std::chrono::seconds(15)) == seen &&
                        !hub.is_shutdown() && !send(": keep-alive\n\n"))
                      return false;
                  }
                  sink.done();
                  return true;
                },
                [this](bool) { --streams; });
          }));
}

}  // namespace swarm::api

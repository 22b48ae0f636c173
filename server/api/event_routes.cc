// Server-Sent Events: one job's generations and states, the job list, one replay's states.
#include "api/server_impl.h"
#include "service/log.h"

#include <algorithm>
#include <chrono>
#include <functional>
#include <optional>
#include <thread>

namespace swarm::api {

namespace {
using Clock = std::chrono::steady_clock;

// A stream says something at least once a heartbeat (limits.event_heartbeat_s), so that a
// client that left is noticed (by the failed write) within it, whatever the job does.
Clock::duration heartbeat_of(const config::ServerLimits& l) {
  return std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(l.event_heartbeat_s));
}

// Writes a stream's events and remembers when it last wrote.
class SseWriter {
 public:
  SseWriter(httplib::DataSink& sink, Clock::duration heartbeat)
      : sink_(sink), heartbeat_(heartbeat) {}
  bool send(const std::string& text) {
    last_ = Clock::now();
    return sink_.write(text.data(), text.size());
  }
  // A comment line when the stream has been quiet for a heartbeat; false when the client left.
  bool heartbeat() {
    if (Clock::now() - last_ < heartbeat_) return true;
    return send(": keep-alive\n\n");
  }
  Clock::duration period() const { return heartbeat_; }

 private:
  httplib::DataSink& sink_;
  const Clock::duration heartbeat_;
  Clock::time_point last_ = Clock::now();
};
// Waits up to a heartbeat for a change of `id` (its new version, or `seen`), looking every
// second whether the client is still there: one that left frees its stream slot within a second
// (it held it for up to a heartbeat, and a dashboard reloading 8 times got 429). nullopt: it
// left.
std::optional<uint64_t> wait_for_change(service::EventHub& hub, const std::string& id,
                                        uint64_t seen, httplib::DataSink& sink,
                                        Clock::duration heartbeat) {
  const auto until = Clock::now() + heartbeat;
  for (;;) {
    const auto left = until - Clock::now();
    if (left <= Clock::duration::zero() || hub.is_shutdown()) return seen;
    const auto slice = std::max(std::chrono::milliseconds(1),
                                std::chrono::duration_cast<std::chrono::milliseconds>(
                                    std::min<Clock::duration>(left, std::chrono::seconds(1))));
    const uint64_t v = hub.wait(id, seen, slice);
    // (also after a change: a stream that skips the changes, Last-Event-ID ahead, writes nothing)
    if (!sink.is_writable()) return std::nullopt;
    if (v != seen) return v;
  }
}

// A damaged record on a stream: an `error` event with the API's error body (DATA_LOSS naming
// the record), as a request for it would answer.
std::string error_event(const ApiError& e) {
  return "event: error\ndata: " + error_body(e).dump() + "\n\n";
}

// What a stream's emit step did: wrote what changed and goes on, wrote its last event, or
// found the client gone (a write failed).
enum class Emitted { kMore, kEnd, kGone };

// The one event-stream loop: a retry hint, then emit() at once and after every change of
// `watch` in the hub (re-reading the store: nothing is queued per client), keep-alive comments
// while quiet, until emit() ends the stream, the client leaves or the hub shuts down. A burst of
// changes is gathered for `coalesce` before emit() runs again. A record that emit() cannot read
// (damaged, or a defect) ends the stream with an error event; the server goes on.
bool run_stream(service::EventHub& hub, httplib::DataSink& sink, const std::string& watch,
                Clock::duration heartbeat, Clock::duration coalesce,
                const std::function<Emitted(SseWriter&)>& emit_step) {
  SseWriter out(sink, heartbeat);
  auto emit = [&](SseWriter& w) {
    try {
      return emit_step(w);
    } catch (const store::DataLoss& e) {
      w.send(error_event(data_loss(e.record, e.what())));
    } catch (const std::exception& e) {
      service::log_event("stream_failed", watch, {{"error", e.what()}});
      w.send(error_event({500, "internal error", {}}));
    }
    return Emitted::kEnd;
  };
  if (!out.send("retry: 2000\n\n")) return false;
  // (the version is read before the store, so that no change between them is missed)
  uint64_t seen = hub.version(watch);
  for (Emitted e = emit(out); e != Emitted::kEnd;) {
    if (e == Emitted::kGone) return false;
    if (hub.is_shutdown()) break;
    const auto now = wait_for_change(hub, watch, seen, sink, out.period());
    if (!now) return false;
    // (also while changes come that this client skips: Last-Event-ID ahead)
    if (!hub.is_shutdown() && !out.heartbeat()) return false;
    if (*now == seen) continue;
    if (coalesce > Clock::duration::zero()) std::this_thread::sleep_for(coalesce);
    seen = hub.version(watch);
    e = emit(out);
  }
  sink.done();
  return true;
}
}  // namespace

void ApiServer::Impl::open_stream(const Request& req, Response& res) {
  std::lock_guard<std::mutex> lock(streams_mu);
  const int per_client = cfg.limits.max_event_streams_per_client;
  int& mine = client_streams[req.remote_addr];
  if (streams.load() >= cfg.limits.max_event_streams || mine >= per_client) {
    if (mine == 0) client_streams.erase(req.remote_addr);
    // closed after the answer: a refused client must not hold an HTTP thread while it idles
    res.set_header("Connection", "close");
    res.set_header("Retry-After", "2");
    throw ApiError{429,
                   streams.load() >= cfg.limits.max_event_streams
                       ? "too many open event streams (limits.max_event_streams = " +
                             std::to_string(cfg.limits.max_event_streams) + "); retry later"
                       : "too many event streams from this client "
                         "(limits.max_event_streams_per_client = " +
                             std::to_string(per_client) + ")",
                   {}};
  }
  ++mine;
  ++streams;
  res.set_header("Cache-Control", "no-cache");
  res.set_header("X-Accel-Buffering", "no");
}

void ApiServer::Impl::close_stream(const std::string& client) {
  std::lock_guard<std::mutex> lock(streams_mu);
  --streams;
  auto it = client_streams.find(client);
  if (it != client_streams.end() && --it->second <= 0) client_streams.erase(it);
}

void ApiServer::Impl::events_route() {
  get(std::string("/v1/jobs/") + kId + "/events", wrap([this](const Request& req, Response& res) {
        const store::JobRecord j = job_or_404(req.matches[1]);
        int from = 0;
        if (req.has_header("Last-Event-ID")) {
          const std::string v = req.get_header_value("Last-Event-ID");
          int last = -1;
          const auto r = std::from_chars(v.data(), v.data() + v.size(), last);
          if (r.ec == std::errc() && r.ptr == v.data() + v.size() && last >= 0) from = last + 1;
        }
        open_stream(req, res);
        const std::string id = j.id;
        res.set_chunked_content_provider(
            "text/event-stream",
            never_throws(
                "job " + id + " events",
                [this, id, next = from, last_state = std::string()](
                    size_t, httplib::DataSink& sink) mutable {
                  // the backlog, then live events
                  return run_stream(
                      hub, sink, id, heartbeat_of(cfg.limits), {}, [&](SseWriter& out) {
                        auto job = store.job(id);
                        if (!job) {
                          out.send("event: deleted\ndata: {\"id\":\"" + id + "\"}\n\n");
                          return Emitted::kEnd;
                        }
                        for (;;) {
                          const auto gens = store.generations(id, next, 100);
                          // (a damaged generation is named in its place and skipped)
                          for (const std::string& record : gens.damaged)
                            if (!out.send(
                                    error_event(data_loss(record, store::DataLoss(record).what()))))
                              return Emitted::kGone;
                          for (const auto& g : gens.records)
                            if (!out.send("id: " + std::to_string(g.generation) +
                                          "\nevent: generation\ndata: " +
                                          generation_json(g).dump() + "\n\n"))
                              return Emitted::kGone;
                          next = static_cast<int>(gens.last_key) + 1;
                          if (!gens.more) break;
                        }
                        const std::string state = store::state_name(job->state);
                        if (state != last_state) {
                          if (!out.send("event: state\ndata: " + job_resource(*job, false).dump() +
                                        "\n\n"))
                            return Emitted::kGone;
                          last_state = state;
                        }
                        if (store::is_terminal(job->state) && next >= job->generations_done) {
                          out.send("event: end\ndata: {}\n\n");
                          return Emitted::kEnd;
                        }
                        return Emitted::kMore;
                      });
                }),
            [this, client = req.remote_addr](bool) { close_stream(client); });
      }));
}

// The other event streams: every job (the dashboard's list) and one replay. Both re-read the
// store when the hub says something changed, like the job stream.
void ApiServer::Impl::more_event_routes() {
  get("/v1/events", wrap([this](const Request& req, Response& res) {
        const int size = page_size(req, cfg.limits);
        const bool newest = newest_first(req);
        open_stream(req, res);
        res.set_chunked_content_provider(
            "text/event-stream",
            never_throws("job list events",
                         [this, size, newest](size_t, httplib::DataSink& sink) {
                           // the list at once, then again after every change, and only then: a
                           // quiet period gets keep-alive comments; a burst of changes (generations
                           // of quick jobs) becomes one update; a change that leaves the list as it
                           // was sent (a job's own late records) sends nothing
                           std::string sent;
                           return run_stream(
                               hub, sink, service::EventHub::kAny, heartbeat_of(cfg.limits),
                               std::chrono::milliseconds(200), [&](SseWriter& out) {
                                 json list = json::array();
                                 const auto page = store.jobs(0, size, std::nullopt, newest);
                                 for (const auto& j : page.records)
                                   list.push_back(job_resource(j, false));
                                 json body = {{"jobs", list},
                                              {"total_size", store.count_jobs(std::nullopt)},
                                              {"running_jobs", jobs.running_jobs()},
                                              {"max_running_jobs", jobs.max_running_jobs()}};
                                 if (!page.damaged.empty()) body["damaged_records"] = page.damaged;
                                 std::string text = "event: jobs\ndata: " + body.dump() + "\n\n";
                                 if (text == sent) return Emitted::kMore;
                                 sent = std::move(text);
                                 return out.send(sent) ? Emitted::kMore : Emitted::kGone;
                               });
                         }),
            [this, client = req.remote_addr](bool) { close_stream(client); });
      }));
  get(std::string("/v1/replays/") + kId + "/events",
      wrap([this](const Request& req, Response& res) {
        const std::string id = req.matches[1];
        if (!store.replay(id)) throw not_found("replay " + id);
        open_stream(req, res);
        res.set_chunked_content_provider(
            "text/event-stream",
            never_throws("replay " + id + " events",
                         [this, id, last = std::string()](size_t, httplib::DataSink& sink) mutable {
                           return run_stream(
                               hub, sink, id, heartbeat_of(cfg.limits), {}, [&](SseWriter& out) {
                                 auto r = store.replay(id);
                                 if (!r) return Emitted::kEnd;
                                 const std::string state = store::state_name(r->state);
                                 if (state != last) {
                                   if (!out.send("event: state\ndata: " +
                                                 replay_json(*r, false).dump() + "\n\n"))
                                     return Emitted::kGone;
                                   last = state;
                                 }
                                 if (store::is_terminal(r->state)) {
                                   out.send("event: end\ndata: {}\n\n");
                                   return Emitted::kEnd;
                                 }
                                 return Emitted::kMore;
                               });
                         }),
            [this, client = req.remote_addr](bool) { close_stream(client); });
      }));
}

void ApiServer::Impl::log_stream_failure(const std::string& what, const std::string& error) {
  service::log_event("stream_failed", what, {{"error", error}});
}

}  // namespace swarm::api

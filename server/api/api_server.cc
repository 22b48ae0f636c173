// The server itself: construction, binding, the routes table, health, metrics and the catalogue.
#include "api/request_guard.h"
#include "api/server_impl.h"
#include "service/log.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "config/arena_json.h"
#include "config/genome_json.h"
#include "config/job_json.h"
#include "config/json_reader.h"

namespace swarm::api {

namespace {
thread_local std::chrono::steady_clock::time_point t_request_start;
thread_local bool t_request_started = false;
}  // namespace

ApiServer::ApiServer(const config::ServerConfig& config, store::Store& store,
                     service::JobManager& jobs, service::ReplayRunner& replays,
                     service::EventHub& hub, const dds::Publisher* dds,
                     render::RenderService* renderer)
    : impl_(std::make_unique<Impl>(config, store, jobs, replays, hub, dds, renderer)) {
  impl_->routes();
  impl_->add_collectors();
}

ApiServer::~ApiServer() {
  stop();
}

int ApiServer::bind() {
  return impl_->svr.bind_exclusive(impl_->cfg.bind, impl_->cfg.port);
}

void ApiServer::serve() {
  impl_->svr.listen_after_bind();
  impl_->svr.close_connections();
}

void ApiServer::adopt_connection(int fd) {
  impl_->svr.adopt(fd);
}

void ApiServer::add_metrics(metrics::Registry::Collector collector) {
  impl_->registry.add(std::move(collector));
}

std::vector<std::pair<std::string, std::string>> ApiServer::route_table() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const Impl::Route& r : impl_->api_routes) out.emplace_back(r.method, r.pattern);
  return out;
}

void ApiServer::stop() {
  if (impl_->svr.is_running()) impl_->svr.stop();
}

void ApiServer::Impl::routes() {
  // bound to a loopback address: only loopback Host names are served (DNS rebinding)
  loopback_only = is_loopback_host(cfg.bind) || cfg.bind == "::1";
  auth = {cfg.auth.token, cfg.auth.reads};
  // (threads, timeouts and keep-alive are the connection loop's: guarded_server.h)
  svr.set_tcp_nodelay(true);
  svr.set_payload_max_length(cfg.limits.max_body_bytes);

  svr.set_pre_routing_handler([this](const Request& req, Response& res) {
    t_request_start = std::chrono::steady_clock::now();
    t_request_started = true;
    // Before the body is read: a body the server would refuse is refused at once, instead of
    // after the read timeout (a POST without Content-Length waited 10 s for a 400), and the
    // connection is closed since its body was not read.
    if (auto refusal = refuse_before_body(req, cfg.limits.max_body_bytes)) {
      send_error(res, *refusal);
      res.set_header("Connection", "close");
      return httplib::Server::HandlerResponse::Handled;
    }
    if (auto refusal = refuse_cross_site(req, loopback_only)) {
      send_error(res, *refusal);
      return httplib::Server::HandlerResponse::Handled;
    }
    if (auto refusal = refuse_unauthenticated(req, auth)) {
      send_error(res, *refusal);
      res.set_header("WWW-Authenticate", www_authenticate(req));
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  svr.set_logger([this](const Request&, const Response& res) {
    double s = 0.0;
    if (t_request_started)
      s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_request_start).count();
    t_request_started = false;
    http.record(res.status, s, res.get_header_value("Content-Type") == "text/event-stream");
  });
  // no route, or httplib refused the request itself (413, 400): a JSON error all the same
  svr.set_error_handler([this](const Request& req, Response& res) {
    if (!res.body.empty()) return;
    std::string msg;
    switch (res.status) {
      case 404:
        return send_no_route(req, res);
      case 413:
        msg = "request body larger than the server's limit";
        break;
      case 405:
        msg = "method not allowed";
        break;
      case 400:
        msg = "malformed HTTP request (a POST needs a body or Content-Length: 0)";
        break;
      default:
        msg = "the request could not be served";
    }
    send_error(res, {res.status, msg, {}});
  });
  svr.set_exception_handler([](const Request& req, Response& res, std::exception_ptr ep) {
    std::string what = "unknown exception";
    try {
      if (ep) std::rethrow_exception(ep);
    } catch (const store::DataLoss& e) {
      send_error(res, data_loss(e.record, e.what()));
      return;
    } catch (const store::StoreError& e) {
      if (e.storage_unavailable()) {
        send_error(res, storage_unavailable(e.full(), e.what()));
        res.set_header("Retry-After", "5");
        return;
      }
      what = e.what();
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    // the log gets the details; the client gets no paths or internals
    service::log_event("request_failed", req.method + " " + req.path, {{"error", what}});
    send_error(res, {500, "internal error", {}});
  });

  get("/healthz", [this](const Request&, Response& res) {
    // degraded while the store's writes fail (a full disk or quota, an I/O error): jobs wait
    // for it, and submissions get 507/503
    const store::WriteHealth h = store.write_health();
    if (!h.ok)
      return send_json(res, 503,
                       {{"status", "degraded"},
                        {"reason", "the database cannot be written: " + h.reason},
                        {"since", h.since}});
    json body = {{"status", "ok"}};
    // records that failed their checksum (at the start-up scan or when read): not served
    const std::vector<std::string> damaged = store.damaged_records();
    if (!damaged.empty()) body["damaged_records"] = damaged;
    send_json(res, 200, body);
  });
  // what a client must present (the dashboard asks for the token when it is needed)
  get("/v1/auth", [this](const Request& req, Response& res) {
    const std::string given = presented_token(req);
    send_json(res, 200,
              {{"token_required",
                {{"writes", !auth.token.empty()}, {"reads", !auth.token.empty() && auth.reads}}},
               {"authenticated", !given.empty() && token_matches(given, auth.token)}});
  });
  get("/metrics", [this](const Request&, Response& res) {
    res.set_content(registry.text(), "text/plain; version=0.0.4");
  });
  image_routes();  // before the JSON routes: "/v1/arenas/x.png" is not an arena named "x.png"
  catalogue_routes();
  contract_routes();
  jobs_routes();
  job_result_routes();
  events_route();
  more_event_routes();
  replay_routes();

  // last: every other GET is the dashboard's (static_files.h says what is served)
  svr.Get(R"(/.*)", [this](const Request& req, Response& res) {
    auto file = web.find(req.path);
    if (!file) return send_no_route(req, res);
    res.set_header("Cache-Control", "no-cache");
    res.set_header("X-Content-Type-Options", "nosniff");
    res.set_content(std::move(file->body), file->content_type);
  });
}

void ApiServer::Impl::send_no_route(const Request& req, Response& res) {
  const std::string allowed = allowed_methods(req.path);
  if (!allowed.empty()) {
    res.set_header("Allow", allowed);
    return send_error(res, {405,
                            req.method + " is not allowed on " + service::log_text(req.path) +
                                " (it takes " + allowed + ")",
                            {}});
  }
  // the nearest collection, for a typo in it ("/v1/jbos/..." -> "/v1/jobs")
  std::vector<std::string> collections;
  for (const Route& r : api_routes) {
    const size_t end = r.pattern.find_first_of("/:(", 4);
    const std::string c = r.pattern.substr(0, end);
    if (std::find(collections.begin(), collections.end(), c) == collections.end())
      collections.push_back(c);
  }
  const size_t end = req.path.find_first_of("/:", 4);
  const std::string near = config::closest_name(req.path.substr(0, end), collections);
  send_error(res, {404,
                   "no resource at " + service::log_text(req.path) +
                       (near.empty() ? "" : "; did you mean " + near + "?") +
                       " (the API is listed in README.md and at GET /v1/presets, /v1/jobs, "
                       "/v1/replays, /v1/arenas, /v1/genomes)",
                   {}});
}

void ApiServer::Impl::add_collectors() {
  using metrics::Type;
  using metrics::Writer;
  registry.add([this](Writer& out) { http.collect(out); });
  registry.add([this](Writer& out) {
    out.family("swarmmap_jobs", "Jobs by state.", Type::kGauge);
    for (JobState s : {JobState::kQueued, JobState::kRunning, JobState::kPaused,
                       JobState::kSucceeded, JobState::kFailed, JobState::kCancelled})
      out.sample(static_cast<double>(store.count_jobs(s)), {{"state", store::state_name(s)}});
    double eps = 0.0;
    for (const auto& j : store.jobs(0, 1000, JobState::kRunning).records) eps += j.evals_per_s;
    out.counter("swarmmap_generations_total", "Generations committed by this process.",
                static_cast<double>(jobs.generations_committed()));
    out.gauge("swarmmap_evaluations_per_second",
              "Trials per second of the running jobs' latest generations.", eps);
    out.counter("swarmmap_replays_completed_total", "Replays finished by this process.",
                static_cast<double>(replays.completed()));
    out.gauge("swarmmap_event_streams", "Open event streams.", streams.load());
  });
  // the process's memory (Prometheus' standard name; VmHWM: the peak since start)
  registry.add([](Writer& out) {
    std::ifstream status("/proc/self/status");
    long long rss_kb = -1, hwm_kb = -1;
    for (std::string l; std::getline(status, l);) {
      if (l.rfind("VmRSS:", 0) == 0) rss_kb = std::atoll(l.c_str() + 6);
      if (l.rfind("VmHWM:", 0) == 0) hwm_kb = std::atoll(l.c_str() + 6);
    }
    out.gauge("process_resident_memory_bytes", "Resident memory size in bytes.",
              static_cast<double>(rss_kb * 1024));
    out.gauge("swarmmap_process_peak_resident_memory_bytes",
              "The largest resident memory size since start.", static_cast<double>(hwm_kb * 1024));
  });
  registry.add([this](Writer& out) {
    const ConnectionCounters cc = svr.counters();
    out.gauge("swarmmap_http_connections", "Open HTTP connections.", cc.open);
    out.counter("swarmmap_http_connections_accepted_total", "Connections accepted.",
                static_cast<double>(cc.accepted));
    out.family("swarmmap_http_refused_total", "Requests the connection loop refused, by reason.",
               Type::kCounter)
        .sample(static_cast<double>(cc.busy), {{"reason", "max_connections"}})
        .sample(static_cast<double>(cc.client_busy), {{"reason", "max_connections_per_client"}})
        .sample(static_cast<double>(cc.header_timeout), {{"reason", "timeout"}})
        .sample(static_cast<double>(cc.header_too_large), {{"reason", "header_too_large"}})
        .sample(static_cast<double>(cc.body_too_large), {{"reason", "body_too_large"}})
        .sample(static_cast<double>(cc.malformed), {{"reason", "malformed"}});
  });
  registry.add([this](Writer& out) {
    if (!dds) return;
    const dds::PublishCounters c = dds->counters();
    out.family("swarmmap_dds_samples_total", "Samples published over DDS, by kind.", Type::kCounter)
        .sample(static_cast<double>(c.progress), {{"kind", "progress"}})
        .sample(static_cast<double>(c.maps), {{"kind", "map"}})
        .sample(static_cast<double>(c.poses), {{"kind", "poses"}});
    out.counter("swarmmap_dds_write_failures_total", "Failed DDS writes.",
                static_cast<double>(c.failures));
  });
}

namespace {
// What a list of genomes shows of each.
json genome_summary_json(const std::string& name, const config::GenomeFile& g) {
  const NetworkShape& n = g.job.network;
  return {{"name", name},
          {"job", g.job.name},
          {"fitness", g.fitness},
          {"fitness_function", fitness_name(g.job.fitness.kind)},
          {"network",
           {{"type", network_type_name(n.type)},
            {"inputs", n.inputs},
            {"hidden", n.hidden},
            {"outputs", n.outputs},
            {"rab_inputs", n.rab_inputs}}},
          {"robots", g.job.sim.robots},
          {"seed", g.job.seed},
          {"generation", g.generation},
          {"provenance", g.provenance}};
}
}  // namespace

void ApiServer::Impl::catalogue_routes() {
  get("/v1/arenas", wrap([](const Request&, Response& res) {
        json list = json::array();
        for (const auto& name : config::builtin_arena_names()) {
          auto a = config::load_arena(name);
          if (a.ok()) list.push_back(config::arena_to_json(a.value));
        }
        send_json(res, 200, {{"arenas", list}});
      }));
  get("/v1/arenas/([A-Za-z0-9_-]{1,64})", wrap([](const Request& req, Response& res) {
        const std::string name = req.matches[1];
        auto a = config::load_builtin_arena(name);  // (a name only: never a file)
        if (a.ok()) return send_json(res, 200, config::arena_to_json(a.value));
        throw not_found("arena " + name);
      }));
  get("/v1/presets", wrap([](const Request&, Response& res) {
        json list = json::array();
        for (const auto& f : config::builtin_job_files()) {
          json doc = json::parse(f.text);
          auto resolved = config::parse_job(f.text);
          list.push_back(
              {{"name", f.name},
               {"description", doc.value("description", "")},
               {"document", doc},
               {"spec", resolved.ok() ? config::job_to_json(resolved.value) : json(nullptr)}});
        }
        send_json(res, 200, {{"presets", list}});
      }));
  // the genomes shipped in configs/genomes: a summary each, then the documents by name
  get("/v1/genomes", wrap([](const Request&, Response& res) {
        json list = json::array();
        for (const auto& name : config::builtin_genome_names()) {
          auto g = config::load_builtin_genome(name);
          if (g.ok()) list.push_back(genome_summary_json(name, g.value));
        }
        send_json(res, 200, {{"genomes", list}});
      }));
  get("/v1/genomes/([A-Za-z0-9_-]{1,64})", wrap([](const Request& req, Response& res) {
        const std::string name = req.matches[1];
        auto g = config::load_builtin_genome(name);
        if (g.ok()) return send_json(res, 200, config::genome_to_json(g.value));
        throw not_found("genome " + name);
      }));
}

}  // namespace swarm::api

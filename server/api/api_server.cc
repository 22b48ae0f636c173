#include "api/api_server.h"

// httplib.h defines _res (resolv.h); keep it in this file only
#include <httplib.h>

#include <charconv>
#include <chrono>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <mutex>
#include <regex>
#include <thread>

#include "api/errors.h"
#include "api/prometheus.h"
#include "api/resources.h"
#include "config/arena_json.h"
#include "config/genome_json.h"
#include "config/job_json.h"
#include "config/json_reader.h"
#include "config/map_json.h"
#include "config/replay_json.h"
#include "jobs/results.h"
#include "render/map_scene.h"
#include "swarm/simulation.h"

namespace swarm::api {

using httplib::Request;
using httplib::Response;
using nlohmann::json;
using store::JobState;

namespace {

constexpr const char* kJson = "application/json";
constexpr const char* kId = "([A-Za-z0-9_-]{1,64})";
constexpr size_t kMaxRequestIdBytes = 128;
constexpr double kMaxTrajectoryRows = 5e5;  // robots x steps x runs kept in a replay's result
constexpr size_t kMapCacheEntries = 32;

thread_local std::chrono::steady_clock::time_point t_request_start;
thread_local bool t_request_started = false;

void send_json(Response& res, int code, const json& body) {
  res.status = code;
  res.set_content(body.dump(), kJson);
}

void send_error(Response& res, const ApiError& e, bool aborted = false) {
  send_json(res, e.code, error_body(e, aborted));
}

// A conflict with the resource's current state (409 FAILED_PRECONDITION) or with another
// request (409 ABORTED).
struct Conflict {
  std::string message;
  bool aborted = false;
};

// Strict non-negative integer query parameters; absent = fallback.
int64_t query_int(const Request& req, const char* name, int64_t fallback, int64_t lo, int64_t hi) {
  if (!req.has_param(name)) return fallback;
  const std::string v = req.get_param_value(name);
  int64_t x = 0;
  const auto r = std::from_chars(v.data(), v.data() + v.size(), x);
  if (r.ec != std::errc() || r.ptr != v.data() + v.size() || x < lo || x > hi)
    throw invalid_field(
        name, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return x;
}

// AIP-158: page_size 0 or absent = the default, larger than the maximum = the maximum.
int page_size(const Request& req, const config::ServerLimits& l) {
  const int64_t n = query_int(req, "page_size", 0, 0, INT32_MAX);
  if (n == 0) return l.default_page_size;
  return static_cast<int>(std::min<int64_t>(n, l.max_page_size));
}

// Page tokens are opaque to clients: hex of "<kind>/<position>/<context>", where the context
// (the filter) must be the same as in the request that produced the token.
std::string make_token(const std::string& kind, int64_t position, const std::string& context) {
  const std::string plain = kind + "/" + std::to_string(position) + "/" + context;
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned char c : plain) {
    out += hex[c >> 4];
    out += hex[c & 15];
  }
  return out;
}

int64_t read_token(const Request& req, const std::string& kind, const std::string& context) {
  if (!req.has_param("page_token") || req.get_param_value("page_token").empty()) return -1;
  const std::string t = req.get_param_value("page_token");
  const ApiError bad = invalid_field("page_token", "is not a token this list returned");
  if (t.size() % 2 || t.size() > 512) throw bad;
  std::string plain;
  for (size_t i = 0; i < t.size(); i += 2) {
    int v = 0;
    const auto r = std::from_chars(t.data() + i, t.data() + i + 2, v, 16);
    if (r.ec != std::errc() || r.ptr != t.data() + i + 2) throw bad;
    plain += static_cast<char>(v);
  }
  const std::string prefix = kind + "/";
  if (plain.rfind(prefix, 0) != 0) throw bad;
  const size_t slash = plain.find('/', prefix.size());
  if (slash == std::string::npos) throw bad;
  if (plain.substr(slash + 1) != context)
    throw invalid_field("page_token", "was made for a different filter");
  int64_t pos = 0;
  const char* b = plain.data() + prefix.size();
  const char* e = plain.data() + slash;
  const auto r = std::from_chars(b, e, pos);
  if (r.ec != std::errc() || r.ptr != e || pos < 0) throw bad;
  return pos;
}

// The filter of GET /v1/jobs: empty, or state=NAME (AIP-160's equality on one field).
std::optional<JobState> parse_filter(const std::string& text) {
  static const std::regex re(R"re(^\s*state\s*=\s*"?([A-Za-z]+)"?\s*$)re");
  std::smatch m;
  if (text.find_first_not_of(" \t") == std::string::npos) return std::nullopt;
  if (!std::regex_match(text, m, re))
    throw invalid_field("filter", "must be empty or state=STATE (e.g. state=RUNNING)");
  std::string name = m[1];
  for (char& c : name) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  auto s = store::parse_state(name);
  if (!s)
    throw invalid_field("filter",
                        "unknown state '" + std::string(m[1]) +
                            "' (QUEUED, RUNNING, PAUSED, SUCCEEDED, FAILED or CANCELLED)");
  return s;
}

// The query value of `key` as sent, up to the next '&' and percent-decoded: httplib splits
// values at '=', and a filter is itself "state=RUNNING".
std::string raw_query_value(const Request& req, const std::string& key) {
  const size_t q = req.target.find('?');
  if (q == std::string::npos) return "";
  const std::string query = req.target.substr(q + 1);
  for (size_t at = 0; at <= query.size();) {
    size_t amp = query.find('&', at);
    if (amp == std::string::npos) amp = query.size();
    const std::string part = query.substr(at, amp - at);
    if (part.rfind(key + "=", 0) == 0) {
      std::string v = part.substr(key.size() + 1), out;
      for (size_t i = 0; i < v.size(); ++i) {
        int hex = 0;
        if (v[i] == '%' && i + 2 < v.size() &&
            std::from_chars(v.data() + i + 1, v.data() + i + 3, hex, 16).ptr == v.data() + i + 3) {
          out += static_cast<char>(hex);
          i += 2;
        } else {
          out += v[i] == '+' ? ' ' : v[i];
        }
      }
      return out;
    }
    at = amp + 1;
  }
  return "";
}

json parse_body(const Request& req) {
  Problems problems;
  json j;
  if (!config::parse_document(req.body, j, problems))
    throw invalid("request body: " + problems.front().message);
  if (!j.is_object()) throw invalid("request body: must be a JSON object");
  return j;
}

ApiError invalid_problems(const std::string& what, const Problems& problems) {
  std::string msg = what + ": " + std::to_string(problems.size()) + " problem" +
                    (problems.size() == 1 ? "" : "s") + " (" + to_string(problems.front()) +
                    (problems.size() > 1 ? ", ..." : "") + ")";
  return invalid(msg, problems);
}

}  // namespace

struct ApiServer::Impl {
  config::ServerConfig cfg;
  store::Store& store;
  jobs::JobManager& jobs;
  jobs::ReplayRunner& replays;
  jobs::EventHub& hub;
  const dds::Publisher* dds;
  render::RenderService* renderer;
  httplib::Server svr;
  HttpMetrics http;
  std::atomic<int> streams{0};
  std::mutex map_mu;
  std::deque<std::pair<std::string, std::string>> map_cache;  // "job/generation" -> JSON text

  Impl(const config::ServerConfig& c, store::Store& s, jobs::JobManager& j, jobs::ReplayRunner& r,
       jobs::EventHub& h, const dds::Publisher* d, render::RenderService* rs)
      : cfg(c), store(s), jobs(j), replays(r), hub(h), dds(d), renderer(rs) {}

  using Handler = std::function<void(const Request&, Response&)>;
  Handler wrap(Handler f) {
    return [f](const Request& req, Response& res) {
      try {
        f(req, res);
      } catch (const ApiError& e) {
        send_error(res, e);
      } catch (const Conflict& c) {
        send_error(res, {409, c.message, {}}, c.aborted);
      }
    };
  }

  store::JobRecord job_or_404(const std::string& id) {
    auto j = store.job(id);
    if (!j) throw not_found("job " + id);
    return *j;
  }
  json job_resource(const store::JobRecord& j, bool with_spec = true) {
    return job_json(j, j.state == JobState::kQueued ? jobs.queue_position(j.id) : 0, with_spec);
  }
  // generation query parameter (default: the latest done), checked against what is done
  store::GenerationRecord generation_of(const Request& req, const store::JobRecord& j) {
    if (j.generations_done == 0) throw not_found("job " + j.id + " has no generation yet; it");
    const int64_t g = query_int(req, "generation", j.generations_done - 1, 0, kMaxGenerations);
    if (g >= j.generations_done)
      throw ApiError{404,
                     "generation " + std::to_string(g) + " of job " + j.id +
                         " not found (generations 0 to " + std::to_string(j.generations_done - 1) +
                         " are done)",
                     {{"generation", "not done yet"}}};
    auto rec = store.generation(j.id, static_cast<int>(g));
    if (!rec) throw not_found("generation " + std::to_string(g) + " of job " + j.id);
    return *rec;
  }

  void routes();
  void image_routes();
  void send_png(const Request& req, Response& res, const std::string& key, bool immutable,
                std::function<render::Image(render::GlRenderer&)> draw);
  void jobs_routes();
  void job_result_routes();
  void events_route();
  void more_event_routes();
  void replay_routes();
  void catalogue_routes();
  std::string map_text(const std::string& job_id, const store::GenerationRecord& g);
  std::string metrics_text();
};

ApiServer::ApiServer(const config::ServerConfig& config, store::Store& store,
                     jobs::JobManager& jobs, jobs::ReplayRunner& replays, jobs::EventHub& hub,
                     const dds::Publisher* dds, render::RenderService* renderer)
    : impl_(std::make_unique<Impl>(config, store, jobs, replays, hub, dds, renderer)) {
  impl_->routes();
}

ApiServer::~ApiServer() {
  stop();
}

int ApiServer::bind() {
  auto& svr = impl_->svr;
  if (impl_->cfg.port == 0) return svr.bind_to_any_port(impl_->cfg.bind);
  return svr.bind_to_port(impl_->cfg.bind, impl_->cfg.port) ? impl_->cfg.port : -1;
}

void ApiServer::serve() {
  impl_->svr.listen_after_bind();
}

void ApiServer::stop() {
  if (impl_->svr.is_running()) impl_->svr.stop();
}

void ApiServer::Impl::routes() {
  const int threads = cfg.limits.http_threads;
  svr.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  svr.set_tcp_nodelay(true);
  svr.set_payload_max_length(cfg.limits.max_body_bytes);
  svr.set_read_timeout(10, 0);
  svr.set_write_timeout(10, 0);
  svr.set_keep_alive_timeout(5);

  svr.set_pre_routing_handler([](const Request& req, Response& res) {
    t_request_start = std::chrono::steady_clock::now();
    t_request_started = true;
    // the web root holds the dashboard; its npm tree and package files are not for serving
    if (req.path.rfind("/node_modules", 0) == 0 || req.path.rfind("/package", 0) == 0) {
      send_error(res, not_found("no such resource: " + req.path));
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
  svr.set_error_handler([](const Request& req, Response& res) {
    if (!res.body.empty()) return;
    std::string msg;
    switch (res.status) {
      case 404:
        msg = "no such resource: " + req.method + " " + req.path;
        break;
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
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    // the log gets the details; the client gets no paths or internals
    std::fprintf(stderr, "swarmmapd: %s %s failed: %s\n", req.method.c_str(), req.path.c_str(),
                 what.c_str());
    send_error(res, {500, "internal error", {}});
  });

  svr.Get("/healthz", [](const Request&, Response& res) {
    send_json(res, 200, {{"status", "ok"}});
  });
  svr.Get("/metrics", [this](const Request&, Response& res) {
    res.set_content(metrics_text(), "text/plain; version=0.0.4");
  });
  image_routes();  // before the JSON routes: "/v1/arenas/x.png" is not an arena named "x.png"
  catalogue_routes();
  jobs_routes();
  job_result_routes();
  events_route();
  more_event_routes();
  replay_routes();

  if (!cfg.web_root.empty() && std::filesystem::is_directory(cfg.web_root))
    svr.set_mount_point("/", cfg.web_root);
}

std::string ApiServer::Impl::metrics_text() {
  std::string out = http.text();
  char line[512];
  out += "# HELP swarmmap_jobs Jobs by state.\n# TYPE swarmmap_jobs gauge\n";
  for (JobState s : {JobState::kQueued, JobState::kRunning, JobState::kPaused, JobState::kSucceeded,
                     JobState::kFailed, JobState::kCancelled}) {
    std::snprintf(line, sizeof line, "swarmmap_jobs{state=\"%s\"} %lld\n", store::state_name(s),
                  static_cast<long long>(store.count_jobs(s)));
    out += line;
  }
  double eps = 0.0;
  for (const auto& j : store.jobs(0, 1000, JobState::kRunning)) eps += j.evals_per_s;
  std::snprintf(line, sizeof line,
                "# HELP swarmmap_generations_total Generations committed by this process.\n"
                "# TYPE swarmmap_generations_total counter\nswarmmap_generations_total %lld\n",
                static_cast<long long>(jobs.generations_committed()));
  out += line;
  std::snprintf(line, sizeof line,
                "# HELP swarmmap_evaluations_per_second Trials per second of the running "
                "jobs' latest generations.\n# TYPE swarmmap_evaluations_per_second gauge\n"
                "swarmmap_evaluations_per_second %.6g\n",
                eps);
  out += line;
  std::snprintf(line, sizeof line,
                "# HELP swarmmap_replays_completed_total Replays finished by this process.\n"
                "# TYPE swarmmap_replays_completed_total counter\n"
                "swarmmap_replays_completed_total %lld\n",
                static_cast<long long>(replays.completed()));
  out += line;
  std::snprintf(line, sizeof line,
                "# HELP swarmmap_event_streams Open event streams.\n"
                "# TYPE swarmmap_event_streams gauge\nswarmmap_event_streams %d\n",
                streams.load());
  out += line;
  if (dds) {
    const dds::PublishCounters c = dds->counters();
    std::snprintf(line, sizeof line,
                  "# HELP swarmmap_dds_samples_total Samples published over DDS, by kind.\n"
                  "# TYPE swarmmap_dds_samples_total counter\n"
                  "swarmmap_dds_samples_total{kind=\"progress\"} %llu\n"
                  "swarmmap_dds_samples_total{kind=\"map\"} %llu\n"
                  "swarmmap_dds_samples_total{kind=\"poses\"} %llu\n"
                  "# HELP swarmmap_dds_write_failures_total Failed DDS writes.\n"
                  "# TYPE swarmmap_dds_write_failures_total counter\n"
                  "swarmmap_dds_write_failures_total %llu\n",
                  static_cast<unsigned long long>(c.progress),
                  static_cast<unsigned long long>(c.maps), static_cast<unsigned long long>(c.poses),
                  static_cast<unsigned long long>(c.failures));
    out += line;
  }
  return out;
}

// An image: from the cache or rendered now; 304 when the client has it already (ETag).
void ApiServer::Impl::send_png(const Request& req, Response& res, const std::string& key,
                               bool immutable,
                               std::function<render::Image(render::GlRenderer&)> draw) {
  if (!renderer || !renderer->available())
    throw ApiError{503, "image rendering is unavailable on this server", {}};
  const std::shared_ptr<const render::Png> png = renderer->render(key, std::move(draw));
  res.set_header("ETag", png->etag);
  // a given generation's picture never changes (ids are never reused); "the latest" does
  res.set_header("Cache-Control", immutable ? "public, max-age=31536000, immutable" : "no-cache");
  if (req.get_header_value("If-None-Match") == png->etag) {
    res.status = 304;
    return;
  }
  res.status = 200;
  res.set_content(png->bytes, "image/png");
}

void ApiServer::Impl::image_routes() {
  const int max_px = cfg.limits.max_png_px;
  auto flag = [](const Request& req, const char* name, bool fallback) {
    if (!req.has_param(name)) return fallback;
    const std::string v = req.get_param_value(name);
    if (v == "1" || v == "true") return true;
    if (v == "0" || v == "false") return false;
    throw invalid_field(name, "must be 0, 1, true or false");
  };
  const std::string job = std::string("/v1/jobs/") + kId;
  svr.Get(
      job + "/map.png", wrap([this, max_px, flag](const Request& req, Response& res) {
        const store::JobRecord j = job_or_404(req.matches[1]);
        const store::GenerationRecord g = generation_of(req, j);
        render::MapImageOptions o;
        o.long_side_px = static_cast<int>(query_int(req, "size", 512, render::kMinImagePx, max_px));
        o.overlay = flag(req, "overlay", true);
        const std::string key = "jobmap/" + j.id + "/" + std::to_string(g.generation) + "/" +
                                std::to_string(o.long_side_px) + "/" + (o.overlay ? "1" : "0");
        auto genome = config::genome_from_json(json::parse(g.best_genome_json), false);
        if (!genome.ok()) throw std::runtime_error("stored genome does not parse");
        const config::GenomeFile file = genome.value;
        send_png(req, res, key, req.has_param("generation"), [file, g, o](render::GlRenderer& gl) {
          const jobs::BestTrial t =
              jobs::best_genome_trial(file.job, file.genes, g.generation, g.best_index);
          render::MapScene scene = render::map_scene(t.grid);
          scene.arena = file.job.sim.arena;
          scene.has_arena = true;
          scene.robot_radius_m = file.job.sim.epuck.body_radius_m;
          render::set_paths(scene, t.paths);
          return gl.map(scene, o);
        });
      }));
  svr.Get(job + "/fitness.png", wrap([this, max_px](const Request& req, Response& res) {
            const store::JobRecord j = job_or_404(req.matches[1]);
            render::PlotOptions o;
            o.width_px = static_cast<int>(query_int(req, "width", 800, 64, max_px));
            o.height_px = static_cast<int>(query_int(req, "height", 450, 64, max_px));
            std::vector<render::PlotSeries> series = {{"best", {31, 119, 180}, {}},
                                                      {"mean", {44, 160, 44}, {}},
                                                      {"worst", {214, 39, 40}, {}}};
            for (int from = 0;;) {
              auto page = store.generations(j.id, from, 1000);
              if (page.empty()) break;
              for (const auto& g : page) {
                series[0].y.push_back(g.best);
                series[1].y.push_back(g.mean);
                series[2].y.push_back(g.worst);
              }
              from = page.back().generation + 1;
            }
            const std::string key = "fitness/" + j.id + "/" + std::to_string(series[0].y.size()) +
                                    "/" + std::to_string(o.width_px) + "x" +
                                    std::to_string(o.height_px);
            send_png(req, res, key, store::is_terminal(j.state),
                     [series, o](render::GlRenderer& gl) { return gl.fitness_plot(series, o); });
          }));
  svr.Get(
      std::string("/v1/replays/") + kId + "/map.png",
      wrap([this, max_px, flag](const Request& req, Response& res) {
        const std::string id = req.matches[1];
        auto r = store.replay(id);
        if (!r) throw not_found("replay " + id);
        if (r->state != JobState::kSucceeded)
          throw Conflict{"replay " + id + " is " + store::state_name(r->state) +
                         ": its maps come when it has SUCCEEDED"};
        const json result = json::parse(r->result_json);
        const json request = json::parse(r->request_json);
        const int64_t run = query_int(req, "run", 0, 0, 1000000);
        if (run >= static_cast<int64_t>(result["runs"].size()))
          throw ApiError{404,
                         "replay " + id + " has no run " + std::to_string(run),
                         {{"run", "out of range"}}};
        render::MapImageOptions o;
        o.long_side_px = static_cast<int>(query_int(req, "size", 512, render::kMinImagePx, max_px));
        o.overlay = flag(req, "overlay", true);
        const json& rj = result["runs"][run];
        auto scene = render::map_scene_from_json(rj["map"]);
        if (!scene.ok()) throw std::runtime_error("stored replay map does not parse");
        auto arena = config::arena_from_json(request["arenas"][rj["arena_index"].get<size_t>()]);
        if (arena.ok()) {
          scene.value.arena = arena.value;
          scene.value.has_arena = true;
        }
        if (rj.contains("trajectory")) {
          const json& poses = rj["trajectory"]["poses"];
          std::vector<std::vector<Pose2>> paths(rj["trajectory"]["robots"].get<size_t>());
          for (const auto& step : poses)
            for (size_t k = 0; k < step.size() && k < paths.size(); ++k)
              paths[k].push_back(
                  {step[k][0].get<double>(), step[k][1].get<double>(), step[k][2].get<double>()});
          render::set_paths(scene.value, paths);
        }
        const std::string key = "replaymap/" + id + "/" + std::to_string(run) + "/" +
                                std::to_string(o.long_side_px) + "/" + (o.overlay ? "1" : "0");
        const render::MapScene s = scene.value;
        send_png(req, res, key, true, [s, o](render::GlRenderer& gl) { return gl.map(s, o); });
      }));
  svr.Get("/v1/arenas/([A-Za-z0-9_-]{1,64})\\.png",
          wrap([this, max_px](const Request& req, Response& res) {
            const std::string name = req.matches[1];
            bool known = false;
            for (const auto& n : config::builtin_arena_names()) known = known || n == name;
            if (!known) throw not_found("arena " + name);
            render::ArenaScene scene;
            scene.arena = config::load_arena(name).value;
            render::ArenaImageOptions o;
            o.width_px = static_cast<int>(
                query_int(req, "width", 800, render::kMinImagePx, std::min(max_px, 2048)));
            o.height_px = static_cast<int>(
                query_int(req, "height", 600, render::kMinImagePx, std::min(max_px, 2048)));
            const int64_t robots = query_int(req, "robots", 4, 0, 100);
            const int64_t seed = query_int(req, "seed", 1, 0, INT64_MAX);
            if (robots > 0) {
              // where a trial with this seed would start them
              SimulationSpec spec;
              spec.arena = scene.arena;
              spec.robots = static_cast<int>(robots);
              spec.seed = static_cast<uint64_t>(seed);
              auto sim = Simulation::create(spec, braitenberg_controllers(spec.epuck));
              if (!sim.ok())
                throw invalid_field("robots", "cannot place " + std::to_string(robots) +
                                                  " robots in this arena's spawn region");
              scene.robots = sim.value->poses();
            }
            const std::string key = "arena/" + name + "/" + std::to_string(o.width_px) + "x" +
                                    std::to_string(o.height_px) + "/" + std::to_string(robots) +
                                    "/" + std::to_string(seed);
            send_png(req, res, key, true,
                     [scene, o](render::GlRenderer& gl) { return gl.arena(scene, o); });
          }));
}

void ApiServer::Impl::catalogue_routes() {
  svr.Get("/v1/arenas", wrap([](const Request&, Response& res) {
            json list = json::array();
            for (const auto& name : config::builtin_arena_names()) {
              auto a = config::load_arena(name);
              if (a.ok()) list.push_back(config::arena_to_json(a.value));
            }
            send_json(res, 200, {{"arenas", list}});
          }));
  svr.Get("/v1/arenas/([A-Za-z0-9_-]{1,64})", wrap([](const Request& req, Response& res) {
            const std::string name = req.matches[1];
            for (const auto& known : config::builtin_arena_names())
              if (known == name) {
                auto a = config::load_arena(name);
                if (a.ok()) return send_json(res, 200, config::arena_to_json(a.value));
              }
            throw not_found("arena " + name);
          }));
  svr.Get("/v1/presets", wrap([](const Request&, Response& res) {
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
}

void ApiServer::Impl::jobs_routes() {
  svr.Post("/v1/jobs", wrap([this](const Request& req, Response& res) {
             json body = parse_body(req);
             std::string request_id;
             if (body.contains("request_id")) {
               const json& r = body["request_id"];
               static const std::regex ok("^[A-Za-z0-9._:-]+$");
               if (!r.is_string() || r.get<std::string>().empty() ||
                   r.get<std::string>().size() > kMaxRequestIdBytes ||
                   !std::regex_match(r.get<std::string>(), ok))
                 throw invalid_field("request_id",
                                     "must be a string of 1 to 128 letters, digits or ._:-");
               request_id = r.get<std::string>();
               body.erase("request_id");
             }
             auto job = config::job_from_json(body, false);
             if (!job.ok()) throw invalid_problems("job spec", job.problems);
             const std::string spec = config::job_to_json(job.value).dump();
             store::JobRecord rec;
             bool created = false;
             const auto r = jobs.submit(job.value, spec, request_id, rec, created);
             if (r == jobs::ActionResult::kQueueFull)
               throw ApiError{429, "the job queue is full; retry later", {}};
             if (!created && rec.spec_json != spec)
               throw Conflict{"request_id " + request_id + " was already used for job " + rec.id +
                                  " with a different spec",
                              true};
             res.set_header("Location", "/v1/jobs/" + rec.id);
             send_json(res, 201, job_resource(rec));
           }));
  // a dry run for forms: 200 with the verdict and every problem, so that a browser can show them
  // without a failed request; nothing is created
  svr.Post("/v1/jobs:validate", wrap([](const Request& req, Response& res) {
             json body = parse_body(req);
             body.erase("request_id");
             auto job = config::job_from_json(body, false);
             json problems = json::array();
             for (const Problem& p : job.problems)
               problems.push_back({{"field", p.path}, {"description", p.message}});
             json out = {{"valid", job.ok()}, {"problems", problems}};
             if (job.ok()) out["spec"] = config::job_to_json(job.value);
             send_json(res, 200, out);
           }));
  svr.Get("/v1/jobs", wrap([this](const Request& req, Response& res) {
            const std::string filter = raw_query_value(req, "filter");
            if (filter.size() > 256) throw invalid_field("filter", "is longer than 256 bytes");
            const auto state = parse_filter(filter);
            const std::string context = state ? store::state_name(*state) : "";
            const int size = page_size(req, cfg.limits);
            const int64_t after = std::max<int64_t>(0, read_token(req, "jobs", context));
            auto page = store.jobs(after, size + 1, state);
            json list = json::array();
            for (int i = 0; i < std::min<int>(size, static_cast<int>(page.size())); ++i)
              list.push_back(job_resource(page[i], false));
            json out = {{"jobs", list}, {"total_size", store.count_jobs(state)}};
            if (static_cast<int>(page.size()) > size)
              out["next_page_token"] = make_token("jobs", page[size - 1].seq, context);
            send_json(res, 200, out);
          }));
  svr.Get(std::string("/v1/jobs/") + kId, wrap([this](const Request& req, Response& res) {
            send_json(res, 200, job_resource(job_or_404(req.matches[1])));
          }));
  svr.Delete(std::string("/v1/jobs/") + kId, wrap([this](const Request& req, Response& res) {
               const std::string id = req.matches[1];
               const auto r = jobs.remove(id);
               if (r == jobs::ActionResult::kNotFound) throw not_found("job " + id);
               if (r == jobs::ActionResult::kIllegal)
                 throw Conflict{"job " + id + " is RUNNING: cancel or pause it first"};
               send_json(res, 200, json::object());
             }));
  svr.Post(std::string("/v1/jobs/") + kId + ":(cancel|pause|resume)",
           wrap([this](const Request& req, Response& res) {
             const std::string id = req.matches[1], verb = req.matches[2];
             const store::JobAction action = verb == "cancel"  ? store::JobAction::kCancel
                                             : verb == "pause" ? store::JobAction::kPause
                                                               : store::JobAction::kResume;
             store::JobRecord rec;
             const auto r = jobs.act(id, action, rec);
             if (r == jobs::ActionResult::kNotFound) throw not_found("job " + id);
             if (r == jobs::ActionResult::kQueueFull)
               throw ApiError{429, "the job queue is full; retry later", {}};
             if (r == jobs::ActionResult::kIllegal)
               throw Conflict{"cannot " + verb + " job " + id + " in state " +
                              store::state_name(rec.state)};
             send_json(res, 200, job_resource(rec));
           }));
}

std::string ApiServer::Impl::map_text(const std::string& job_id, const store::GenerationRecord& g) {
  const std::string key = job_id + "/" + std::to_string(g.generation);
  {
    std::lock_guard<std::mutex> lock(map_mu);
    for (const auto& [k, v] : map_cache)
      if (k == key) return v;
  }
  auto genome = config::genome_from_json(json::parse(g.best_genome_json), false);
  if (!genome.ok()) throw std::runtime_error("stored genome of " + key + " does not parse");
  const OccupancyGrid grid =
      jobs::best_genome_map(genome.value.job, genome.value.genes, g.generation, g.best_index);
  json doc = config::map_to_json(grid);
  doc["job"] = job_id;
  doc["generation"] = g.generation;
  doc["genome_index"] = g.best_index;
  std::string text = doc.dump();
  std::lock_guard<std::mutex> lock(map_mu);
  map_cache.emplace_back(key, text);
  if (map_cache.size() > kMapCacheEntries) map_cache.pop_front();
  return text;
}

void ApiServer::Impl::job_result_routes() {
  const std::string job = std::string("/v1/jobs/") + kId;
  svr.Get(job + "/generations", wrap([this](const Request& req, Response& res) {
            const store::JobRecord j = job_or_404(req.matches[1]);
            const int size = page_size(req, cfg.limits);
            const int64_t from = std::max<int64_t>(0, read_token(req, "generations", j.id));
            auto page = store.generations(j.id, static_cast<int>(from), size + 1);
            json list = json::array();
            for (int i = 0; i < std::min<int>(size, static_cast<int>(page.size())); ++i)
              list.push_back(generation_json(page[i]));
            json out = {{"generations", list}, {"total_size", j.generations_done}};
            if (static_cast<int>(page.size()) > size)
              out["next_page_token"] = make_token("generations", page[size].generation, j.id);
            send_json(res, 200, out);
          }));
  auto send_genome = [](Response& res, const std::string& id, const store::GenerationRecord& g,
                        const std::string& label) {
    res.set_header("Content-Disposition",
                   "attachment; filename=\"" + id + "-" + label + "-genome.json\"");
    res.status = 200;
    res.set_content(g.best_genome_json, kJson);
  };
  svr.Get(job + "/genomes/best", wrap([this, send_genome](const Request& req, Response& res) {
            const store::JobRecord j = job_or_404(req.matches[1]);
            auto g = store.best_generation(j.id);
            if (!g) throw not_found("job " + j.id + " has no generation yet; its best genome");
            send_genome(res, j.id, *g, "best");
          }));
  svr.Get(job + "/genomes/([^/]{1,32})",
          wrap([this, send_genome](const Request& req, Response& res) {
            const store::JobRecord j = job_or_404(req.matches[1]);
            const std::string text = req.matches[2];
            int64_t g = 0;
            const auto r = std::from_chars(text.data(), text.data() + text.size(), g);
            if (r.ec != std::errc() || r.ptr != text.data() + text.size() || g < 0)
              throw invalid_field("generation", "must be \"best\" or a generation number >= 0");
            auto rec =
                g < j.generations_done ? store.generation(j.id, static_cast<int>(g)) : std::nullopt;
            if (!rec) throw not_found("generation " + text + " of job " + j.id);
            send_genome(res, j.id, *rec, "gen" + text);
          }));
  svr.Get(job + "/map", wrap([this](const Request& req, Response& res) {
            const store::JobRecord j = job_or_404(req.matches[1]);
            const store::GenerationRecord g = generation_of(req, j);
            res.status = 200;
            res.set_content(map_text(j.id, g), kJson);
          }));
  svr.Get(job + "/metrics", wrap([this](const Request& req, Response& res) {
            const store::JobRecord j = job_or_404(req.matches[1]);
            std::optional<store::GenerationRecord> g;
            if (req.has_param("generation")) {
              g = generation_of(req, j);
            } else {
              g = store.best_generation(j.id);
              if (!g) throw not_found("job " + j.id + " has no generation yet; its metrics");
            }
            json m = json::parse(g->metrics_json);
            m["job"] = j.id;
            send_json(res, 200, m);
          }));
}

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
  svr.Get("/v1/events", wrap([this, open_stream](const Request& req, Response& res) {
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
                    if (hub.wait(id, seen, std::chrono::seconds(15)) == seen && !hub.is_shutdown() &&
                        !send(": keep-alive\n\n"))
                      return false;
                  }
                  sink.done();
                  return true;
                },
                [this](bool) { --streams; });
          }));
}

void ApiServer::Impl::replay_routes() {
  svr.Post("/v1/replays", wrap([this](const Request& req, Response& res) {
             const json body = parse_body(req);
             auto parsed = config::replay_request_from_json(body);
             if (!parsed.ok()) throw invalid_problems("replay request", parsed.problems);
             config::ReplayRequest q = std::move(parsed.value);
             if (!q.job_id.empty()) {
               const store::JobRecord j = job_or_404(q.job_id);
               if (q.controller == "genome") {
                 auto g = q.generation ? (*q.generation < j.generations_done
                                              ? store.generation(j.id, *q.generation)
                                              : std::nullopt)
                                       : store.best_generation(j.id);
                 if (!g)
                   throw ApiError{404,
                                  q.generation ? "generation " + std::to_string(*q.generation) +
                                                     " of job " + j.id + " not found"
                                               : "job " + j.id + " has no generation yet",
                                  {{"job", "has no such generation"}}};
                 auto genome = config::genome_from_json(json::parse(g->best_genome_json), false);
                 if (!genome.ok()) throw std::runtime_error("stored genome does not parse");
                 q.genome = genome.value;
               } else {
                 auto e = config::parse_job(j.spec_json, false);
                 if (!e.ok()) throw std::runtime_error("stored spec does not parse");
                 q.base = e.value;
               }
               q.job_id.clear();
               q.generation.reset();
               Problems more = config::validate_replay(q);
               if (!more.empty()) throw invalid_problems("replay request", more);
             }
             const double runs = static_cast<double>(q.arenas.size()) * q.seeds.size();
             if (runs > cfg.limits.max_replay_runs)
               throw invalid_field("seeds", "arenas x seeds = " + std::to_string(int64_t(runs)) +
                                                " runs; at most " +
                                                std::to_string(cfg.limits.max_replay_runs));
             const Experiment e0 = config::replay_experiment(q, q.arenas.front());
             const double robot_steps = runs * e0.sim.robots * e0.steps;
             if (robot_steps > cfg.limits.max_replay_robot_steps)
               throw invalid_field("steps",
                                   "robots x steps x runs exceeds the server's limit of " +
                                       std::to_string(int64_t(cfg.limits.max_replay_robot_steps)));
             if (q.trajectories && robot_steps > kMaxTrajectoryRows)
               throw invalid_field("trajectories",
                                   "robots x steps x runs above 500000 poses: set it false or "
                                   "ask for fewer seeds or steps");
             store::ReplayRecord rec;
             if (!replays.submit(q, rec))
               throw ApiError{429, "the replay queue is full; retry later", {}};
             res.set_header("Location", "/v1/replays/" + rec.id);
             send_json(res, 201, replay_json(rec, true));
           }));
  svr.Get(std::string("/v1/replays/") + kId, wrap([this](const Request& req, Response& res) {
            const std::string id = req.matches[1];
            std::string view = req.has_param("view") ? req.get_param_value("view") : "FULL";
            if (view != "FULL" && view != "BASIC")
              throw invalid_field("view", "must be BASIC or FULL");
            auto r = store.replay(id);
            if (!r) throw not_found("replay " + id);
            send_json(res, 200, replay_json(*r, view == "FULL"));
          }));
}

}  // namespace swarm::api

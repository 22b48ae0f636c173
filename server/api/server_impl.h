// swarmmapd's API server inside: its state and its route groups, one file each
// (api_server.cc, job_routes.cc, image_routes.cc, event_routes.cc, replay_routes.cc).
#pragma once

#include <atomic>
#include <deque>
#include <functional>
#include <mutex>
#include <regex>
#include <string>
#include <unordered_map>

#include "api/api_server.h"
#include "api/auth.h"
#include "api/guarded_server.h"
#include "api/http_metrics.h"
#include "api/http_util.h"
#include "api/resources.h"
#include "api/shared_cache.h"
#include "api/static_files.h"
#include "config/genome_json.h"
#include "config/job_json.h"
#include "jobs/results.h"
#include "store/replay_run_codec.h"
#include "store/trial_record_codec.h"

namespace swarm::api {

using store::JobState;

struct ApiServer::Impl {
  config::ServerConfig cfg;
  store::Store& store;
  service::JobManager& jobs;
  service::ReplayRunner& replays;
  service::EventHub& hub;
  const dds::Publisher* dds;
  render::RenderService* renderer;
  GuardedServer svr;
  HttpMetrics http;
  std::atomic<int> streams{0};
  std::mutex streams_mu;                                // guards client_streams (and the checks)
  std::unordered_map<std::string, int> client_streams;  // open streams per remote address
  SharedCache<TrialRecord> trials{kTrialCacheBytes, footprint};
  SharedCache<std::vector<int8_t>> ros_maps{kRosMapCacheBytes,
                                            [](const std::vector<int8_t>& v) { return v.size(); }};
  // each job's experiment, read once from its stored spec (config::read_stored_job)
  SharedCache<Experiment> experiments{kExperimentCacheBytes, [](const Experiment& e) {
                                        size_t n = sizeof e;
                                        for (const ArenaSpec& a : e.training.fixed)
                                          n += sizeof a + a.obstacles.size() * sizeof(ObstacleSpec);
                                        return n + e.initial_genes.size() * sizeof(double);
                                      }};
  StaticFiles web;
  bool loopback_only = true;  // set by routes() from the bind address
  AuthPolicy auth;            // set by routes() from cfg.auth

  Impl(const config::ServerConfig& c, store::Store& s, service::JobManager& j,
       service::ReplayRunner& r, service::EventHub& h, const dds::Publisher* d,
       render::RenderService* rs)
      : cfg(c),
        store(s),
        jobs(j),
        replays(r),
        hub(h),
        dds(d),
        renderer(rs),
        svr(connection_limits(c.limits),
            [](int status, const std::string& message) {
              return json_text(error_body(ApiError{status, message, {}}));
            }),
        web(c.web_root) {}

  static ConnectionLimits connection_limits(const config::ServerLimits& l) {
    ConnectionLimits c;
    c.header_timeout_s = l.header_timeout_s;
    c.keep_alive_timeout_s = l.keep_alive_timeout_s;
    c.body_min_bytes_per_s = l.body_min_bytes_per_s;
    c.max_header_bytes = static_cast<size_t>(l.max_header_bytes);
    c.max_header_count = l.max_header_count;
    c.max_body_bytes = l.max_body_bytes;
    c.max_connections = l.max_connections;
    c.max_connections_per_client = l.max_connections_per_client;
    c.threads = l.http_threads;
    return c;
  }

  using Handler = std::function<void(const Request&, Response&)>;
  Handler wrap(Handler f) {
    return [f](const Request& req, Response& res) {
      try {
        f(req, res);
      } catch (const ApiError& e) {
        send_error(res, e);
      } catch (const Conflict& c) {
        send_error(res, {409, c.message, {}}, c.aborted);
      } catch (const store::DataLoss& e) {
        send_error(res, data_loss(e.record, e.what()));
      } catch (const store::StoreError& e) {
        if (!e.storage_unavailable()) throw;  // a defect: the exception handler answers 500
        send_error(res, storage_unavailable(e.full(), e.what()));
        res.set_header("Retry-After", "5");
      }
    };
  }

  // A streamed body's provider that lets no exception out: cpp-httplib calls it after the route
  // returned, outside wrap()'s try, where one that escapes ends the process. What is sent by
  // then stands; the body is cut off (the client sees a failed transfer) and the cause logged.
  template <class F>
  static httplib::ContentProviderWithoutLength never_throws(std::string what, F provider) {
    return [what = std::move(what), provider = std::move(provider)](
               size_t offset, httplib::DataSink& sink) mutable {
      try {
        return provider(offset, sink);
      } catch (const std::exception& e) {
        log_stream_failure(what, e.what());
      } catch (...) {
        log_stream_failure(what, "unknown exception");
      }
      return false;
    };
  }
  static void log_stream_failure(const std::string& what, const std::string& error);

  // What a decoded recorded trial holds in memory, roughly (the grid and the paths).
  static size_t footprint(const TrialRecord& t) {
    size_t n =
        sizeof(TrialRecord) + t.grid.log_odds.size() * sizeof(int16_t) + t.grid.visited.size();
    for (const auto& p : t.paths) n += p.size() * sizeof(Pose2);
    return n + t.final_poses.size() * sizeof(Pose2);
  }

  store::JobRecord job_or_404(const std::string& id) {
    auto j = store.job(id);
    if (!j) throw not_found("job " + id);
    return *j;
  }
  json job_resource(const store::JobRecord& j, bool with_spec = true) {
    const int position = j.state == JobState::kQueued ? jobs.queue_position(j.id) : 0;
    json out = job_json(j, position, with_spec);
    if (position > 0) {
      // why it waits, where a user looks (a submitted job sat 44 s in QUEUED with no word)
      const int max = jobs.max_running_jobs(), ahead = position - 1;
      out["queue_note"] =
          "this server runs " + std::to_string(max) + (max == 1 ? " job" : " jobs") +
          " at a time (max_running_jobs); " + std::to_string(jobs.running_jobs()) + " running" +
          (ahead > 0 ? ", " + std::to_string(ahead) + " queued ahead of this one" : "") +
          ": it starts when a running job ends";
    }
    if (j.state == JobState::kRunning) {
      const std::string waiting = jobs.waiting_for_storage(j.id);
      if (!waiting.empty()) out["waiting_for_storage"] = waiting;
    }
    return out;
  }
  // A job's experiment, from its stored spec, read once per job (jobs' specs never change).
  std::shared_ptr<const Experiment> job_experiment(const store::JobRecord& j) {
    return experiments.get(j.id, [&] {
      auto e = config::read_stored_job(j.spec_json);
      if (!e.ok())
        throw std::runtime_error("the stored spec of " + j.id +
                                 " cannot be read: " + to_string(e.problems.front()));
      return std::make_shared<const Experiment>(std::move(e.value));
    });
  }
  // A committed generation's best genome as a genome file: its genes with the job's experiment
  // (the file is made here, at export; the store keeps the genes alone).
  config::GenomeFile stored_genome(const store::JobRecord& j, const store::GenerationRecord& g) {
    config::GenomeFile file;
    file.job = *job_experiment(j);
    file.genes = g.best_genes;
    file.fitness = g.best;
    file.generation = g.generation;
    file.index = g.best_index;
    return file;
  }
  // MAP-Elites: the job's experiment, 404 for a job that is not map_elites (it has no archive).
  std::shared_ptr<const Experiment> map_elites_experiment(const store::JobRecord& j) {
    std::shared_ptr<const Experiment> e = job_experiment(j);
    if (!e->archive) throw not_found("job " + j.id + " is not a map_elites job; its archive");
    return e;
  }
  // The job's archive as generation `up_to` left it (its stored changes applied in order).
  Archive stored_archive(const store::JobRecord& j, int up_to) {
    Archive a(*map_elites_experiment(j)->archive);
    std::vector<ArchiveChange> changes;
    for (const std::string& bytes : store.archive_changes(j.id, up_to)) {
      if (!decode_changes(bytes, a.cell_count(), changes)) throw store::DataLoss(j.id + " archive");
      a.apply(changes);
    }
    return a;
  }
  // The job's champion: with evolution.validation, its best validated candidate (nullopt until a
  // generation is validated); without, the best training fitness (nullopt before a generation).
  std::optional<config::GenomeFile> champion_genome(const store::JobRecord& j) {
    const std::shared_ptr<const Experiment> e = job_experiment(j);
    if (!e->validation) {
      auto g = store.best_generation(j.id);
      if (!g) return std::nullopt;
      config::GenomeFile file = stored_genome(j, *g);
      file.provenance = {{"chosen",
                          "the best training fitness of any generation (the job has "
                          "no evolution.validation)"}};
      return file;
    }
    auto v = store.champion(j.id);
    if (!v) return std::nullopt;
    config::GenomeFile file;
    file.job = *e;
    file.genes = v->genes;
    file.generation = v->generation;
    file.index = std::max(0, v->candidate);
    const nlohmann::json candidates = nlohmann::json::parse(v->candidates_json, nullptr, false);
    if (candidates.is_array() && !candidates.empty() &&
        candidates[0].value("fitness", json()).is_number())
      file.fitness = candidates[0]["fitness"].get<double>();
    file.provenance = jobs::champion_provenance(*e->validation, v->generation, v->candidate,
                                                v->score, v->connected, v->eligible);
    return file;
  }
  // generation query parameter (default: the latest done), checked against what is done
  // What a list request asks for (GET /v1/jobs, /v1/replays): `filter`, `order_by`, the page
  // size and where the page_token of this list `kind` says to go on (its context: the filter
  // and the order, so a token serves only the list it came from).
  struct ListQuery {
    std::optional<JobState> state;
    bool newest = false;
    std::string context;
    int size = 0;
    int64_t after = 0;
  };
  ListQuery list_query(const Request& req, const char* kind) {
    ListQuery q;
    const std::string filter = raw_query_value(req, "filter");
    if (filter.size() > 256) throw invalid_field("filter", "is longer than 256 bytes");
    q.state = parse_filter(filter);
    q.newest = newest_first(req);
    q.context = (q.state ? store::state_name(*q.state) : "") + std::string(q.newest ? "/desc" : "");
    q.size = page_size(req, cfg.limits);
    q.after = std::max<int64_t>(0, read_token(req, kind, q.context));
    return q;
  }

  // A list page's damaged_records (the records it left out: GET one for its DATA_LOSS) and its
  // next_page_token (from the page's last key, so that paging goes on past a damaged record).
  template <class Record>
  static void add_paging(json& out, const store::Page<Record>& page, const char* kind,
                         const std::string& context) {
    if (!page.damaged.empty()) out["damaged_records"] = page.damaged;
    if (page.more) out["next_page_token"] = make_token(kind, page.last_key, context);
  }

  // generation=best: the job's best generation (the one genomes/best downloads). One meaning
  // of "best" in every view: a generation's best genome, and the job's best generation.
  store::GenerationRecord generation_of(const Request& req, const store::JobRecord& j) {
    if (j.generations_done == 0) throw not_found("job " + j.id + " has no generation yet; it");
    if (req.has_param("generation") && req.get_param_value("generation") == "best") {
      auto best = store.best_generation(j.id);
      if (!best) throw not_found("job " + j.id + " has no generation yet; it");
      return *best;
    }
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

  // A committed generation's recorded best trial (read from the store, decoded once, cached):
  // what every map and map picture shows. 404 for generations recorded before schema 2.
  std::shared_ptr<const TrialRecord> recorded_trial(const std::string& job_id,
                                                    const store::GenerationRecord& g) {
    return trials.get(job_id + "/" + std::to_string(g.generation), [&] {
      auto bytes = store.trial_record(job_id, g.generation);
      if (!bytes)
        throw ApiError{404,
                       "generation " + std::to_string(g.generation) + " of job " + job_id +
                           " has no recorded trial (it was made by an older swarmmapd)",
                       {{"generation", "no recorded trial"}}};
      auto t = store::decode_trial_record(*bytes);
      if (!t)
        throw std::runtime_error("recorded trial of generation " + std::to_string(g.generation) +
                                 " of job " + job_id + " does not decode");
      return std::make_shared<const TrialRecord>(std::move(*t));
    });
  }

  // The API's routes, registered through these so that a method a path does not take is 405
  // with Allow (cpp-httplib answers 404), and an unknown path can be told the nearest one.
  struct Route {
    std::string method, pattern;
    std::regex path;
  };
  std::vector<Route> api_routes;
  void note_route(const char* method, const std::string& pattern) {
    api_routes.push_back({method, pattern, std::regex(pattern)});
  }
  template <class H>
  void get(const std::string& pattern, H handler) {
    note_route("GET", pattern);
    svr.Get(pattern, std::move(handler));
  }
  template <class H>
  void post(const std::string& pattern, H handler) {
    note_route("POST", pattern);
    svr.Post(pattern, std::move(handler));
  }
  template <class H>
  void del(const std::string& pattern, H handler) {
    note_route("DELETE", pattern);
    svr.Delete(pattern, std::move(handler));
  }
  // 405 with Allow when another method takes the path, else 404 naming the nearest collection.
  void send_no_route(const Request& req, Response& res);
  // The methods `path` takes ("GET, DELETE"; "" = no route).
  std::string allowed_methods(const std::string& path) const {
    std::string out;
    for (const Route& r : api_routes)
      if (std::regex_match(path, r.path) && out.find(r.method) == std::string::npos)
        out += (out.empty() ? "" : ", ") + r.method;
    return out;
  }

  // What a valid job asks beyond this server's limits (limits.max_job_genes), as problems
  // naming the job file's fields.
  Problems beyond_limits(const Experiment& e) const;

  void routes();
  void image_routes();
  void send_png(const Request& req, Response& res, const std::string& key, bool immutable,
                std::function<render::Image(render::GlRenderer&)> draw);
  void jobs_routes();
  void job_result_routes();
  // Counts an event stream in (429 beyond the limits, in all or per client) and out.
  void open_stream(const Request& req, Response& res);
  void close_stream(const std::string& client);
  void events_route();
  void more_event_routes();
  void replay_routes();
  void catalogue_routes();
  void contract_routes();
  // Streams a map document (write_map_json) as the response: never held whole.
  void stream_map(Response& res, std::shared_ptr<const std::vector<int8_t>> cells, int width,
                  int height, double resolution_m, double origin_x_m, double origin_y_m,
                  json extra);
  void send_replay(Response& res, const store::ReplayRecord& r);
  // A succeeded replay with its summary (404, or 409 naming `what` comes when it has SUCCEEDED);
  // require_run: 404 unless it has run k.
  struct SucceededReplay {
    store::ReplayRecord record;
    json summary;
    void require_run(int64_t k) const;
  };
  SucceededReplay succeeded_replay(const std::string& id, const std::string& what);
  // Run k's stored parts with its map decoded; nullopt if missing or unreadable.
  struct StoredRun {
    store::ReplayRunBlobs blobs;
    store::RosMap map;
  };
  std::optional<StoredRun> stored_run(const std::string& id, int64_t k);
  void replay_run_trajectory_route();
  // GET /metrics: the server's own collectors (add_collectors(), at construction), then those
  // added before serving (MPI's)
  metrics::Registry registry;
  void add_collectors();
};

}  // namespace swarm::api

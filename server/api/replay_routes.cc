// Replays: submit (resolving a job reference to its genome) and get.
#include "api/server_impl.h"

#include "config/genome_json.h"
#include "config/job_json.h"
#include "config/map_json.h"
#include "config/replay_json.h"
#include "store/replay_run_codec.h"

namespace swarm::api {

void ApiServer::Impl::replay_routes() {
  post("/v1/replays", wrap([this](const Request& req, Response& res) {
         const json body = parse_body(req);
         auto parsed = config::replay_request_from_json(body);
         if (!parsed.ok()) throw invalid_problems("replay request", parsed.problems);
         config::ReplayRequest q = std::move(parsed.value);
         if (!q.job_id.empty()) {
           const store::JobRecord j = job_or_404(q.job_id);
           if (q.controller == "genome" && !q.generation) {
             // (no generation: the job's champion, as genomes/champion gives it)
             q.genome = champion_genome(j);
             if (!q.genome)
               throw ApiError{404,
                              "job " + j.id + " has no champion yet",
                              {{"job", "has no validated generation yet"}}};
           } else if (q.controller == "genome") {
             auto g = *q.generation < j.generations_done ? store.generation(j.id, *q.generation)
                                                         : std::nullopt;
             if (!g)
               throw ApiError{
                   404,
                   "generation " + std::to_string(*q.generation) + " of job " + j.id + " not found",
                   {{"job", "has no such generation"}}};
             q.genome = stored_genome(j, *g);
           } else {
             q.base = *job_experiment(j);
           }
           q.job_id.clear();
           q.generation.reset();
           Problems more = config::validate_replay(q);
           if (!more.empty()) throw invalid_problems("replay request", more);
         }
         // a suite runs the controller and each baseline on every arena and seed
         // (and a branched run its branches after it)
         const double contenders = q.suite ? 1.0 + static_cast<double>(q.baselines.size()) : 1.0;
         const double per_run = q.branch ? 1.0 + q.branch->branches : 1.0;
         const double runs =
             static_cast<double>(q.arenas.size()) * q.seeds.size() * contenders * per_run;
         if (runs > cfg.limits.max_replay_runs)
           throw invalid_field(
               q.branch ? "branch.branches" : "seeds",
               (q.branch ? "arenas x seeds x (1 + branches) = " : "arenas x seeds = ") +
                   std::to_string(int64_t(runs)) + " runs; at most " +
                   std::to_string(cfg.limits.max_replay_runs));
         // every run keeps its map in the result: bound the cells all runs hold together
         double map_cells = 0.0;
         for (const ArenaSpec& arena : q.suite ? std::vector<ArenaSpec>{} : q.arenas)
           map_cells +=
               static_cast<double>(
                   make_grid(arena, config::replay_experiment(q, arena).mapping.resolution_m)
                       .size()) *
               q.seeds.size() * per_run;
         if (map_cells > cfg.limits.max_replay_map_cells)
           throw invalid_field("seeds",
                               "the runs' maps would hold " + std::to_string(int64_t(map_cells)) +
                                   " cells in all (arena cells x seeds); at most " +
                                   std::to_string(int64_t(cfg.limits.max_replay_map_cells)) +
                                   " (limits.max_replay_map_cells): ask for fewer seeds or arenas, "
                                   "or a coarser map");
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
  post(std::string("/v1/replays/") + kId + ":cancel",
       wrap([this](const Request& req, Response& res) {
         const std::string id = req.matches[1];
         store::ReplayRecord rec;
         const auto r = replays.cancel(id, rec);
         if (r == service::ReplayActionResult::kNotFound) throw not_found("replay " + id);
         if (r == service::ReplayActionResult::kIllegal)
           throw Conflict{"replay " + id + " has ended (" + store::state_name(rec.state) +
                          "): nothing to cancel"};
         send_json(res, 200, replay_json(rec, false));
       }));
  del(std::string("/v1/replays/") + kId, wrap([this](const Request& req, Response& res) {
        const std::string id = req.matches[1];
        const auto r = replays.remove(id);
        if (r == service::ReplayActionResult::kNotFound) throw not_found("replay " + id);
        if (r == service::ReplayActionResult::kIllegal)
          throw Conflict{"replay " + id + " is RUNNING: cancel it first"};
        send_json(res, 200, json::object());
      }));
  get("/v1/replays", wrap([this](const Request& req, Response& res) {
        const ListQuery q = list_query(req, "replays");
        const int size = q.size;
        const auto page = store.replays(q.after, size, q.state, q.newest);
        json list = json::array();
        for (const store::ReplayRecord& rec : page.records) {
          json r = replay_json(rec, false);
          r.erase("result");  // (a result can be large: GET the replay for it)
          list.push_back(std::move(r));
        }
        json out = {{"replays", list}, {"total_size", store.count_replays(q.state)}};
        add_paging(out, page, "replays", q.context);
        send_json(res, 200, out);
      }));
  replay_run_trajectory_route();
  // a run as an MCAP file (made and stored as the replay ran)
  get(std::string("/v1/replays/") + kId + "/runs/([0-9]{1,6})/recording.mcap",
      wrap([this](const Request& req, Response& res) {
        const std::string id = req.matches[1];
        const int k = std::stoi(req.matches[2]);
        const SucceededReplay rs = succeeded_replay(id, "runs");
        rs.require_run(k);
        auto bytes = store.replay_recording(id, k);
        if (!bytes)
          throw ApiError{404,
                         "run " + std::to_string(k) + " of replay " + id +
                             " has no recording (it ran on a server that kept none, or after "
                             "its replay's first 256 MB of recordings)",
                         {{"run", "no recording"}}};
        send_recording(res, id + "-run" + std::to_string(k) + ".mcap", std::move(*bytes));
      }));
  get(std::string("/v1/replays/") + kId, wrap([this](const Request& req, Response& res) {
        const std::string id = req.matches[1];
        std::string view = req.has_param("view") ? req.get_param_value("view") : "FULL";
        if (view != "FULL" && view != "BASIC") throw invalid_field("view", "must be BASIC or FULL");
        auto r = store.replay(id);
        if (!r) throw not_found("replay " + id);
        if (view == "FULL" && r->state == JobState::kSucceeded) return send_replay(res, *r);
        send_json(res, 200, replay_json(*r, view == "FULL"));
      }));
}

ApiServer::Impl::SucceededReplay ApiServer::Impl::succeeded_replay(const std::string& id,
                                                                   const std::string& what) {
  auto r = store.replay(id);
  if (!r) throw not_found("replay " + id);
  if (r->state != JobState::kSucceeded)
    throw Conflict{"replay " + id + " is " + store::state_name(r->state) + ": its " + what +
                   " come when it has SUCCEEDED"};
  json summary = json::parse(r->result_json);  // small: the runs' parts are stored apart
  return {std::move(*r), std::move(summary)};
}

void ApiServer::Impl::SucceededReplay::require_run(int64_t k) const {
  if (k >= static_cast<int64_t>(summary["runs"].size()))
    throw ApiError{
        404, "replay " + record.id + " has no run " + std::to_string(k), {{"run", "out of range"}}};
}

std::optional<ApiServer::Impl::StoredRun> ApiServer::Impl::stored_run(const std::string& id,
                                                                      int64_t k) {
  auto blobs = store.replay_run(id, static_cast<int>(k));
  if (!blobs) return std::nullopt;
  auto map = store::decode_ros_map(blobs->map);
  if (!map) return std::nullopt;
  return StoredRun{std::move(*blobs), std::move(*map)};
}

// One run's recorded poses with its map's geometry, for playing the run back (the dashboard's
// replay player), streamed from the stored trajectory.
void ApiServer::Impl::replay_run_trajectory_route() {
  get(std::string("/v1/replays/") + kId + "/runs/([0-9]{1,6})/trajectory",
      wrap([this](const Request& req, Response& res) {
        const std::string id = req.matches[1];
        const int k = std::stoi(req.matches[2]);
        const SucceededReplay rs = succeeded_replay(id, "runs");
        rs.require_run(k);
        const store::ReplayRecord* r = &rs.record;
        const json& summary = rs.summary;
        auto stored = stored_run(id, k);
        if (!stored) throw std::runtime_error("stored replay map does not decode");
        const store::RosMap* map = &stored->map;
        store::ReplayRunBlobs* blobs = &stored->blobs;
        if (blobs->trajectory.empty())
          throw ApiError{404,
                         "run " + std::to_string(k) + " of replay " + id +
                             " has no recorded poses (it was asked with trajectories: false)",
                         {{"run", "no trajectory"}}};
        auto q = config::replay_request_from_json(json::parse(r->request_json));
        if (!q.ok()) throw std::runtime_error("stored replay request does not parse");
        const json& run = summary["runs"][k];
        const Experiment e =
            config::replay_experiment(q.value, q.value.arenas[run["arena_index"].get<size_t>()]);
        const json head = {{"replay", id},
                           {"run", k},
                           {"arena", run["arena"]},
                           {"seed", run["seed"]},
                           {"step_s", e.sim.physics.control_period_s},
                           {"robot_radius_m", e.sim.epuck.body_radius_m},
                           {"map",
                            {{"resolution_m", map->resolution_m},
                             {"origin_m", {map->origin_x_m, map->origin_y_m}},
                             {"width", map->width},
                             {"height", map->height}}}};
        std::string prefix = head.dump();
        prefix.pop_back();
        prefix += ",\"trajectory\":";
        res.status = 200;
        res.set_chunked_content_provider(
            kJson,
            never_throws(
                "replay " + id + " run " + std::to_string(k) + " trajectory",
                [prefix, traj = std::move(blobs->trajectory)](size_t, httplib::DataSink& sink) {
                  auto write = [&](std::string_view s) { return sink.write(s.data(), s.size()); };
                  if (!write(prefix) || !store::inflate_text_to(traj, write) || !write("}"))
                    return false;
                  sink.done();
                  return true;
                }));
      }));
}

// A succeeded replay in full: its summary with every run's map and trajectories put back in,
// streamed one run at a time (a replay may hold 2e7 map cells: as one JSON value that was
// gigabytes per request).
void ApiServer::Impl::send_replay(Response& res, const store::ReplayRecord& r) {
  // every run is checked before the 200 goes out: a damaged one is a DATA_LOSS answer, never a
  // 200 with a body cut off where it lies
  const std::vector<std::string> damaged = store.damaged_runs(r.id);
  if (!damaged.empty()) throw store::DataLoss(damaged.front());
  json head = replay_json(r, true);
  json result = std::move(head["result"]);
  head.erase("result");
  auto runs = std::make_shared<json>(std::move(result["runs"]));
  result.erase("runs");
  std::string prefix = head.dump();
  prefix.pop_back();  // the closing brace: "result" follows
  prefix += ",\"result\":";
  std::string members = result.dump();
  members.pop_back();
  prefix += members + (result.empty() ? "" : ",") + "\"runs\":[";
  res.status = 200;
  res.set_chunked_content_provider(
      kJson, never_throws("replay " + r.id, [this, id = r.id, runs, prefix, next = size_t(0)](
                                                size_t, httplib::DataSink& sink) mutable {
        auto write = [&](std::string_view s) { return sink.write(s.data(), s.size()); };
        if (next == 0 && !write(prefix)) return false;
        if (next == runs->size()) {
          if (!write("]}}")) return false;
          sink.done();
          return true;
        }
        const size_t k = next++;
        auto stored = stored_run(id, static_cast<int64_t>(k));
        if (!stored) {
          std::fprintf(stderr, "swarmmapd: replay %s: run %zu has no readable map\n", id.c_str(),
                       k);
          return false;  // the client sees a cut-off document, not a wrong one
        }
        const store::RosMap* map = &stored->map;
        const store::ReplayRunBlobs* blobs = &stored->blobs;
        std::string run = (*runs)[k].dump();
        run.pop_back();
        if (!write((k ? "," : "") + run + ",\"map\":")) return false;
        if (!config::write_map_json(map->width, map->height, map->resolution_m, map->origin_x_m,
                                    map->origin_y_m, map->cells.data(), json::object(), write))
          return false;
        if (!blobs->trajectory.empty() &&
            (!write(",\"trajectory\":") || !store::inflate_text_to(blobs->trajectory, write)))
          return false;
        return write("}");
      }));
}

}  // namespace swarm::api

// Images: job and replay maps, 3D arena views, fitness plots, MAP-Elites archives (PNG, on the
// render thread).
#include "api/server_impl.h"

#include "config/arena_json.h"
#include "config/genome_json.h"
#include "render/map_scene.h"
#include "store/replay_run_codec.h"
#include "swarm/arena.h"
#include "swarm/optimizer.h"
#include "swarm/rng.h"
#include "swarm/simulation.h"

namespace swarm::api {

namespace {
// An archive's quality over its first two descriptors (the best over the others, if any), its
// Pareto front of those two (both maximised) outlined.
render::Heatmap archive_heatmap(const Archive& a) {
  const ArchiveSpec& s = a.spec();
  render::Heatmap h;
  h.columns = s.bins[0];
  h.rows = s.bins.size() > 1 ? s.bins[1] : 1;
  std::tie(h.x_lo, h.x_hi) = s.range(0);
  if (s.bins.size() > 1) std::tie(h.y_lo, h.y_hi) = s.range(1);
  h.x_label = descriptor_name(s.descriptors[0]);
  h.y_label = s.bins.size() > 1 ? descriptor_name(s.descriptors[1]) : "";
  h.value_label = "quality";
  h.values.assign(static_cast<size_t>(h.columns) * h.rows, std::nan(""));
  std::vector<Objectives> points;
  std::vector<int> at;
  for (const auto& [cell, e] : a.cells()) {
    const std::vector<int> b = a.bins_of(cell);
    const int k = b[0] * h.rows + (b.size() > 1 ? b[1] : 0);
    if (!(h.values[k] >= e.quality)) h.values[k] = e.quality;
    points.push_back({e.descriptors[0], e.descriptors.size() > 1 ? e.descriptors[1] : 0.0});
    at.push_back(k);
  }
  for (int i : non_dominated(points)) h.marked.push_back(at[i]);
  return h;
}
}  // namespace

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
  get(job + "/map.png", wrap([this, max_px, flag](const Request& req, Response& res) {
        const store::JobRecord j = job_or_404(req.matches[1]);
        const store::GenerationRecord g = generation_of(req, j);
        render::MapImageOptions o;
        o.long_side_px = static_cast<int>(query_int(req, "size", 512, render::kMinImagePx, max_px));
        o.overlay = flag(req, "overlay", true);
        const std::string key = "jobmap/" + j.id + "/" + std::to_string(g.generation) + "/" +
                                std::to_string(o.long_side_px) + "/" + (o.overlay ? "1" : "0");
        const std::shared_ptr<const TrialRecord> t = recorded_trial(j.id, g);
        // the arena this trial ran in (a job may train on many), from the job's experiment as
        // read once (no JSON is parsed here)
        const std::shared_ptr<const Experiment> e = job_experiment(j);
        const ArenaSpec arena = trial_arena_spec(*e, t->generation, t->trial);
        const double radius_m = e->sim.epuck.body_radius_m;
        send_png(req, res, key, req.has_param("generation"),
                 [t, arena, radius_m, o](render::GlRenderer& gl) {
                   return gl.map(render::recorded_trial_scene(*t, arena, radius_m), o);
                 });
      }));
  get(job + "/fitness.png", wrap([this, max_px](const Request& req, Response& res) {
        const store::JobRecord j = job_or_404(req.matches[1]);
        render::PlotOptions o;
        o.width_px = static_cast<int>(query_int(req, "width", 800, 64, max_px));
        o.height_px = static_cast<int>(query_int(req, "height", 450, 64, max_px));
        std::vector<render::PlotSeries> series = {{"best", {31, 119, 180}, {}, {}},
                                                  {"mean", {44, 160, 44}, {}, {}},
                                                  {"worst", {214, 39, 40}, {}, {}}};
        for (int from = 0;;) {
          auto page = store.generations(j.id, from, 1000);
          // (a plot of what is intact would be a different curve: a gap is no plot)
          if (!page.damaged.empty()) throw store::DataLoss(page.damaged.front());
          for (const auto& g : page.records) {
            series[0].y.push_back(g.best);
            series[1].y.push_back(g.mean);
            series[2].y.push_back(g.worst);
          }
          if (!page.more) break;
          from = static_cast<int>(page.last_key) + 1;
        }
        // the validated generations' scores (evolution.validation), where there are any
        if (job_experiment(j)->validation) {
          render::PlotSeries v{"validation (coverage while connected)", {148, 103, 189}, {}, {}};
          for (const store::ValidationRecord& r : store.validations(j.id)) {
            v.x.push_back(r.generation);
            v.y.push_back(r.score);
          }
          if (!v.y.empty()) series.push_back(std::move(v));
        }
        const std::string key = "fitness/" + j.id + "/" + std::to_string(series[0].y.size()) + "/" +
                                std::to_string(o.width_px) + "x" + std::to_string(o.height_px);
        send_png(req, res, key, store::is_terminal(j.state),
                 [series, o](render::GlRenderer& gl) { return gl.fitness_plot(series, o); });
      }));
  get(job + "/archive.png", wrap([this, max_px](const Request& req, Response& res) {
        const store::JobRecord j = job_or_404(req.matches[1]);
        map_elites_experiment(j);  // (404 before the options and the generation)
        render::PlotOptions o;
        o.width_px = static_cast<int>(query_int(req, "width", 800, 64, max_px));
        o.height_px = static_cast<int>(query_int(req, "height", 600, 64, max_px));
        const store::GenerationRecord g = generation_of(req, j);
        const render::Heatmap h = archive_heatmap(stored_archive(j, g.generation));
        const std::string key = "archive/" + j.id + "/" + std::to_string(g.generation) + "/" +
                                std::to_string(o.width_px) + "x" + std::to_string(o.height_px);
        send_png(req, res, key, req.has_param("generation"),
                 [h, o](render::GlRenderer& gl) { return gl.heatmap(h, o); });
      }));
  get(std::string("/v1/replays/") + kId + "/map.png",
      wrap([this, max_px, flag](const Request& req, Response& res) {
        const std::string id = req.matches[1];
        const SucceededReplay rs = succeeded_replay(id, "maps");
        const json& result = rs.summary;
        const json request = json::parse(rs.record.request_json);
        const int64_t run = query_int(req, "run", 0, 0, 1000000);
        rs.require_run(run);
        render::MapImageOptions o;
        o.long_side_px = static_cast<int>(query_int(req, "size", 512, render::kMinImagePx, max_px));
        o.overlay = flag(req, "overlay", true);
        const json& rj = result["runs"][run];
        auto stored = stored_run(id, run);
        if (!stored) throw std::runtime_error("stored replay map does not decode");
        const store::ReplayRunBlobs* blobs = &stored->blobs;
        store::RosMap* map = &stored->map;
        render::MapScene scene;
        scene.width = map->width;
        scene.height = map->height;
        scene.resolution_m = map->resolution_m;
        scene.origin_m = {map->origin_x_m, map->origin_y_m};
        scene.cells = std::move(map->cells);
        auto arena = config::arena_from_json(request["arenas"][rj["arena_index"].get<size_t>()]);
        if (arena.ok()) {
          scene.arena = arena.value;
          scene.has_arena = true;
        }
        // paths=0: the map and the walls only (the dashboard's player draws the robots)
        if (!blobs->trajectory.empty() && flag(req, "paths", true)) {
          auto text = store::inflate_text(blobs->trajectory);
          if (!text) throw std::runtime_error("stored replay trajectory does not decode");
          const json t = json::parse(*text);
          std::vector<std::vector<Pose2>> paths(t["robots"].get<size_t>());
          for (const auto& step : t["poses"])
            for (size_t k = 0; k < step.size() && k < paths.size(); ++k)
              paths[k].push_back(
                  {step[k][0].get<double>(), step[k][1].get<double>(), step[k][2].get<double>()});
          render::set_paths(scene, paths);
        }
        const std::string key = "replaymap/" + id + "/" + std::to_string(run) + "/" +
                                std::to_string(o.long_side_px) + "/" + (o.overlay ? "1" : "0") +
                                (flag(req, "paths", true) ? "" : "/nopaths");
        const render::MapScene s = std::move(scene);
        send_png(req, res, key, true, [s, o](render::GlRenderer& gl) { return gl.map(s, o); });
      }));
  get("/v1/arenas/([A-Za-z0-9_-]{1,64})\\.png",
      wrap([this, max_px](const Request& req, Response& res) {
        const std::string name = req.matches[1];
        auto arena = config::load_builtin_arena(name);
        if (!arena.ok()) throw not_found("arena " + name);
        render::ArenaScene scene;
        scene.arena = arena.value;
        render::ArenaImageOptions o;
        o.width_px = static_cast<int>(
            query_int(req, "width", 800, render::kMinImagePx, std::min(max_px, 2048)));
        o.height_px = static_cast<int>(
            query_int(req, "height", 600, render::kMinImagePx, std::min(max_px, 2048)));
        const int64_t robots = query_int(req, "robots", 4, 0, 100);
        const int64_t seed = query_int(req, "seed", 1, 0, INT64_MAX);
        if (robots > 0) {
          // where a trial with this seed would start them
          // (the start poses alone, from the same placement stream a trial uses; no simulation)
          const EpuckParams epuck;
          auto placed = place_robots(
              scene.arena, static_cast<int>(robots), epuck.body_radius_m,
              derive_seed(static_cast<uint64_t>(seed), {stream_id(Stream::kPlacement)}));
          if (!placed.ok()) throw invalid_field("robots", placed.problems.front().message);
          scene.robots = placed.value;
        }
        const std::string key = "arena/" + name + "/" + std::to_string(o.width_px) + "x" +
                                std::to_string(o.height_px) + "/" + std::to_string(robots) + "/" +
                                std::to_string(seed);
        send_png(req, res, key, true,
                 [scene, o](render::GlRenderer& gl) { return gl.arena(scene, o); });
      }));
}

}  // namespace swarm::api

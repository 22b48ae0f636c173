// Jobs: submit, validate, list, get, delete, actions; their generations, genomes, maps, metrics.
#include "api/server_impl.h"

#include <optional>
#include <regex>

#include "config/archive_json.h"
#include "config/genome_json.h"
#include "config/job_json.h"
#include "config/map_json.h"
#include "swarm/neural_network.h"

namespace swarm::api {

namespace {
// A submission's request_id, taken out of the spec's keys; the problem when it is not one.
std::optional<Problem> take_request_id(json& body, std::string& out) {
  if (!body.contains("request_id")) return std::nullopt;
  const json r = body["request_id"];
  body.erase("request_id");
  static const std::regex ok(config::kRequestIdPattern);
  if (!r.is_string() || r.get<std::string>().empty() ||
      r.get<std::string>().size() > config::kMaxRequestIdBytes ||
      !std::regex_match(r.get<std::string>(), ok))
    return Problem{"request_id", "must be a string of 1 to 128 letters, digits or ._:-"};
  out = r.get<std::string>();
  return std::nullopt;
}
}  // namespace

void ApiServer::Impl::jobs_routes() {
  post("/v1/jobs", wrap([this](const Request& req, Response& res) {
         json body = parse_body(req);
         std::string request_id;
         if (auto bad = take_request_id(body, request_id))
           throw invalid_field(bad->path, bad->message);
         auto job = config::job_from_json(body, false);
         if (job.ok()) job.problems = beyond_limits(job.value);
         if (!job.ok()) throw invalid_problems("job spec", job.problems);
         const std::string spec = config::job_to_json(job.value).dump();
         store::JobRecord rec;
         bool created = false;
         const auto r = jobs.submit(job.value, request_id, rec, created);
         if (r == service::ActionResult::kQueueFull)
           throw ApiError{429,
                          "too many jobs that have not ended (queued, running or paused; "
                          "limits.max_queued_jobs): let some finish, or cancel or delete "
                          "some, then retry",
                          {}};
         if (!created && rec.spec_json != spec)
           throw Conflict{"request_id " + request_id + " was already used for job " + rec.id +
                              " with a different spec",
                          true};
         res.set_header("Location", "/v1/jobs/" + rec.id);
         send_json(res, 201, job_resource(rec));
       }));
  // a dry run for forms: 200 with the verdict and every problem, so that a browser can show them
  // without a failed request; nothing is created
  post("/v1/jobs:validate", wrap([this](const Request& req, Response& res) {
         json body = parse_body(req);
         std::string request_id;  // (checked as the submission checks it, then set aside)
         const std::optional<Problem> bad = take_request_id(body, request_id);
         auto job = config::job_from_json(body, false);
         if (job.ok()) job.problems = beyond_limits(job.value);
         if (bad) job.problems.insert(job.problems.begin(), *bad);
         json problems = json::array();
         for (const Problem& p : job.problems)
           problems.push_back({{"field", p.path}, {"description", p.message}});
         json out = {{"valid", job.ok()}, {"problems", problems}};
         if (job.ok()) out["spec"] = config::job_to_json(job.value);
         send_json(res, 200, out);
       }));
  get("/v1/jobs", wrap([this](const Request& req, Response& res) {
        const ListQuery q = list_query(req, "jobs");
        const int size = q.size;
        const auto page = store.jobs(q.after, size, q.state, q.newest);
        json list = json::array();
        for (const store::JobRecord& j : page.records) list.push_back(job_resource(j, false));
        json out = {{"jobs", list},
                    {"total_size", store.count_jobs(q.state)},
                    {"running_jobs", jobs.running_jobs()},
                    {"max_running_jobs", jobs.max_running_jobs()}};
        add_paging(out, page, "jobs", q.context);
        send_json(res, 200, out);
      }));
  get(std::string("/v1/jobs/") + kId, wrap([this](const Request& req, Response& res) {
        send_json(res, 200, job_resource(job_or_404(req.matches[1])));
      }));
  del(std::string("/v1/jobs/") + kId, wrap([this](const Request& req, Response& res) {
        const std::string id = req.matches[1];
        const auto r = jobs.remove(id);
        if (r == service::ActionResult::kNotFound) throw not_found("job " + id);
        if (r == service::ActionResult::kIllegal)
          throw Conflict{"job " + id + " is RUNNING: cancel or pause it first"};
        send_json(res, 200, json::object());
      }));
  post(std::string("/v1/jobs/") + kId + ":(cancel|pause|resume)",
       wrap([this](const Request& req, Response& res) {
         const std::string id = req.matches[1], verb = req.matches[2];
         const store::JobAction action = verb == "cancel"  ? store::JobAction::kCancel
                                         : verb == "pause" ? store::JobAction::kPause
                                                           : store::JobAction::kResume;
         store::JobRecord rec;
         const auto r = jobs.act(id, action, rec);
         if (r == service::ActionResult::kNotFound) throw not_found("job " + id);
         if (r == service::ActionResult::kIllegal)
           throw Conflict{"cannot " + verb + " job " + id + " in state " +
                          store::state_name(rec.state)};
         send_json(res, 200, job_resource(rec));
       }));
}

Problems ApiServer::Impl::beyond_limits(const Experiment& e) const {
  Problems out;
  const double genes = static_cast<double>(weight_count(e.network));
  const double held = static_cast<double>(e.ga.population) * genes;
  if (held > cfg.limits.max_job_genes) {
    const std::string why = "population x genes = " + std::to_string(e.ga.population) + " x " +
                            std::to_string(static_cast<int64_t>(genes)) + " = " +
                            std::to_string(static_cast<int64_t>(held)) +
                            " genes, beyond this server's limits.max_job_genes = " +
                            std::to_string(static_cast<int64_t>(cfg.limits.max_job_genes)) +
                            " (a checkpoint holds 8 bytes a gene): a smaller population or network";
    out.push_back({"evolution.population", why});
    out.push_back({"controller", why});
  }
  return out;
}

void ApiServer::Impl::stream_map(Response& res, std::shared_ptr<const std::vector<int8_t>> cells,
                                 int width, int height, double resolution_m, double origin_x_m,
                                 double origin_y_m, json extra) {
  res.status = 200;
  res.set_chunked_content_provider(
      kJson, never_throws("map", [=, extra = std::move(extra)](size_t, httplib::DataSink& sink) {
        const bool ok = config::write_map_json(
            width, height, resolution_m, origin_x_m, origin_y_m, cells->data(), extra,
            [&](std::string_view piece) { return sink.write(piece.data(), piece.size()); });
        if (ok) sink.done();
        return ok;
      }));
}

void ApiServer::Impl::job_result_routes() {
  const std::string job = std::string("/v1/jobs/") + kId;
  get(job + "/generations", wrap([this](const Request& req, Response& res) {
        const store::JobRecord j = job_or_404(req.matches[1]);
        const int size = page_size(req, cfg.limits);
        const int64_t from = std::max<int64_t>(0, read_token(req, "generations", j.id));
        auto page = store.generations(j.id, static_cast<int>(from), size);
        json list = json::array();
        for (const store::GenerationRecord& g : page.records) list.push_back(generation_json(g));
        json out = {{"generations", list}, {"total_size", j.generations_done}};
        // (the token says where the next page starts: the generation after this page's last)
        page.last_key += 1;
        add_paging(out, page, "generations", j.id);
        send_json(res, 200, out);
      }));
  // (the genome file is made here, from the generation's genes and the job's experiment)
  auto send_genome = [this](Response& res, const store::JobRecord& j,
                            const store::GenerationRecord& g, const std::string& label) {
    res.set_header("Content-Disposition",
                   "attachment; filename=\"" + j.id + "-" + label + "-genome.json\"");
    res.status = 200;
    res.set_content(config::genome_to_json(stored_genome(j, g)).dump(), kJson);
  };
  get(job + "/genomes/best", wrap([this, send_genome](const Request& req, Response& res) {
        const store::JobRecord j = job_or_404(req.matches[1]);
        auto g = store.best_generation(j.id);
        if (!g) throw not_found("job " + j.id + " has no generation yet; its best genome");
        send_genome(res, j, *g, "best");
      }));
  get(job + "/genomes/champion", wrap([this](const Request& req, Response& res) {
        const store::JobRecord j = job_or_404(req.matches[1]);
        auto file = champion_genome(j);
        if (!file)
          throw not_found(
              "job " + j.id + " has no " +
              (job_experiment(j)->validation ? "validated generation yet" : "generation yet") +
              "; its champion");
        res.set_header("Content-Disposition",
                       "attachment; filename=\"" + j.id + "-champion-genome.json\"");
        res.status = 200;
        res.set_content(config::genome_to_json(*file).dump(), kJson);
      }));
  get(job + "/validations", wrap([this](const Request& req, Response& res) {
        const store::JobRecord j = job_or_404(req.matches[1]);
        json list = json::array();
        for (const store::ValidationRecord& v : store.validations(j.id))
          list.push_back(validation_json(v));
        json out = {{"validations", list}};
        if (auto c = store.champion(j.id)) out["champion"] = validation_json(*c);
        if (const auto e = job_experiment(j); e->validation) out["suite"] = e->validation->name();
        send_json(res, 200, out);
      }));
  get(job + "/archive", wrap([this](const Request& req, Response& res) {
        const store::JobRecord j = job_or_404(req.matches[1]);
        map_elites_experiment(j);  // (404 before the generation is looked at)
        const store::GenerationRecord g = generation_of(req, j);
        const Archive a = stored_archive(j, g.generation);
        send_json(res, 200,
                  {{"job", j.id},
                   {"generation", g.generation},
                   {"archive", config::archive_to_json(a.spec())},
                   {"cell_count", a.cell_count()},
                   {"filled", a.cells().size()},
                   {"filled_share", a.filled_share()},
                   {"qd_score", a.qd_score()},
                   {"cells", config::archive_cells_json(a, false)}});
      }));
  get(job + "/archive/cells/([0-9]{1,6})/genome", wrap([this](const Request& req, Response& res) {
        const store::JobRecord j = job_or_404(req.matches[1]);
        const auto e = map_elites_experiment(j);
        const int cell = std::stoi(req.matches[2]);
        const store::GenerationRecord g = generation_of(req, j);
        const Archive a = stored_archive(j, g.generation);
        const Elite* el = a.at(cell);
        if (!el)
          throw not_found("cell " + std::to_string(cell) + " of job " + j.id + "'s archive (" +
                          std::to_string(a.cells().size()) + " of " +
                          std::to_string(a.cell_count()) + " cells are filled)");
        config::GenomeFile file{*e, el->genes, el->quality, el->generation, el->index, {}};
        file.provenance = {{"chosen", "cell " + std::to_string(cell) + " of the job's archive"},
                           {"job", j.id},
                           {"cell", config::archive_cell_json(a, cell, *el, false)}};
        res.set_header("Content-Disposition", "attachment; filename=\"" + j.id + "-cell" +
                                                  std::to_string(cell) + "-genome.json\"");
        res.status = 200;
        res.set_content(config::genome_to_json(file).dump(), kJson);
      }));
  get(job + "/genomes/([^/]{1,32})", wrap([this, send_genome](const Request& req, Response& res) {
        const store::JobRecord j = job_or_404(req.matches[1]);
        const std::string text = req.matches[2];
        int64_t g = 0;
        const auto r = std::from_chars(text.data(), text.data() + text.size(), g);
        if (r.ec != std::errc() || r.ptr != text.data() + text.size() || g < 0)
          throw invalid_field("generation", "must be \"best\" or a generation number >= 0");
        auto rec =
            g < j.generations_done ? store.generation(j.id, static_cast<int>(g)) : std::nullopt;
        if (!rec) throw not_found("generation " + text + " of job " + j.id);
        send_genome(res, j, *rec, "gen" + text);
      }));
  get(job + "/map", wrap([this](const Request& req, Response& res) {
        const store::JobRecord j = job_or_404(req.matches[1]);
        const store::GenerationRecord g = generation_of(req, j);
        const std::shared_ptr<const TrialRecord> t = recorded_trial(j.id, g);
        // (the cells made once per generation: ros_map() holds 5 bytes a cell meanwhile)
        auto cells = ros_maps.get(j.id + "/" + std::to_string(g.generation), [&] {
          return std::make_shared<const std::vector<int8_t>>(ros_map(t->grid));
        });
        stream_map(res, std::move(cells), t->grid.width, t->grid.height, t->grid.resolution_m,
                   t->grid.origin_x_m, t->grid.origin_y_m,
                   {{"job", j.id}, {"generation", g.generation}, {"genome_index", g.best_index}});
      }));
  // the generation's recorded trial as an MCAP file (made and stored with the generation)
  get(job + "/generations/([0-9]{1,9})/recording.mcap",
      wrap([this](const Request& req, Response& res) {
        const store::JobRecord j = job_or_404(req.matches[1]);
        const std::string text = req.matches[2];
        const int64_t g = std::stoll(text);
        if (g >= j.generations_done) throw not_found("generation " + text + " of job " + j.id);
        auto bytes = store.generation_recording(j.id, static_cast<int>(g));
        if (!bytes)
          throw ApiError{404,
                         "generation " + text + " of job " + j.id +
                             " has no recording (it ran on a server that kept none, or one that "
                             "kept every k-th generation's: recordings_every_generations)",
                         {{"generation", "no recording"}}};
        send_recording(res, j.id + "-gen" + text + ".mcap", std::move(*bytes));
      }));
  get(job + "/metrics", wrap([this](const Request& req, Response& res) {
        const store::JobRecord j = job_or_404(req.matches[1]);
        // (the latest generation by default, as /map and map.png: generation=best for the best)
        const store::GenerationRecord g = generation_of(req, j);
        json m = json::parse(g.metrics_json);
        m["job"] = j.id;
        send_json(res, 200, m);
      }));
}

}  // namespace swarm::api

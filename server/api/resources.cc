#include "api/resources.h"

#include "jobs/results.h"

namespace swarm::api {

namespace {
void put_time(nlohmann::json& j, const char* key, const std::string& t) {
  if (!t.empty()) j[key] = t;
}
}  // namespace

nlohmann::json job_json(const store::JobRecord& j, int queue_position, bool with_spec) {
  nlohmann::json out = {{"id", j.id},
                        {"name", j.name},
                        {"state", store::state_name(j.state)},
                        {"generation", j.generations_done},
                        {"generations", j.total_generations}};
  if (!j.request_id.empty()) out["request_id"] = j.request_id;
  out["spec_hash"] = j.spec_hash;
  out["spec_version"] = j.spec_version;
  if (queue_position > 0) out["queue_position"] = queue_position;
  put_time(out, "create_time", j.created_at);
  put_time(out, "start_time", j.started_at);
  put_time(out, "end_time", j.ended_at);
  if (j.has_stats) {
    out["best_fitness"] = j.best_fitness;
    out["mean_fitness"] = j.last_mean_fitness;
    out["evaluations_per_second"] = j.evals_per_s;
    if (j.state == store::JobState::kRunning || j.state == store::JobState::kQueued) {
      const double per_generation = j.run_wall_s / j.generations_done;
      out["eta_seconds"] = per_generation * (j.total_generations - j.generations_done);
    }
  }
  if (j.state == store::JobState::kFailed) out["error"] = j.error;
  if (with_spec) out["spec"] = nlohmann::json::parse(j.spec_json);
  return out;
}

nlohmann::json generation_json(const store::GenerationRecord& g) {
  nlohmann::json out = {{"generation", g.generation},
                        {"best", g.best},
                        {"mean", g.mean},
                        {"worst", g.worst},
                        {"std", g.std},
                        {"wall_s", g.wall_s},
                        {"evaluations_per_second", g.evals_per_s},
                        {"best_index", g.best_index},
                        {"failed_genomes", g.failed_genomes}};
  // MAP-Elites: the archive's figures after the generation (the metrics keep them)
  if (const auto a = jobs::archive_figures(g.metrics_json)) {
    out["qd_score"] = a->qd_score;
    out["filled_share"] = a->filled_share;
  }
  return out;
}

nlohmann::json validation_json(const store::ValidationRecord& v) {
  nlohmann::json candidates = nlohmann::json::parse(v.candidates_json, nullptr, false);
  return {{"generation", v.generation},
          {"candidate", v.candidate},
          {"score", v.score},
          {"connected_fraction", v.connected},
          {"eligible", v.eligible},
          {"candidates", candidates.is_array() ? candidates : nlohmann::json::array()}};
}

namespace {
// What a replay ran, in a line for lists: the controller (a genome's job and generation, or a
// baseline), then the suite or the arenas and seeds.
std::string replay_summary(const nlohmann::json& q) {
  if (!q.is_object()) return "";
  std::string who = q.value("controller", "genome");
  if (who == "genome" && q.contains("genome") && q["genome"].is_object()) {
    const nlohmann::json& g = q["genome"];
    who = "genome of " +
          (g.contains("job") && g["job"].is_object() ? g["job"].value("name", "a job") : "a job");
    if (g.contains("generation") && g["generation"].is_number_integer())
      who += " (generation " + std::to_string(g["generation"].get<int64_t>()) + ")";
  }
  std::string where;
  if (q.contains("suite")) {
    const nlohmann::json& s = q["suite"];
    where = "suite " + (s.is_string() ? s.get<std::string>()
                                      : (s.is_object() ? s.value("name", "inline") : "inline"));
  } else {
    for (const nlohmann::json& a : q.value("arenas", nlohmann::json::array()))
      where += (where.empty() ? "" : ", ") +
               (a.is_string() ? a.get<std::string>()
                              : (a.is_object() ? a.value("name", "an inline arena") : "?"));
    const size_t seeds = q.value("seeds", nlohmann::json::array()).size();
    where += " x " + std::to_string(seeds) + (seeds == 1 ? " seed" : " seeds");
  }
  // a branched replay: where its branches start and what they run
  std::string branch;
  if (q.contains("branch") && q["branch"].is_object()) {
    const nlohmann::json& b = q["branch"];
    branch = ", branched at step " + std::to_string(b.value("from_step", int64_t{0}));
    if (b.contains("then") && b["then"].is_string())
      branch += " to " + b["then"].get<std::string>();
    if (b.contains("branches") && b["branches"].is_number_integer())
      branch += " x " + std::to_string(b["branches"].get<int64_t>()) + " noise draws";
  }
  return who + " on " + where + branch;
}
}  // namespace

nlohmann::json replay_json(const store::ReplayRecord& r, bool full) {
  nlohmann::json out = {{"id", r.id}, {"state", store::state_name(r.state)}};
  const nlohmann::json request = nlohmann::json::parse(r.request_json, nullptr, false);
  out["summary"] = replay_summary(request);
  put_time(out, "create_time", r.created_at);
  put_time(out, "start_time", r.started_at);
  put_time(out, "end_time", r.ended_at);
  if (r.state == store::JobState::kFailed) out["error"] = r.error;
  if (full) out["request"] = request;
  // the summary: the runs' maps and trajectories are streamed by GET /v1/replays/{id}
  if (r.state == store::JobState::kSucceeded && !r.result_json.empty())
    out["result"] = nlohmann::json::parse(r.result_json);
  return out;
}

}  // namespace swarm::api

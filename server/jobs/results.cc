#include "jobs/results.h"

#include <cmath>

namespace swarm::jobs {

namespace {
// The field's metrics of one trial.
void add_field_metrics(nlohmann::json& j, const TrialResult& t) {
  if (!t.mapped) return;
  j["coverage_while_connected"] = t.coverage_while_connected;
  j["lcn_mean_m2"] = t.field.lcn_mean_m2;
  j["lcn_final_m2"] = t.field.lcn_final_m2;
  j["t50_s"] = time_or_null(t.field.t50_s);
  j["t90_s"] = time_or_null(t.field.t90_s);
  j["overlap_rate"] = t.field.overlap_rate;
}
}  // namespace

nlohmann::json genome_metrics_json(const GenomeResult& r) {
  nlohmann::json trials = nlohmann::json::array();
  double cov = 0, prec = 0, rec = 0, conn = 0;
  for (const TrialResult& t : r.trials) {
    nlohmann::json one = {{"fitness", t.fitness},
                          {"failure", failure_name(t.failure)},
                          {"robots", t.robots},
                          {"coverage", t.map.coverage},
                          {"occupied_precision", t.map.occupied_precision},
                          {"occupied_recall", t.map.occupied_recall},
                          {"connected_fraction", t.connected_fraction},
                          {"layer_intervention", t.layer_intervention},
                          {"path_length_m", t.path_length_m}};
    add_field_metrics(one, t);
    trials.push_back(one);
    cov += t.map.coverage;
    prec += t.map.occupied_precision;
    rec += t.map.occupied_recall;
    conn += t.connected_fraction;
  }
  const double n = r.trials.empty() ? 1.0 : static_cast<double>(r.trials.size());
  return {{"fitness", r.fitness},
          {"failed_trials", r.failed_trials},
          {"mean",
           {{"coverage", cov / n},
            {"occupied_precision", prec / n},
            {"occupied_recall", rec / n},
            {"connected_fraction", conn / n}}},
          {"trials", trials}};
}

nlohmann::json validation_candidates_json(const ValidationResult& v) {
  nlohmann::json out = nlohmann::json::array();
  auto one = [&](const ValidationCandidate& c) {
    nlohmann::json j = {
        {"index", c.index},
        {"fitness", std::isnan(c.fitness) ? nlohmann::json() : nlohmann::json(c.fitness)},
        {"score", c.score},
        {"connected_fraction", c.connected},
        {"eligible", c.eligible}};
    if (c.per_suite.size() > 1) {  // (with one suite, the candidate's own figures)
      j["per_suite"] = nlohmann::json::array();
      for (const SuiteScore& s : c.per_suite)
        j["per_suite"].push_back({{"score", s.score}, {"connected_fraction", s.connected}});
    }
    out.push_back(std::move(j));
  };
  one(v.champion());
  for (size_t k = 0; k < v.candidates.size(); ++k)
    if (static_cast<int>(k) != v.best) one(v.candidates[k]);
  return out;
}

nlohmann::json champion_provenance(const ValidationSpec& v, int generation, int candidate,
                                   double score, double connected, bool eligible) {
  return {{"chosen", "the validation champion: the best coverage while connected on suite " +
                         v.name() + " of every validated generation"},
          {"validation",
           {{"suite", v.name()},
            {"generation", generation},
            {"candidate", candidate < 0 ? nlohmann::json("centroid") : nlohmann::json(candidate)},
            {"score", score},
            {"connected_fraction", connected},
            {"eligible", eligible}}}};
}

nlohmann::json archive_metrics_json(const ArchiveStats& a) {
  return {{"filled", a.filled},
          {"filled_share", a.filled_share},
          {"qd_score", a.qd_score},
          {"changed", a.changes.size()}};
}

std::optional<ArchiveFigures> archive_figures(const std::string& metrics_json) {
  // (most jobs have none: they are not parsed)
  if (metrics_json.find("\"archive\"") == std::string::npos) return std::nullopt;
  const nlohmann::json m = nlohmann::json::parse(metrics_json, nullptr, false);
  if (!m.is_object() || !m.contains("archive") || !m["archive"].is_object()) return std::nullopt;
  return ArchiveFigures{m["archive"].value("qd_score", 0.0),
                        m["archive"].value("filled_share", 0.0)};
}

nlohmann::json front_json(const std::vector<FrontPoint>& front) {
  nlohmann::json out = nlohmann::json::array();
  for (const FrontPoint& p : front)
    out.push_back({{"index", p.index},
                   {"coverage", p.coverage},
                   {"connected_fraction", p.connected_fraction},
                   {"fitness", p.fitness}});
  return out;
}

nlohmann::json replay_run_json(int64_t seed, const TrialResult& r) {
  double path = 0;
  for (double p : r.path_length_m) path += p;
  path /= r.path_length_m.empty() ? 1.0 : static_cast<double>(r.path_length_m.size());
  nlohmann::json j = {{"seed", seed},
                      {"fitness", r.fitness},
                      {"failure", failure_name(r.failure)},
                      {"coverage", r.map.coverage},
                      {"occupied_precision", r.map.occupied_precision},
                      {"occupied_recall", r.map.occupied_recall},
                      {"connected_fraction", r.connected_fraction},
                      {"layer_intervention", r.layer_intervention},
                      {"mean_path_length_m", path},
                      {"path_length_m", r.path_length_m},
                      {"pose_error_mean_m", r.pose_error.mean_m},
                      {"pose_error_final_m", r.pose_error.final_m}};
  add_field_metrics(j, r);
  return j;
}

nlohmann::json replay_mean_json(const nlohmann::json& runs) {
  nlohmann::json mean = nlohmann::json::object();
  for (const char* key :
       {"fitness", "coverage", "occupied_precision", "occupied_recall", "connected_fraction",
        "mean_path_length_m", "coverage_while_connected", "lcn_mean_m2", "overlap_rate",
        "pose_error_mean_m", "pose_error_final_m", "layer_intervention"}) {
    double sum = 0;
    bool all = true;
    for (const auto& r : runs) {
      all = all && r.contains(key);
      if (r.contains(key)) sum += r.at(key).get<double>();
    }
    if (!all) continue;  // (runs recorded before the key existed)
    mean[key] = runs.empty() ? 0.0 : sum / static_cast<double>(runs.size());
  }
  return mean;
}

}  // namespace swarm::jobs

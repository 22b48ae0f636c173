#include "jobs/results.h"

namespace swarm::jobs {

nlohmann::json genome_metrics_json(const GenomeResult& r) {
  nlohmann::json trials = nlohmann::json::array();
  double cov = 0, prec = 0, rec = 0, conn = 0;
  for (const TrialResult& t : r.trials) {
    trials.push_back({{"fitness", t.fitness},
                      {"failure", failure_name(t.failure)},
                      {"coverage", t.map.coverage},
                      {"occupied_precision", t.map.occupied_precision},
                      {"occupied_recall", t.map.occupied_recall},
                      {"connected_fraction", t.connected_fraction},
                      {"path_length_m", t.path_length_m}});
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
  return {{"seed", seed},
          {"fitness", r.fitness},
          {"failure", failure_name(r.failure)},
          {"coverage", r.map.coverage},
          {"occupied_precision", r.map.occupied_precision},
          {"occupied_recall", r.map.occupied_recall},
          {"connected_fraction", r.connected_fraction},
          {"mean_path_length_m", path},
          {"path_length_m", r.path_length_m}};
}

nlohmann::json replay_mean_json(const nlohmann::json& runs) {
  nlohmann::json mean = nlohmann::json::object();
  for (const char* key : {"fitness", "coverage", "occupied_precision", "occupied_recall",
                          "connected_fraction", "mean_path_length_m"}) {
    double sum = 0;
    for (const auto& r : runs) sum += r.at(key).get<double>();
    mean[key] = runs.empty() ? 0.0 : sum / static_cast<double>(runs.size());
  }
  return mean;
}

}  // namespace swarm::jobs

// What the tests of swarmmapd as a process share: the daemon on a data directory, JSON calls
// to its API, waiting for a job's state, and the uninterrupted `swarmmap evolve` of a spec to
// compare a job's history with.
#pragma once

#include <gtest/gtest.h>
#include <httplib.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.h"

namespace swarm::testing::daemon {

using nlohmann::json;
namespace fs = std::filesystem;

inline fs::path temp_path(const std::string& name) {
  return swarm::testing::temp_path("swarmmapd", name);
}

// swarmmapd on `data_dir`, without DDS, on a free port; `launcher` goes before it (mpirun and
// its flags).
class Daemon : public swarm::testing::ChildProcess {
 public:
  Daemon(const fs::path& data_dir, const fs::path& log, std::vector<std::string> extra = {},
         std::vector<std::string> launcher = {})
      : ChildProcess(args(data_dir, extra, launcher), log) {}

 private:
  static std::vector<std::string> args(const fs::path& data_dir,
                                       const std::vector<std::string>& extra,
                                       std::vector<std::string> a) {
    a.insert(a.end(), {swarm::testing::binary("swarmmapd"), "--data-dir", data_dir.string(),
                       "--dds", "off"});
    // 2 evaluation threads and any free port unless the test says otherwise (a flag given
    // twice is refused)
    if (std::find(extra.begin(), extra.end(), "--workers") == extra.end())
      a.insert(a.end(), {"--workers", "2"});
    if (std::find(extra.begin(), extra.end(), "--port") == extra.end())
      a.insert(a.end(), {"--port", "0"});
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
};

inline json get(int port, const std::string& path) {
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(30, 0);
  auto r = c.Get(path.c_str());
  return r ? json::parse(r->body, nullptr, false) : json();
}

inline json post(int port, const std::string& path, const std::string& body,
                 int* status = nullptr) {
  httplib::Client c("127.0.0.1", port);
  auto r = c.Post(path.c_str(), body, "application/json");
  if (status) *status = r ? r->status : 0;
  return r ? json::parse(r->body, nullptr, false) : json();
}

// Long enough to be killed in the middle: 60 generations of about 40 ms on 2 cores.
inline std::string long_spec() {
  return R"({"schema_version": 1, "name": "recovery", "seed": 11, "arena": "environment_1",
    "swarm": {"robots": 3}, "sensors": {"rab": {"enabled": true, "range_m": 0.6}},
    "evolution": {"population": 12, "elite": 2, "generations": 60},
    "evaluation": {"trials": 2, "steps": 600}, "fitness": {"name": "report_final"}})";
}

inline json wait_until(int port, const std::string& id,
                       const std::function<bool(const json&)>& done, double timeout_s = 300) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  json j;
  while (std::chrono::steady_clock::now() < until) {
    j = get(port, "/v1/jobs/" + id);
    if (j.is_object() && done(j)) return j;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ADD_FAILURE() << "timed out; last " << j.dump();
  return j;
}

// What `swarmmap evolve` writes for the spec: generations.csv rows and the best genome.
struct CliRun {
  std::vector<std::vector<double>> rows;  // best, mean, worst, std per generation
  std::vector<double> best_genes;
  int best_generation = -1;
  json last_front;  // NSGA-II: pareto_front.json
  // evolution.validation: validation.csv's rows (generation, candidate, score, connected,
  // eligible) and champion_genome.json's genes
  std::vector<std::vector<double>> validation_rows;
  std::vector<double> champion_genes;
  json archive;  // MAP-Elites: archive.json
};

// `extra`: more flags for swarmmap evolve; `launcher` goes before it (mpirun and its flags)
inline CliRun cli_evolve(const std::string& spec, const fs::path& dir,
                         const std::string& extra = "", const std::string& launcher = "") {
  fs::create_directories(dir);
  std::ofstream(dir / "spec.json") << spec;
  const std::string cmd = launcher + (launcher.empty() ? "" : " ") + std::string(SWARM_BINARY_DIR) +
                          "/swarmmap evolve " + (dir / "spec.json").string() + " --out " +
                          (dir / "out").string() + " --quiet " +
                          (extra.find("--threads") == std::string::npos ? "--threads 1 " : "") +
                          extra + " > " + (dir / "log").string() + " 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd << "\n" << read_file(dir / "log");
  CliRun run;
  std::ifstream csv(dir / "out" / "generations.csv");
  std::string line;
  std::getline(csv, line);  // header
  while (std::getline(csv, line)) {
    std::stringstream s(line);
    std::string cell;
    std::vector<double> row;
    std::getline(s, cell, ',');  // generation
    for (int k = 0; k < 4 && std::getline(s, cell, ','); ++k) row.push_back(std::stod(cell));
    run.rows.push_back(row);
  }
  const json genome = json::parse(read_file(dir / "out" / "best_genome.json"));
  run.best_genes = genome["genes"].get<std::vector<double>>();
  run.best_generation = genome["generation"];
  if (fs::exists(dir / "out" / "pareto_front.json"))
    run.last_front = json::parse(read_file(dir / "out" / "pareto_front.json"));
  if (fs::exists(dir / "out" / "archive.json"))
    run.archive = json::parse(read_file(dir / "out" / "archive.json"));
  if (fs::exists(dir / "out" / "validation.csv")) {
    std::ifstream v(dir / "out" / "validation.csv");
    std::getline(v, line);  // header
    while (std::getline(v, line)) {
      std::stringstream s(line);
      std::string cell;
      std::vector<double> row;
      while (std::getline(s, cell, ',')) row.push_back(std::stod(cell));
      run.validation_rows.push_back(row);
    }
    run.champion_genes = json::parse(read_file(dir / "out" / "champion_genome.json"))["genes"]
                             .get<std::vector<double>>();
  }
  return run;
}

inline void expect_same_history(int port, const std::string& id, const CliRun& cli) {
  const json gens = get(port, "/v1/jobs/" + id + "/generations?page_size=1000");
  ASSERT_EQ(gens["generations"].size(), cli.rows.size());
  for (size_t g = 0; g < cli.rows.size(); ++g) {
    const json& s = gens["generations"][g];
    EXPECT_EQ(s["best"].get<double>(), cli.rows[g][0]) << "generation " << g;
    EXPECT_EQ(s["mean"].get<double>(), cli.rows[g][1]) << "generation " << g;
    EXPECT_EQ(s["worst"].get<double>(), cli.rows[g][2]) << "generation " << g;
    EXPECT_EQ(s["std"].get<double>(), cli.rows[g][3]) << "generation " << g;
  }
  if (!cli.validation_rows.empty()) {
    // every validated generation's best candidate, score for score, and the same champion
    const json v = get(port, "/v1/jobs/" + id + "/validations");
    ASSERT_EQ(v["validations"].size(), cli.validation_rows.size()) << v.dump();
    for (size_t k = 0; k < cli.validation_rows.size(); ++k) {
      const json& s = v["validations"][k];
      const std::vector<double>& row = cli.validation_rows[k];
      EXPECT_EQ(s["generation"].get<double>(), row[0]);
      EXPECT_EQ(s["candidate"].get<double>(), row[1]) << "generation " << row[0];
      EXPECT_EQ(s["score"].get<double>(), row[2]) << "generation " << row[0];
      EXPECT_EQ(s["connected_fraction"].get<double>(), row[3]) << "generation " << row[0];
    }
    const json champion = get(port, "/v1/jobs/" + id + "/genomes/champion");
    EXPECT_EQ(champion["genes"].get<std::vector<double>>(), cli.champion_genes);
  }
  if (!cli.archive.is_null()) {
    // MAP-Elites: the archive the stored changes rebuild is the one evolve wrote, cell for cell
    const json a = get(port, "/v1/jobs/" + id + "/archive");
    EXPECT_EQ(a["generation"], cli.archive["generation"]);
    EXPECT_EQ(a["qd_score"], cli.archive["qd_score"]);
    ASSERT_EQ(a["cells"].size(), cli.archive["cells"].size()) << a.dump();
    for (size_t k = 0; k < a["cells"].size(); ++k) {
      json c = cli.archive["cells"][k];
      const std::vector<double> genes = c["genes"];
      c.erase("genes");
      EXPECT_EQ(a["cells"][k], c) << "cell " << k;
      if (k == 0) {  // its genome file, as the API gives it
        const json g = get(port, "/v1/jobs/" + id + "/archive/cells/" +
                                     std::to_string(c["index"].get<int>()) + "/genome");
        EXPECT_EQ(g["genes"].get<std::vector<double>>(), genes);
      }
    }
  }
  const json best = get(port, "/v1/jobs/" + id + "/genomes/best");
  EXPECT_EQ(best["generation"], cli.best_generation);
  EXPECT_EQ(best["genes"].get<std::vector<double>>(), cli.best_genes);
  if (!cli.last_front.is_null()) {
    // NSGA-II: the last generation's front, point for point
    const int last = cli.last_front["generation"];
    const json m = get(port, "/v1/jobs/" + id + "/metrics?generation=" + std::to_string(last));
    const json& front = m["pareto_front"];
    ASSERT_EQ(front.size(), cli.last_front["front"].size()) << m.dump();
    for (size_t k = 0; k < front.size(); ++k) {
      const json& c = cli.last_front["front"][k];
      EXPECT_EQ(front[k]["coverage"], c["coverage"]);
      EXPECT_EQ(front[k]["connected_fraction"], c["connected_fraction"]);
      EXPECT_EQ(front[k]["index"], c["genome"]["index"]);
    }
  }
}

}  // namespace swarm::testing::daemon

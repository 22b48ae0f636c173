// `swarmmap validate FILE [FILE...] [--as KIND]`: checks a job, arena, genome, suite, robot
// model, server config or replay request file as swarmmap and swarmmapd read it, listing every
// problem by its path.
#include <cstdio>
#include <iostream>
#include <string>

#include "app/args.h"
#include "cli/commands.h"
#include "config/arena_json.h"
#include "config/genome_json.h"
#include "config/job_json.h"
#include "config/replay_json.h"
#include "config/robot_model_json.h"
#include "config/server_json.h"
#include "config/suite_json.h"

namespace swarm::cli {
namespace {

template <class T>
int report(const std::string& file, const Result<T>& r, const std::string& summary) {
  if (!r.ok()) {
    std::cerr << file << ": " << r.problems.size() << " problem"
              << (r.problems.size() == 1 ? "" : "s");
    for (const auto& p : r.problems) std::cerr << "\n  " << to_string(p);
    std::cerr << "\n";
    return kExitUsage;
  }
  std::printf("%s: valid (%s)\n", file.c_str(), summary.c_str());
  return kExitOk;
}

int validate_one(const std::string& file, const std::string& kind) {
  if (kind == "job") {
    auto r = config::load_job(file);
    return report(file, r,
                  r.ok() ? std::string("job, ") + fitness_name(r.value.fitness.kind) + ", " +
                               std::to_string(r.value.sim.robots) + " robots, population " +
                               std::to_string(r.value.ga.population) + ", " +
                               std::to_string(r.value.generations) + " generations"
                         : "");
  }
  if (kind == "arena") {
    auto r = config::load_arena(file);
    return report(file, r,
                  r.ok() ? "arena, " + std::to_string(r.value.obstacles.size()) +
                               (r.value.obstacles.size() == 1 ? " obstacle" : " obstacles")
                         : "");
  }
  if (kind == "genome") {
    auto r = config::load_genome(file);
    return report(file, r,
                  r.ok() ? "genome, " + std::to_string(r.value.genes.size()) + " genes" : "");
  }
  if (kind == "suite") {
    auto r = config::load_suite(file);
    return report(file, r, r.ok() ? "suite" : "");
  }
  if (kind == "robot-model") {
    auto r = config::load_robot_model(file);
    return report(
        file, r,
        r.ok() ? "robot model" +
                     (r.value.ir_table
                          ? ", IR table of " + std::to_string(r.value.ir_table->size()) + " rows"
                          : std::string()) +
                     (r.value.rab ? ", R&B range line" : "")
               : "");
  }
  if (kind == "server-config") {
    auto r = config::load_server_config(file);
    return report(file, r, r.ok() ? "server config" : "");
  }
  if (kind == "replay-request") {
    auto r = config::load_replay_request(file);
    return report(file, r,
                  r.ok() ? "replay request, " + r.value.controller + ", " +
                               (r.value.suite ? std::string("a suite")
                                              : std::to_string(r.value.arenas.size()) + " x " +
                                                    std::to_string(r.value.seeds.size()) + " runs")
                         : "");
  }
  throw UsageError(
      "--as: expected job, arena, genome, suite, robot-model, server-config or replay-request, "
      "got '" +
      kind + "'");
}

}  // namespace

// Each file in turn: a line on stdout for each valid one, its problems on stderr for each other;
// exit 2 when any is not valid.
int validate_main(const std::vector<std::string>& argv) {
  const std::string usage =
      "usage: swarmmap validate FILE [FILE...] [--as "
      "job|arena|genome|suite|robot-model|server-config|replay-request]";
  size_t files = 0;
  while (files < argv.size() && argv[files].rfind("--", 0) != 0) ++files;
  if (files == 0) throw UsageError(usage);
  if (files > 100000) throw UsageError("validate: at most 100000 files at once");
  const Args args(std::vector<std::string>(argv.begin() + files, argv.end()), {"as"}, {});
  const std::string kind = args.str("as", "job");
  int worst = kExitOk;
  for (size_t k = 0; k < files; ++k)
    if (validate_one(argv[k], kind) != kExitOk) worst = kExitUsage;
  return worst;
}

}  // namespace swarm::cli

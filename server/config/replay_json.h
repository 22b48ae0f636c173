// Replay requests (POST /v1/replays): a controller (an evolved genome, or a baseline) run on
// several seeds in several arenas. Strict, every problem by path.
//
// What the client sends may point at a job ("job", "generation"); the server resolves that to
// the genome itself before storing the request, so that a stored request replays on its own
// (after a restart, too) and says exactly what ran.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "config/genome_json.h"
#include "config/json_reader.h"
#include "swarm/arena.h"
#include "swarm/benchmark.h"
#include "swarm/evaluation.h"

namespace swarm::config {

// "branch": each run branches at from_step from a copy of its whole state (as swarmmap replay
// --from-step does): each branch another run to the end, with `then`'s controllers from there
// on (a baseline; empty: the run's own, made anew) and, with "branches", its noise drawn anew.
struct ReplayBranch {
  int64_t from_step = 0;
  std::string then;
  int branches = 1;
  bool redraw_noise = false;  // "branches" given
};

constexpr int kMaxBranches = 100;  // per run (the server's max_replay_runs counts them all)
constexpr size_t kMaxReplayArenas = 100;
constexpr size_t kMaxReplaySeeds = 1000;

struct ReplayRequest {
  std::string controller = "genome";  // "genome", "braitenberg" or "random"
  std::optional<GenomeFile> genome;   // inline genome (controller "genome")
  std::string job_id;                 // or the genome of a job ...
  std::optional<int> generation;      // ... of this generation (else its best overall)
  std::optional<Experiment> base;     // the spec baselines run with (inline "spec")
  std::string preset = "report";      // else this preset's
  std::vector<ArenaSpec> arenas;      // required, at least one
  std::optional<int> robots, steps;   // default: the genome's / spec's
  std::vector<int64_t> seeds{1};
  // where the robots believe they are (default: the genome's / spec's own)
  std::optional<Localisation> localisation;
  // the connectivity layer every contender runs under (default: the genome's own; the baselines
  // then run bare, or under their spec's)
  std::optional<ConnectivityMode> connectivity;
  bool trajectories = true;  // include robot poses per step in the result
  // a held-out benchmark instead: the suite fixes arenas, seeds, robots and steps; the
  // controller runs against `baselines`, paired by (arena, seed), with the paired tests
  std::optional<BenchmarkSuite> suite;
  std::vector<std::string> baselines{"braitenberg", "random", "cohesive"};
  std::optional<ReplayBranch> branch;
};

// Reads a request (from the network: arenas by built-in name or inline, never files).
Result<ReplayRequest> replay_request_from_json(const nlohmann::json& j);
// Reads a request from a file as the server reads its body (swarmmap validate --as
// replay-request): a job it names is only checked for its form (the server resolves it).
Result<ReplayRequest> load_replay_request(const std::string& path);

// The request's JSON Schema (replay_table.cc): served at /v1/schemas/replay-request.json, held
// in docs/schemas/ and referred to by the OpenAPI document.
Schema replay_request_schema();
// The docs' field table of a replay request (docs/rest-api.md).
std::string replay_request_fields_markdown();

// Problems of the experiments a request with a genome or a base spec runs (robots, steps).
Problems validate_replay(const ReplayRequest& r);

// The controller's experiment before the arena: the genome's job or the base spec, with the
// request's localisation.
Experiment replay_base(const ReplayRequest& r);
// The experiment a request runs (its sensors, swarm, mapping, fitness), with robots and steps
// applied, for arena `a`; and the resolved document stored for the request.
Experiment replay_experiment(const ReplayRequest& r, const ArenaSpec& a);
nlohmann::json replay_request_to_json(const ReplayRequest& r);

}  // namespace swarm::config

// The replay request's JSON Schema (docs/schemas/replay-request.json, /v1/schemas/
// replay-request.json, the OpenAPI document's ReplayRequest): from the names and limits the
// reader (replay_json.cc) uses, so that the two cannot drift.
#include <cstdint>
#include <limits>

#include "config/arena_json.h"
#include "config/field.h"
#include "config/genome_json.h"
#include "config/job_json.h"
#include "config/replay_json.h"
#include "config/suite_json.h"
#include "swarm/controller.h"
#include "swarm/localisation.h"

namespace swarm::config {

namespace {

std::vector<std::string> baseline_names() {
  return {std::begin(kBaselineNames), std::end(kBaselineNames)};
}

Schema integer_in(double lo, double hi, const char* doc) {
  Schema s = value_schema(FieldType::kInteger, closed(lo, hi), {}, 0);
  s["description"] = doc;
  return s;
}

Schema one_of_names(std::vector<std::string> names, const char* doc) {
  return {{"enum", std::move(names)}, {"description", doc}};
}

Schema required(const char* key) {
  return {{"required", {key}}};
}

}  // namespace

Schema replay_request_schema() {
  std::vector<std::string> controllers{"genome"};
  for (const std::string& b : baseline_names()) controllers.push_back(b);
  Schema p;  // (in the reader's order)
  p["controller"] = one_of_names(
      controllers,
      "What runs: an evolved genome (\"genome\" or \"job\") or a baseline. Default: genome.");
  p["genome"] = {
      {"oneOf", {{{"enum", builtin_genome_names()}}, {{"$ref", "genome.json"}}}},
      {"description", "A shipped genome by name, or a genome document (controller genome)."}};
  p["job"] = {{"type", "string"},
              {"minLength", 1},
              {"maxLength", 64},
              {"description",
               "A job's id: its best genome (its champion), or that of `generation`; for a "
               "baseline, the job's spec. The server resolves it before storing the request."}};
  p["generation"] = integer_in(0, kMaxGenerations, "A generation of `job` (needs job).");
  p["spec"] = {{"$ref", "job.json"},
               {"description", "The spec a baseline runs with (else preset's; baselines only)."}};
  p["preset"] = one_of_names(embedded_names(builtin_job_files()),
                             "The job preset a baseline runs with when no spec or job is given. "
                             "Default: report.");
  p["arenas"] = {
      {"type", "array"},
      {"minItems", 1},
      {"maxItems", kMaxReplayArenas},
      {"items", {{"oneOf", {{{"enum", builtin_arena_names()}}, {{"$ref", "arena.json"}}}}}},
      {"description",
       "Built-in arena names or inline arena documents (never files); required unless "
       "a suite is given."}};
  p["robots"] = integer_in(1, kMaxRobots, "Swarm size. Default: the genome's or spec's.");
  p["steps"] = integer_in(1, kMaxSteps, "Control steps per run. Default: the genome's or spec's.");
  p["seeds"] = {
      {"type", "array"},
      {"minItems", 1},
      {"maxItems", kMaxReplaySeeds},
      {"items",
       {{"type", "integer"}, {"minimum", 0}, {"maximum", std::numeric_limits<int64_t>::max()}}},
      {"description", "One run per arena and seed. Default: [1]."}};
  p["trajectories"] = {{"type", "boolean"},
                       {"description",
                        "Keep every robot's pose per step in the result. Default: true (false with "
                        "a suite, which keeps none)."}};
  p["suite"] = {
      {"oneOf", {{{"enum", builtin_suite_names()}}, {{"$ref", "suite.json"}}}},
      {"description",
       "A held-out benchmark instead of arenas: a built-in suite by name or a suite document; it "
       "fixes arenas, seeds, robots and steps, and the controller runs against `baselines`, "
       "paired by (arena, seed)."}};
  p["baselines"] = {{"type", "array"},
                    {"maxItems", 3},
                    {"items", {{"enum", baseline_names()}}},
                    {"description",
                     "The baselines a suite runs against (with suite only). Default: braitenberg, "
                     "random, cohesive."}};
  p["localisation"] =
      one_of_names(enum_names<Localisation>(localisation_name),
                   "Run the controller under this localisation (default: its job's own).");
  p["connectivity"] =
      one_of_names(enum_names<ConnectivityMode>(connectivity_mode_name),
                   "Run every contender under this connectivity layer (default: the genome as it "
                   "was evolved, the baselines bare or under their spec's layer).");
  Schema branch = {
      {"from_step", integer_in(1, kMaxSteps - 1, "the step to branch at, below the run's steps")},
      {"then", {{"enum", baseline_names()}}},
      {"branches", integer_in(1, kMaxBranches, "that many branches")}};
  p["branch"] = {
      {"type", "object"},
      {"additionalProperties", false},
      {"required", {"from_step"}},
      {"anyOf", {required("then"), required("branches")}},
      {"description",
       "Branch every run at from_step from a copy of its whole state (swarmmap replay "
       "--from-step): each branch is another run to the end, appended to result.runs after its "
       "run with a \"branch\" object (of_run, from_step, index, controller, noise), its "
       "trajectory the run's up to the step and then its own. then: every robot's controller "
       "from the step on (a baseline; without it the run's own, made anew), the run's noise "
       "going on (a paired comparison); branches: that many branches, each drawing its noise "
       "anew from (seed, step, branch). One of the two is required; not with a suite; arenas x "
       "seeds x (1 + branches) runs count against max_replay_runs. The matrix and the mean are "
       "of the runs without their branches."},
      {"properties", branch}};
  Schema out = {
      {"$schema", "https://json-schema.org/draft/2020-12/schema"},
      {"$id", "replay-request.json"},
      {"title", "swarmmap replay request"},
      {"description",
       "A controller (a genome, a job's genome or a baseline) run on arenas x seeds, or on a "
       "suite (POST /v1/replays)."},
      {"type", "object"},
      {"properties", p},
      {"additionalProperties", false}};
  // the cross-field rules a schema can state (the reader's messages say the same)
  out["dependentRequired"] = {{"generation", {"job"}}, {"baselines", {"suite"}}};
  Schema fixed = Schema::array();
  for (const char* key : {"arenas", "seeds", "robots", "steps", "trajectories", "branch"})
    fixed.push_back(required(key));
  out["dependentSchemas"] = {{"suite", {{"not", {{"anyOf", fixed}}}}}};
  out["anyOf"] = {required("arenas"), required("suite")};
  // a genome (by document or job) for controller genome, the default; a spec for a baseline
  out["if"] = {{"properties", {{"controller", {{"const", "genome"}}}}}};
  out["then"] = {{"oneOf", {required("genome"), required("job")}}, {"not", required("spec")}};
  out["else"] = {{"not", required("genome")}};
  return out;
}

}  // namespace swarm::config

// The replay request's fields in a table (field.h): the reader, the writer of the stored request,
// the JSON Schema (docs/schemas/replay-request.json, /v1/schemas/replay-request.json, the
// OpenAPI document's ReplayRequest) and the docs' field table (docs/rest-api.md) come from it.
// The fields that are more than a value and the rules between fields are replay_fields.h's;
// the schema states the same rules.
#include <cstdint>
#include <limits>

#include "config/arena_json.h"
#include "config/connectivity_json.h"
#include "config/field_table.h"
#include "config/genome_json.h"
#include "config/job_json.h"
#include "config/localisation_json.h"
#include "config/replay_fields.h"
#include "config/replay_json.h"
#include "config/suite_json.h"
#include "swarm/controller.h"
#include "swarm/localisation.h"

namespace swarm::config {

namespace {

using R = ReplayRequest;

std::vector<std::string> baseline_names() {
  return {std::begin(kBaselineNames), std::end(kBaselineNames)};
}

std::vector<std::string> controller_names() {
  std::vector<std::string> out{"genome"};
  for (const std::string& b : baseline_names()) out.push_back(b);
  return out;
}

Schema required(const char* key) {
  return {{"required", {key}}};
}

// A key the suite fixes: refused beside one (whether or not the suite read), and read as ever.
Field<R> fixed_by_suite(Field<R> f) {
  f.read = [key = f.key, read = std::move(f.read)](Reader& r, R& q) {
    if (r.has("suite")) r.problem(key, "the suite fixes it: give either \"suite\" or this");
    read(r, q);
  };
  return f;
}

// An integer in `b` the reader checks itself (the replay has no engine check of its own).
Field<R> integer(const char* key, Bounds b, std::function<void(R&, int64_t)> set,
                 std::function<json(const R&)> write, const char* doc) {
  Field<R> f;
  f.key = key;
  f.type = FieldType::kInteger;
  f.bounds = b;
  f.doc = doc;
  f.read = [key, b, set](Reader& r, R& q) {
    int64_t v = 0;
    r.integer_in(key, v, static_cast<int64_t>(b.min), static_cast<int64_t>(b.max));
    set(q, v);
  };
  f.write = std::move(write);
  return f;
}

// One of `names`, read by the field's own reader (its own message).
Field<R> named(const char* key, std::vector<std::string> names,
               std::function<void(Reader&, R&)> read, std::function<json(const R&)> write,
               const char* doc) {
  Field<R> f;
  f.key = key;
  f.type = FieldType::kEnum;
  f.names = std::move(names);
  f.doc = doc;
  f.read = std::move(read);
  f.write = std::move(write);
  return f;
}

std::shared_ptr<const Table<R>> branch_table() {
  auto t = std::make_shared<Table<R>>();
  t->doc =
      "Branch every run at from_step from a copy of its whole state (swarmmap replay "
      "--from-step): each branch is another run to the end, appended to result.runs after its "
      "run with a \"branch\" object (of_run, from_step, index, controller, noise), its "
      "trajectory the run's up to the step and then its own. One of then and branches is "
      "required; arenas x seeds x (1 + branches) runs count against max_replay_runs. The matrix "
      "and the mean are of the runs without their branches.";
  t->before_read = [](R& q) { q.branch.emplace(); };
  t->check = [](Reader& b, const R&) {
    if (!b.has("then") && !b.has("branches"))
      b.problem("",
                "give \"then\" (a baseline) or \"branches\" (else the branch is the run itself)");
  };
  auto& f = t->fields;
  f.push_back(integer(
                  "from_step", closed(1, kMaxSteps - 1),
                  [](R& q, int64_t v) { q.branch->from_step = v; },
                  [](const R& q) { return q.branch ? json(q.branch->from_step) : json(); },
                  "The step to branch at, below the run's steps.")
                  .is_required());
  f.push_back(named(
      "then", baseline_names(),
      [](Reader& b, R& q) {
        b.string("then", q.branch->then, false, 32);
        if (b.at("then").is_string() && !is_baseline(q.branch->then))
          b.problem("then", "must be " + baseline_names_text());
      },
      [](const R& q) {
        return q.branch && !q.branch->then.empty() ? json(q.branch->then) : json();
      },
      "Every robot's controller from the step on (a baseline; without it the run's own, made "
      "anew), the run's noise going on: a paired comparison."));
  f.push_back(integer(
      "branches", closed(1, kMaxBranches),
      [](R& q, int64_t v) {
        q.branch->branches = static_cast<int>(v);
        q.branch->redraw_noise = true;
      },
      [](const R& q) {
        return q.branch && q.branch->redraw_noise ? json(q.branch->branches) : json();
      },
      "That many branches, each drawing its noise anew from (seed, step, branch)."));
  return t;
}

Table<R> make_replay_table() {
  Table<R> t;
  t.doc =
      "A controller (a genome, a job's genome or a baseline) run on arenas x seeds, or on a "
      "suite (POST /v1/replays).";
  t.after_read = [](R& q) {
    if (!q.suite) return;
    for (int k = 0; k < q.suite->arenas.size(); ++k) q.arenas.push_back(q.suite->arenas.at(k));
    q.seeds.assign(q.suite->seeds.begin(), q.suite->seeds.end());
    q.trajectories = false;
  };
  t.check = replay_fields::check;
  const auto never = [](const R&) { return false; };  // (resolved before the request is stored)
  auto& f = t.fields;
  f.push_back(named(
      "controller", controller_names(),
      [](Reader& r, R& q) {
        r.string("controller", q.controller, false, 32);
        if (!is_baseline(q.controller) && q.controller != "genome")
          r.problem("controller", "must be genome, " + baseline_names_text());
      },
      [](const R& q) { return json(q.controller); },
      "What runs: an evolved genome (\"genome\" or \"job\") or a baseline."));
  f.push_back(custom<R>(
      "genome", "name or genome", {},
      {{"oneOf", {{{"enum", builtin_genome_names()}}, {{"$ref", "genome.json"}}}}},
      replay_fields::read_genome,
      [](const R& q) { return q.genome ? genome_to_json(*q.genome) : json(); },
      "A shipped genome by name, or a genome document (controller genome)."));
  f.push_back(
      custom<R>(
          "job", "string", {}, {{"type", "string"}, {"minLength", 1}, {"maxLength", 64}},
          [](Reader& r, R& q) {
            r.string("job", q.job_id, false, 64);
            if (r.at("job").is_string() && r.at("job").get_ref<const std::string&>().empty())
              r.problem("job", "must be a job's id, not empty");
          },
          [](const R& q) { return q.job_id.empty() ? json() : json(q.job_id); },
          "A job's id: its best genome (its champion), or that of `generation`; for a baseline, "
          "the job's spec. The server resolves it before storing the request.")
          .written_when(never));
  f.push_back(integer(
                  "generation", closed(0, kMaxGenerations),
                  [](R& q, int64_t v) { q.generation = static_cast<int>(v); },
                  [](const R& q) { return q.generation ? json(*q.generation) : json(); },
                  "A generation of `job` (needs job).")
                  .written_when(never));
  f.push_back(custom<R>(
      "spec", "job", {}, {{"$ref", "job.json"}},
      [](Reader& r, R& q) {
        auto e = job_from_json(r.at("spec"), false);
        prefix_paths(e.problems, "spec");
        r.problems().insert(r.problems().end(), e.problems.begin(), e.problems.end());
        if (e.ok()) q.base = std::move(e.value);
      },
      [](const R& q) { return q.base ? job_to_json(*q.base) : json(); },
      "The spec a baseline runs with (else the preset's; baselines only). Stored: the spec it ran "
      "with."));
  f.push_back(named(
                  "preset", embedded_names(builtin_job_files()),
                  [](Reader& r, R& q) { r.string("preset", q.preset, false, 64); },
                  [](const R& q) { return json(q.preset); },
                  "The job preset a baseline runs with when no spec or job is given.")
                  .written_when(never));
  f.push_back(fixed_by_suite(custom<R>(
      "arenas", "list of names or arenas", {},
      {{"type", "array"},
       {"minItems", 1},
       {"maxItems", kMaxReplayArenas},
       {"items", {{"oneOf", {{{"enum", builtin_arena_names()}}, {{"$ref", "arena.json"}}}}}}},
      replay_fields::read_arenas,
      [](const R& q) {
        json out = json::array();
        for (const ArenaSpec& a : q.arenas) out.push_back(arena_to_json(a));
        return q.suite || out.empty() ? json() : out;
      },
      "Built-in arena names or inline arena documents (never files); required unless a suite is "
      "given.")));
  f.push_back(fixed_by_suite(integer(
      "robots", closed(1, kMaxRobots), [](R& q, int64_t v) { q.robots = static_cast<int>(v); },
      [](const R& q) { return q.robots ? json(*q.robots) : json(); },
      "Swarm size. Default: the genome's or spec's.")));
  f.push_back(fixed_by_suite(integer(
      "steps", closed(1, kMaxSteps), [](R& q, int64_t v) { q.steps = static_cast<int>(v); },
      [](const R& q) { return q.steps ? json(*q.steps) : json(); },
      "Control steps per run. Default: the genome's or spec's.")));
  f.push_back(fixed_by_suite(custom<R>(
      "seeds", "list of integers", {},
      {{"type", "array"},
       {"minItems", 1},
       {"maxItems", kMaxReplaySeeds},
       {"items",
        {{"type", "integer"}, {"minimum", 0}, {"maximum", std::numeric_limits<int64_t>::max()}}}},
      replay_fields::read_seeds, [](const R& q) { return q.suite ? json() : json(q.seeds); },
      "One run per arena and seed.")));
  f.push_back(custom<R>(
      "trajectories", "boolean", {}, {{"type", "boolean"}},
      [](Reader& r, R& q) {
        if (r.has("suite")) r.problem("trajectories", "not kept for a suite");
        r.boolean("trajectories", q.trajectories);
      },
      [](const R& q) { return q.suite ? json() : json(q.trajectories); },
      "Keep every robot's pose per step in the result (a suite keeps none)."));
  f.push_back(custom<R>(
                  "suite", "name or suite", {},
                  {{"oneOf", {{{"enum", builtin_suite_names()}}, {{"$ref", "suite.json"}}}}},
                  replay_fields::read_suite,
                  [](const R& q) { return q.suite ? suite_to_json(*q.suite) : json(); },
                  "A held-out benchmark instead of arenas: a built-in suite by name or a suite "
                  "document; it fixes arenas, seeds, robots and steps, and the controller runs "
                  "against `baselines`, paired by (arena, seed).")
                  .read_in_turn(-1));  // (what the others may be beside)
  f.push_back(custom<R>(
      "baselines", "list of names", {},
      {{"type", "array"}, {"maxItems", 3}, {"items", {{"enum", baseline_names()}}}},
      replay_fields::read_baselines,
      [](const R& q) { return q.suite ? json(q.baselines) : json(); },
      "The baselines a suite runs against (with suite only). Default: braitenberg, random, "
      "cohesive."));
  f.push_back(named(
      "localisation", enum_names<Localisation>(localisation_name),
      [](Reader& r, R& q) {
        Localisation mode = Localisation::kGroundTruth;
        if (read_localisation_mode(r.at("localisation"), "localisation", mode, r.problems()))
          q.localisation = mode;
      },
      [](const R& q) { return q.localisation ? json(localisation_name(*q.localisation)) : json(); },
      "Run the controller under this localisation (default: its job's own)."));
  const std::vector<std::string> layers = enum_names<ConnectivityMode>(connectivity_mode_name);
  f.push_back(named(
      "connectivity", layers,
      [layers](Reader& r, R& q) {  // (the layer's mode only: its numbers stay the genome's)
        std::string given;
        const size_t before = r.problems().size();
        r.string("connectivity", given, false, 32);
        ConnectivityMode m = ConnectivityMode::kNone;
        if (r.problems().size() != before) return;
        if (parse_connectivity_mode(given, m))
          q.connectivity = m;
        else
          r.problem("connectivity", enum_problem(layers, given));
      },
      [](const R& q) {
        return q.connectivity ? json(connectivity_mode_name(*q.connectivity)) : json();
      },
      "Run every contender under this connectivity layer (default: the genome as it was "
      "evolved, the baselines bare or under their spec's layer)."));
  f.push_back(section<R>("branch", branch_table())
                  .only_when([](const R& q) { return !q.suite; }, "a suite replay does not branch")
                  .written_when([](const R& q) { return q.branch.has_value(); }));
  return t;
}

const Table<R>& replay_table() {
  static const Table<R> table = make_replay_table();
  return table;
}

}  // namespace

Result<ReplayRequest> replay_request_from_json(const json& j) {
  Result<ReplayRequest> res;
  ReplayRequest& q = res.value;
  Reader r(j, "", res.problems);
  if (!read_table(r, replay_table(), q)) return res;
  if (res.problems.empty() && is_baseline(q.controller) && !q.base && q.job_id.empty()) {
    auto preset = load_builtin_job(q.preset);  // a name, never a path
    if (preset.ok())
      q.base = preset.value;
    else
      r.problem("preset", to_string(preset.problems.front()));
  }
  // robots and steps must suit every arena (a job's genome is checked once resolved)
  if (res.problems.empty() && (q.genome || q.base)) {
    Problems more = validate_replay(q);
    res.problems.insert(res.problems.end(), more.begin(), more.end());
  }
  return res;
}

json replay_request_to_json(const ReplayRequest& r) {
  return write_table(replay_table(), r, ReplayRequest{});
}

Schema replay_request_schema() {
  Schema out = document_schema("replay-request.json", "swarmmap replay request", replay_table(),
                               ReplayRequest{});
  out["properties"]["branch"]["anyOf"] = {required("then"), required("branches")};
  // the cross-field rules a schema can state (replay_fields::check and the fields say the same)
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

std::string replay_request_fields_markdown() {
  return fields_markdown(replay_table(), ReplayRequest{});
}

}  // namespace swarm::config

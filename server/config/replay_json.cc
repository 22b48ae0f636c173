// Replay requests: the fields that are more than a value and the rules between fields (read by
// the request's table, replay_table.cc), and the experiments a request runs.
#include "config/replay_json.h"

#include "config/arena_json.h"
#include "config/connectivity_json.h"
#include "config/job_json.h"
#include "config/json_reader.h"
#include "config/replay_fields.h"
#include "config/suite_json.h"
#include "swarm/controller.h"

namespace swarm::config {

namespace replay_fields {

void read_suite(Reader& r, ReplayRequest& q) {
  // a built-in suite by name, or an inline suite document (arenas by name or inline)
  const json& s = r.at("suite");
  if (s.is_string() && names_a_file(s.get<std::string>()))
    return r.problem("suite", "must be a built-in suite name or an inline suite, not a file path");
  auto suite = s.is_string() ? load_builtin_suite(s.get<std::string>()) : suite_from_json(s, false);
  if (!suite.ok())
    for (Problem p : suite.problems)
      r.problems().push_back({p.path.empty() ? "suite" : "suite." + p.path, p.message});
  else
    q.suite = suite.value;
}

void read_baselines(Reader& r, ReplayRequest& q) {
  if (!r.has("suite")) return r.problem("baselines", "only with \"suite\"");
  const json& b = r.at("baselines");
  if (!b.is_array() || b.size() > 3)
    return r.problem("baselines", "must be an array of at most 3 of " + baseline_names_text(", "));
  q.baselines.clear();
  for (size_t i = 0; i < b.size(); ++i)
    if (!b[i].is_string() || !is_baseline(b[i].get<std::string>()))
      r.problems().push_back({index("baselines", i), "must be " + baseline_names_text()});
    else
      q.baselines.push_back(b[i].get<std::string>());
}

void read_genome(Reader& r, ReplayRequest& q) {
  if (r.at("genome").is_string()) {  // a shipped genome by name
    auto g = load_builtin_genome(r.at("genome").get<std::string>());
    if (g.ok())
      q.genome = std::move(g.value);
    else
      r.problem("genome", to_string(g.problems.front()));
    return;
  }
  auto g = genome_from_json(r.at("genome"), false);
  prefix_paths(g.problems, "genome");
  r.problems().insert(r.problems().end(), g.problems.begin(), g.problems.end());
  if (g.ok()) q.genome = std::move(g.value);
}

void read_arenas(Reader& r, ReplayRequest& q) {
  if (q.suite) return;
  const json& arr = r.at("arenas");
  if (!arr.is_array() || arr.empty() || arr.size() > kMaxReplayArenas)
    return r.problem("arenas",
                     "must be an array of 1 to " + std::to_string(kMaxReplayArenas) + " arenas");
  for (size_t i = 0; i < arr.size(); ++i) {
    const std::string path = index("arenas", i);
    if (!arr[i].is_string()) {
      auto a = arena_from_json(arr[i], path);
      r.problems().insert(r.problems().end(), a.problems.begin(), a.problems.end());
      if (a.ok()) q.arenas.push_back(a.value);
      continue;
    }
    const std::string name = arr[i].get<std::string>();
    if (names_a_file(name)) {
      r.problems().push_back({path, "must be a built-in arena name or an inline arena object"});
      continue;
    }
    auto a = load_builtin_arena(name);
    if (a.ok())
      q.arenas.push_back(a.value);
    else
      for (auto& p : a.problems) r.problems().push_back({path, to_string(p)});
  }
}

void read_seeds(Reader& r, ReplayRequest& q) {
  const json& s = r.at("seeds");
  if (!s.is_array() || s.empty() || s.size() > kMaxReplaySeeds)
    return r.problem("seeds",
                     "must be an array of 1 to " + std::to_string(kMaxReplaySeeds) + " integers");
  q.seeds.clear();
  for (size_t i = 0; i < s.size(); ++i) {
    const json& v = s[i];
    if (!v.is_number_integer() || (!v.is_number_unsigned() && v.get<int64_t>() < 0) ||
        (v.is_number_unsigned() && v.get<uint64_t>() > static_cast<uint64_t>(INT64_MAX)))
      r.problems().push_back({index("seeds", i), "must be an integer in [0, 2^63)"});
    else
      q.seeds.push_back(v.get<int64_t>());
  }
}

void check(Reader& r, const ReplayRequest& q) {
  if (!r.has("arenas") && !r.has("suite"))
    r.problem("arenas", "is required (built-in arena names or inline arena objects), or a suite");
  if (r.has("generation") && q.job_id.empty()) r.problem("generation", "needs \"job\"");
  if (q.controller == "genome") {
    if (r.has("genome") == !q.job_id.empty())
      r.problem("genome", "give exactly one of \"genome\" (a genome document) or \"job\"");
    if (r.has("spec")) r.problem("spec", "only for baseline controllers");
  } else if (r.has("genome")) {
    r.problem("genome", "only for controller \"genome\"");
  }
}

}  // namespace replay_fields

Result<ReplayRequest> load_replay_request(const std::string& path) {
  Result<ReplayRequest> res;
  std::string text;
  if (!read_text_file(path, "replay request", text, res.problems)) return res;
  return parse_with<ReplayRequest>(text, replay_request_from_json);
}

Problems validate_replay(const ReplayRequest& q) {
  Problems pr;
  for (size_t i = 0; i < q.arenas.size(); ++i)
    for (Problem p : validate(replay_experiment(q, q.arenas[i]))) {
      // the request's own fields (arenas, robots, steps); the rest is the controller's job
      p.path = job_path(p.path);
      if (p.path.rfind("arena", 0) == 0)
        p.path = index("arenas", i) + p.path.substr(5);
      else if (p.path == "evaluation.steps")
        p.path = "steps";
      else if (p.path == "swarm.robots")
        p.path = "robots";
      else if (p.path.rfind("localisation", 0) == 0 && q.localisation)
        p.path = "localisation";
      pr.push_back(p);
    }
  // a branch starts before the run's last step (the steps are the genome's or spec's unless given)
  if (q.branch && !q.arenas.empty()) {
    const int steps = replay_experiment(q, q.arenas.front()).steps;
    if (q.branch->from_step >= steps)
      pr.push_back({"branch.from_step", "must be below the run's steps (" + std::to_string(steps) +
                                            "), got " + std::to_string(q.branch->from_step)});
  }
  return pr;
}

Experiment replay_base(const ReplayRequest& r) {
  Experiment e = r.genome ? r.genome->job : r.base.value_or(Experiment{});
  if (r.localisation) e.sim.localisation.mode = *r.localisation;
  if (r.connectivity) {  // (the mode; the layer's numbers stay the genome's)
    ConnectivityParams layer = e.connectivity;
    layer.mode = *r.connectivity;
    set_connectivity(e, layer);
  }
  return e;
}

Experiment replay_experiment(const ReplayRequest& r, const ArenaSpec& a) {
  Experiment e = replay_base(r);
  if (r.suite) return suite_experiment(e, *r.suite, a);
  e.sim.arena = a;
  e.training = {};  // a replay runs in the arenas it names, not in those the genome trained on
  // ...with one swarm size (the job's largest unless given) and nominal sensors and motors
  e.robot_counts.clear();
  e.randomisation.enabled = false;
  if (r.robots) e.sim.robots = *r.robots;
  if (r.steps) e.steps = *r.steps;
  return e;
}

}  // namespace swarm::config

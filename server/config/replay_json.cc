#include "config/replay_json.h"

#include "config/arena_json.h"
#include "config/connectivity_json.h"
#include "config/field.h"
#include "config/job_json.h"
#include "config/json_reader.h"
#include "config/localisation_json.h"
#include "config/suite_json.h"

namespace swarm::config {

Result<ReplayRequest> replay_request_from_json(const json& j) {
  Result<ReplayRequest> res;
  ReplayRequest& q = res.value;
  Problems& pr = res.problems;
  Reader r(j, "", pr);
  if (!r.expect_object({"controller", "genome", "job", "generation", "spec", "preset", "arenas",
                        "robots", "steps", "seeds", "trajectories", "suite", "baselines",
                        "localisation", "connectivity", "branch"}))
    return res;
  if (r.has("suite")) {
    // a built-in suite by name, or an inline suite document (arenas by name or inline)
    const json& s = r.at("suite");
    auto suite =
        s.is_string() ? load_builtin_suite(s.get<std::string>()) : suite_from_json(s, false);
    if (s.is_string() && names_a_file(s.get<std::string>()))
      r.problem("suite", "must be a built-in suite name or an inline suite, not a file path");
    else if (!suite.ok())
      for (Problem p : suite.problems)
        pr.push_back({p.path.empty() ? "suite" : "suite." + p.path, p.message});
    else
      q.suite = suite.value;
    for (const char* key : {"arenas", "seeds", "robots", "steps"})
      if (r.has(key)) r.problem(key, "the suite fixes it: give either \"suite\" or this");
    q.trajectories = false;
    if (r.has("trajectories")) r.problem("trajectories", "not kept for a suite");
    if (r.has("baselines")) {
      const json& b = r.at("baselines");
      if (!b.is_array() || b.size() > 3) {
        r.problem("baselines", "must be an array of at most 3 of " + baseline_names_text(", "));
      } else {
        q.baselines.clear();
        for (size_t i = 0; i < b.size(); ++i)
          if (!b[i].is_string() || !is_baseline(b[i].get<std::string>()))
            pr.push_back({index("baselines", i), "must be " + baseline_names_text()});
          else
            q.baselines.push_back(b[i].get<std::string>());
      }
    }
  } else if (r.has("baselines")) {
    r.problem("baselines", "only with \"suite\"");
  }
  r.string("controller", q.controller, false, 32);
  const bool baseline = is_baseline(q.controller);
  if (!baseline && q.controller != "genome")
    r.problem("controller", "must be genome, " + baseline_names_text());
  if (r.has("genome") && r.at("genome").is_string()) {
    // a shipped genome by name
    auto g = load_builtin_genome(r.at("genome").get<std::string>());
    if (g.ok())
      q.genome = std::move(g.value);
    else
      r.problem("genome", to_string(g.problems.front()));
  } else if (r.has("genome")) {
    auto g = genome_from_json(r.at("genome"), false);
    prefix_paths(g.problems, "genome");
    pr.insert(pr.end(), g.problems.begin(), g.problems.end());
    if (g.ok()) q.genome = std::move(g.value);
  }
  r.string("job", q.job_id, false, 64);
  if (r.has("generation")) {
    int64_t g = 0;
    r.integer_in("generation", g, 0, kMaxGenerations);
    q.generation = static_cast<int>(g);
    if (q.job_id.empty()) r.problem("generation", "needs \"job\"");
  }
  if (r.has("spec")) {
    auto e = job_from_json(r.at("spec"), false);
    prefix_paths(e.problems, "spec");
    pr.insert(pr.end(), e.problems.begin(), e.problems.end());
    if (e.ok()) q.base = std::move(e.value);
  }
  r.string("preset", q.preset, false, 64);
  if (q.controller == "genome") {
    if (r.has("genome") == !q.job_id.empty())
      r.problem("genome", "give exactly one of \"genome\" (a genome document) or \"job\"");
    if (r.has("spec")) r.problem("spec", "only for baseline controllers");
  } else if (r.has("genome")) {
    r.problem("genome", "only for controller \"genome\"");
  }
  if (q.suite) {
    for (int k = 0; k < q.suite->arenas.size(); ++k) q.arenas.push_back(q.suite->arenas.at(k));
    q.seeds.clear();
    for (uint64_t seed : q.suite->seeds) q.seeds.push_back(static_cast<int64_t>(seed));
  } else if (!r.has("arenas")) {
    // (a suite that did not read is its own problem: "arenas is required" would mislead)
    if (!r.has("suite"))
      r.problem("arenas", "is required (built-in arena names or inline arena objects), or a suite");
  } else if (!r.at("arenas").is_array() || r.at("arenas").empty() ||
             r.at("arenas").size() > kMaxReplayArenas) {
    r.problem("arenas", "must be an array of 1 to " + std::to_string(kMaxReplayArenas) + " arenas");
  } else {
    const json& arr = r.at("arenas");
    for (size_t i = 0; i < arr.size(); ++i) {
      const std::string path = index("arenas", i);
      if (arr[i].is_string()) {
        const std::string name = arr[i].get<std::string>();
        if (names_a_file(name)) {
          pr.push_back({path, "must be a built-in arena name or an inline arena object"});
          continue;
        }
        auto a = load_builtin_arena(name);
        if (a.ok())
          q.arenas.push_back(a.value);
        else
          for (auto& p : a.problems) pr.push_back({path, to_string(p)});
      } else {
        auto a = arena_from_json(arr[i], path);
        pr.insert(pr.end(), a.problems.begin(), a.problems.end());
        if (a.ok()) q.arenas.push_back(a.value);
      }
    }
  }
  if (r.has("robots")) {
    int64_t v = 0;
    r.integer_in("robots", v, 1, kMaxRobots);
    q.robots = static_cast<int>(v);
  }
  if (r.has("steps")) {
    int64_t v = 0;
    r.integer_in("steps", v, 1, kMaxSteps);
    q.steps = static_cast<int>(v);
  }
  if (r.has("seeds")) {
    const json& s = r.at("seeds");
    if (!s.is_array() || s.empty() || s.size() > kMaxReplaySeeds) {
      r.problem("seeds",
                "must be an array of 1 to " + std::to_string(kMaxReplaySeeds) + " integers");
    } else {
      q.seeds.clear();
      for (size_t i = 0; i < s.size(); ++i) {
        if (!s[i].is_number_integer() || (!s[i].is_number_unsigned() && s[i].get<int64_t>() < 0))
          pr.push_back({index("seeds", i), "must be an integer in [0, 2^63)"});
        else if (s[i].is_number_unsigned() &&
                 s[i].get<uint64_t>() > static_cast<uint64_t>(INT64_MAX))
          pr.push_back({index("seeds", i), "must be an integer in [0, 2^63)"});
        else
          q.seeds.push_back(s[i].get<int64_t>());
      }
    }
  }
  r.boolean("trajectories", q.trajectories);
  if (r.has("localisation")) {
    Localisation mode = Localisation::kGroundTruth;
    if (read_localisation_mode(r.at("localisation"), "localisation", mode, pr))
      q.localisation = mode;
  }
  if (r.has("connectivity")) {  // (the layer's mode only: its numbers stay the genome's)
    std::string given;
    const size_t before = pr.size();
    r.string("connectivity", given, false, 32);
    ConnectivityMode m = ConnectivityMode::kNone;
    if (pr.size() == before && parse_connectivity_mode(given, m))
      q.connectivity = m;
    else if (pr.size() == before)
      r.problem("connectivity", enum_problem(connectivity_table().fields.front().names, given));
  }
  if (r.has("branch")) {
    if (q.suite) {
      r.problem("branch", "a suite replay does not branch");
    } else {
      Reader b(r.at("branch"), "branch", pr);
      if (b.expect_object({"from_step", "then", "branches"})) {
        ReplayBranch branch;
        b.integer_in("from_step", branch.from_step, 1, kMaxSteps - 1, true);
        b.string("then", branch.then, false, 32);
        if (b.has("then") && b.at("then").is_string() && !is_baseline(branch.then))
          b.problem("then", "must be " + baseline_names_text());
        int64_t n = 1;
        b.integer_in("branches", n, 1, kMaxBranches);
        branch.branches = static_cast<int>(n);
        branch.redraw_noise = b.has("branches");
        if (!b.has("then") && !branch.redraw_noise)
          b.problem("",
                    "give \"then\" (a baseline) or \"branches\" (else the branch is the run "
                    "itself)");
        q.branch = branch;
      }
    }
  }
  if (pr.empty() && baseline && !q.base && q.job_id.empty()) {
    auto preset = load_builtin_job(q.preset);  // a name, never a path
    if (preset.ok())
      q.base = preset.value;
    else
      r.problem("preset", to_string(preset.problems.front()));
  }
  // robots and steps must suit every arena (a job's genome is checked once resolved)
  if (pr.empty() && (q.genome || q.base)) {
    Problems more = validate_replay(q);
    pr.insert(pr.end(), more.begin(), more.end());
  }
  return res;
}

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

json replay_request_to_json(const ReplayRequest& r) {
  json j;
  j["controller"] = r.controller;
  if (r.genome) j["genome"] = genome_to_json(*r.genome);
  if (r.base) j["spec"] = job_to_json(*r.base);
  json arenas = json::array();
  for (const ArenaSpec& a : r.arenas) arenas.push_back(arena_to_json(a));
  j["arenas"] = arenas;
  if (r.robots) j["robots"] = *r.robots;
  if (r.steps) j["steps"] = *r.steps;
  j["seeds"] = r.seeds;
  j["trajectories"] = r.trajectories;
  if (r.localisation) j["localisation"] = localisation_name(*r.localisation);
  if (r.connectivity) j["connectivity"] = connectivity_mode_name(*r.connectivity);
  if (r.branch) {
    json b = {{"from_step", r.branch->from_step}};
    if (!r.branch->then.empty()) b["then"] = r.branch->then;
    if (r.branch->redraw_noise) b["branches"] = r.branch->branches;
    j["branch"] = b;
  }
  if (r.suite) {
    j.erase("arenas");
    j.erase("seeds");
    j.erase("trajectories");
    j["suite"] = suite_to_json(*r.suite);
    j["baselines"] = r.baselines;
  }
  return j;
}

}  // namespace swarm::config

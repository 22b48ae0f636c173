// `swarmmap replay`: a genome (or a baseline controller) on several seeds in any arena.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>

#include "app/args.h"
#include "cli/commands.h"
#include "cli/connectivity_option.h"
#include "cli/enki_options.h"
#include "cli/localisation_option.h"
#include "cli/map_picture.h"
#include "cli/mcap_option.h"
#include "cli/trajectory_csv.h"
#include "config/genome_json.h"
#include "config/job_json.h"
#include "config/map_json.h"
#include "config/replay_json.h"
#include "enki/enki_trial.h"
#include "jobs/results.h"
#include "render/map_scene.h"
#include "swarm/benchmark.h"
#include "swarm/evaluation.h"

namespace swarm::cli {

config::GenomeFile load_genome_or_usage(const std::string& path_or_name) {
  auto g = config::load_genome(path_or_name);
  if (!g.ok()) {
    std::string msg = path_or_name + ":";
    for (const auto& p : g.problems) msg += "\n  " + to_string(p);
    throw UsageError(msg);
  }
  return std::move(g.value);
}

namespace {

// Writes the trajectories file and keeps the robots' poses for the map picture's paths: after
// every `stride`-th step and the last, at most about 200,000 poses in all (as the server's
// recorded trials), whatever the swarm and the length.
class PathsAndCsv final : public StepObserver {
 public:
  PathsAndCsv(CsvTrajectoryWriter& csv, int64_t robots, int64_t steps)
      : csv_(csv), steps_(steps), stride_(std::max<int64_t>(1, robots * steps / 200000 + 1)) {}
  void on_step(const Simulation& sim) override {
    csv_.on_step(sim);
    ++step_;
    if (step_ % stride_ != 0 && step_ != steps_) return;
    const std::vector<Pose2>& poses = sim.poses();
    paths.resize(poses.size());
    for (size_t r = 0; r < poses.size(); ++r) paths[r].push_back(poses[r]);
  }
  std::vector<std::vector<Pose2>> paths;  // per robot, in order

 private:
  CsvTrajectoryWriter& csv_;
  int64_t steps_, stride_, step_ = 0;
};

// The map picture, metrics.json and map.json of one run (the trunk or a branch) in `dir`.
nlohmann::json write_run(const std::filesystem::path& dir, const Experiment& e, int64_t seed,
                         const TrialResult& r, const OccupancyGrid& grid,
                         const std::vector<std::vector<Pose2>>& paths) {
  render::MapScene scene = render::map_scene(grid);
  scene.arena = e.sim.arena;
  scene.has_arena = true;
  scene.robot_radius_m = e.sim.epuck.body_radius_m;
  render::set_paths(scene, paths);
  write_map_picture(dir / "map.png", scene);
  const nlohmann::json m = jobs::replay_run_json(seed, r);
  std::ofstream(dir / "metrics.json") << m.dump(2) << "\n";
  std::ofstream(dir / "map.json") << config::map_to_json(grid).dump() << "\n";
  return m;
}

void print_run(const std::string& what, const TrialResult& r, const Experiment& e) {
  std::printf("%s: fitness %.4f coverage %.3f precision %.3f recall %.3f connected %.3f",
              what.c_str(), r.fitness, r.map.coverage, r.map.occupied_precision,
              r.map.occupied_recall, r.connected_fraction);
  if (e.sim.localisation.mode != Localisation::kGroundTruth)
    std::printf(" pose error mean %.3f m final %.3f m", r.pose_error.mean_m, r.pose_error.final_m);
  std::printf("\n");
}

// --from-step K: from the run's state at step K, other runs to the end (each its own
// controllers or noise), beside the run itself.
struct BranchPlan {
  int64_t at_step = 0;  // 0: no branches
  int count = 0;
  bool redraw_noise = false;  // --branches N: each branch draws its noise anew
  std::string then;           // --then: the controllers from K on (empty: the run's own)
  ControllerFactory then_controllers;
};

BranchPlan branch_plan(const Args& args, const Experiment& e, const std::string& engine) {
  BranchPlan plan;
  if (!args.has("from-step")) {
    for (const char* flag : {"branches", "then"})
      if (args.has(flag)) throw UsageError(std::string("--") + flag + " needs --from-step");
    return plan;
  }
  if (engine != "ours") throw UsageError("--from-step: branches run in our physics only");
  plan.at_step = args.integer("from-step", 0, 1, e.steps - 1);
  plan.redraw_noise = args.has("branches");
  plan.count = static_cast<int>(args.integer("branches", 1, 1, config::kMaxBranches));
  plan.then = args.str("then", "");
  if (plan.then.empty()) {
    if (!plan.redraw_noise)
      throw UsageError(
          "--from-step: give --then GENOME|CONTROLLER or --branches N (else the "
          "branch is the run itself)");
  } else if (is_baseline(plan.then)) {
    plan.then_controllers = baseline_controllers(plan.then, e, e.connectivity);
  } else {
    // another genome, with its own network and layer, in this run's world
    config::GenomeFile g;
    try {
      g = load_genome_or_usage(plan.then);
    } catch (const UsageError& err) {
      throw UsageError("--then: expected a genome or " + baseline_names_text() + "; " + err.what());
    }
    Experiment t = e;
    t.network = g.job.network;
    t.connectivity = g.job.connectivity;
    for (Problem p : validate(t)) {
      p.path = config::job_path(p.path);
      throw UsageError("--then: " + to_string(p));
    }
    plan.then_controllers = genome_controllers(t, g.genes);
  }
  return plan;
}

}  // namespace

int replay_main(const std::vector<std::string>& argv) {
  std::vector<std::string> rest = argv;
  std::string genome_path;
  if (!rest.empty() && rest[0].rfind("--", 0) != 0) {
    genome_path = rest[0];
    rest.erase(rest.begin());
  }
  const Args args(rest,
                  {"controller", "arena", "robots", "steps", "seeds", "out", "job", "engine",
                   "enki-ir", "localisation", "connectivity", "from-step", "branches", "then",
                   "mcap-compression", "mcap-every"},
                  {"mcap"});
  const std::string engine = args.str("engine", "ours");
  if (engine != "ours" && engine != "enki")
    throw UsageError("--engine: expected ours or enki, got '" + engine + "'");
  const EnkiIr enki_ir = enki_ir_option(args, engine == "enki", "--engine enki");
  Experiment e;
  Genome genes;
  std::string controller_name;
  if (!genome_path.empty()) {
    if (args.has("controller")) throw UsageError("give either GENOME.json or --controller");
    const config::GenomeFile g = load_genome_or_usage(genome_path);
    e = g.job;
    genes = g.genes;
    controller_name = "genome";
  } else {
    // baselines run with a job's sensors and mapping (default: the report preset)
    auto job = config::load_job(args.str("job", "report"));
    if (!job.ok()) throw UsageError("--job: " + to_string(job.problems.front()));
    e = job.value;
    controller_name = args.required("controller");
    if (!is_baseline(controller_name))
      throw UsageError("--controller: expected " + baseline_names_text() + ", got '" +
                       controller_name + "'");
  }
  auto arena = config::load_arena(args.required("arena"));
  if (!arena.ok()) throw UsageError("--arena: " + to_string(arena.problems.front()));
  e.sim.arena = arena.value;
  e.training = {};
  e.robot_counts.clear();  // one swarm size (the job's largest unless given), nominal sensors
  e.randomisation.enabled = false;
  e.sim.robots = static_cast<int>(args.integer("robots", e.sim.robots, 1, kMaxRobots));
  e.steps = static_cast<int>(args.integer("steps", e.steps, 1, kMaxSteps));
  e.sim.localisation.mode = localisation_option(args, e.sim.localisation.mode);
  // the layer: the genome's (or the job's) unless given
  if (args.has("connectivity")) set_connectivity(e, connectivity_option(args));
  const auto seeds = args.integer_list("seeds", {1}, 0, INT64_MAX, 1000);
  for (Problem p : validate(e)) {
    p.path = config::job_path(p.path);  // (as the job file names it)
    throw UsageError(to_string(p));
  }
  // (a baseline's, for the swarm as it now is)
  const ControllerFactory factory = controller_name == "genome"
                                        ? genome_controllers(e, genes)
                                        : baseline_controllers(controller_name, e, e.connectivity);
  const BranchPlan plan = branch_plan(args, e, engine);
  const McapOption mcap = mcap_option(args, e.steps);
  const ExperimentModel model(e);
  // what each recording says it is (its metadata record)
  auto identity = [&](int64_t seed) {
    mcap::Metadata m{{"command", "swarmmap replay"},
                     {"controller", controller_name},
                     {"genome", genome_path},
                     {"spec_hash", config::spec_hash(e)},
                     {"engine", engine},
                     {"run_seed", std::to_string(seed)}};
    if (controller_name == "genome") m["genes"] = mcap::genes_text(genes);
    return m;
  };

  const std::filesystem::path dir(args.required("out"));
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw UsageError("--out: cannot create directory '" + dir.string() + "'");

  nlohmann::json per_seed = nlohmann::json::array();
  for (int64_t seed : seeds) {
    const std::filesystem::path sub = dir / ("seed_" + std::to_string(seed));
    std::filesystem::create_directories(sub);
    CsvTrajectoryWriter csv(sub / "trajectories.csv");
    PathsAndCsv observer(csv, e.sim.robots, e.steps);
    std::optional<McapFile> recording;
    if (mcap.enabled) recording.emplace(sub / "recording.mcap", mcap, e.steps, identity(seed));
    BothObservers both(&observer, recording ? recording->observer() : nullptr);
    TrialOutputs out;
    out.map_metrics = true;  // (every run writes its map)
    out.observer = &both;
    if (engine == "enki") out.physics = enki_physics(enki_ir);
    Trial trunk(model, factory, static_cast<uint64_t>(seed), out);
    trunk.run_to(plan.at_step);
    // the snapshot the branches start from (a run that failed before K has none)
    const bool branching = plan.at_step > 0 && !trunk.done();
    std::optional<Trial> snapshot;
    if (branching) snapshot.emplace(trunk);
    trunk.run();
    csv.finish();
    if (recording) recording->finish();
    const TrialResult r = trunk.result();
    const OccupancyGrid grid = trunk.mapper() ? trunk.mapper()->grid() : OccupancyGrid{};
    nlohmann::json m = write_run(sub, e, seed, r, grid, observer.paths);
    print_run("seed " + std::to_string(seed), r, e);
    if (plan.at_step > 0 && !branching)
      std::printf("seed %lld: no branches (the run ended before step %lld)\n",
                  static_cast<long long>(seed), static_cast<long long>(plan.at_step));
    nlohmann::json branches = nlohmann::json::array();
    for (int b = 1; branching && b <= plan.count; ++b) {
      const std::filesystem::path bdir = sub / ("branch_" + std::to_string(b));
      std::filesystem::create_directories(bdir);
      // without --branches a branch goes on with the run's own noise, so that it and the run
      // differ by the controllers alone
      Trial branch(*snapshot);
      branch.branch(plan.then_controllers, plan.redraw_noise ? b : 0);
      CsvTrajectoryWriter bcsv(bdir / "trajectories.csv");
      PathsAndCsv bpaths(bcsv, e.sim.robots, e.steps - plan.at_step);
      std::optional<McapFile> brec;
      if (mcap.enabled) {
        mcap::Metadata id = identity(seed);
        id["branch"] = std::to_string(b);
        id["branch_at_step"] = std::to_string(plan.at_step);
        brec.emplace(bdir / "recording.mcap", mcap, e.steps, std::move(id));
      }
      BothObservers bboth(&bpaths, brec ? brec->observer() : nullptr);
      branch.set_observer(&bboth);
      branch.run();
      bcsv.finish();
      if (brec) brec->finish();
      const TrialResult br = branch.result();
      nlohmann::json bm = write_run(bdir, e, seed, br, branch.mapper()->grid(), bpaths.paths);
      bm["branch"] = b;
      branches.push_back(bm);
      print_run("seed " + std::to_string(seed) + " branch " + std::to_string(b), br, e);
    }
    if (branching) m["branches"] = branches;
    per_seed.push_back(m);
  }
  const nlohmann::json mean = jobs::replay_mean_json(per_seed);
  nlohmann::json summary = {{"controller", controller_name},
                            {"genome", genome_path},
                            {"arena", e.sim.arena.name},
                            {"robots", e.sim.robots},
                            {"steps", e.steps},
                            {"engine", engine},
                            {"localisation", localisation_name(e.sim.localisation.mode)},
                            {"fitness_function", fitness_name(e.fitness.kind)},
                            {"seeds", per_seed},
                            {"mean", mean}};
  if (engine == "enki") summary["enki_ir"] = enki_ir_name(enki_ir);
  if (plan.at_step > 0)
    summary["branch"] = {{"at_step", plan.at_step},
                         {"branches", plan.count},
                         {"noise", plan.redraw_noise ? "redrawn" : "the run's"},
                         {"then", plan.then.empty() ? controller_name : plan.then}};
  std::ofstream(dir / "summary.json") << summary.dump(2) << "\n";
  std::printf(
      "mean over %zu seed%s: fitness %.4f coverage %.3f precision %.3f recall %.3f "
      "connected %.3f\noutputs in %s\n",
      seeds.size(), seeds.size() == 1 ? "" : "s", mean["fitness"].get<double>(),
      mean["coverage"].get<double>(), mean["occupied_precision"].get<double>(),
      mean["occupied_recall"].get<double>(), mean["connected_fraction"].get<double>(), dir.c_str());
  return kExitOk;
}

}  // namespace swarm::cli

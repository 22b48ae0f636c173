// `swarmmap replay`: a genome (or a baseline controller) on several seeds in any arena.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "app/args.h"
#include "cli/commands.h"
#include "cli/connectivity_option.h"
#include "cli/enki_options.h"
#include "cli/localisation_option.h"
#include "cli/map_picture.h"
#include "cli/trajectory_csv.h"
#include "config/genome_json.h"
#include "config/job_json.h"
#include "config/map_json.h"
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
                   "enki-ir", "localisation", "connectivity"},
                  {});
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
    OccupancyGrid grid;
    TrialOutputs out;
    out.grid = &grid;
    out.observer = &observer;
    if (engine == "enki") out.physics = enki_physics(enki_ir);
    const TrialResult r = run_trial(e, factory, static_cast<uint64_t>(seed), out);
    csv.finish();
    render::MapScene scene = render::map_scene(grid);
    scene.arena = e.sim.arena;
    scene.has_arena = true;
    scene.robot_radius_m = e.sim.epuck.body_radius_m;
    render::set_paths(scene, observer.paths);
    write_map_picture(sub / "map.png", scene);
    const nlohmann::json m = jobs::replay_run_json(seed, r);
    std::ofstream(sub / "metrics.json") << m.dump(2) << "\n";
    std::ofstream(sub / "map.json") << config::map_to_json(grid).dump() << "\n";
    per_seed.push_back(m);
    std::printf("seed %lld: fitness %.4f coverage %.3f precision %.3f recall %.3f connected %.3f",
                static_cast<long long>(seed), r.fitness, r.map.coverage, r.map.occupied_precision,
                r.map.occupied_recall, r.connected_fraction);
    if (e.sim.localisation.mode != Localisation::kGroundTruth)
      std::printf(" pose error mean %.3f m final %.3f m", r.pose_error.mean_m,
                  r.pose_error.final_m);
    std::printf("\n");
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

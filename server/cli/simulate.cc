// `swarmmap simulate`: one swarm run, written as trajectories.csv and summary.json.
#include <charconv>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "app/args.h"
#include "cli/commands.h"
#include "cli/mcap_option.h"
#include "cli/trajectory_csv.h"
#include "config/arena_json.h"
#include "swarm/mapping.h"
#include "swarm/simulation.h"
#include "swarm/trajectory.h"

namespace swarm::cli {

std::string format_double(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

namespace {

constexpr int64_t kMaxSteps = 1000000;
constexpr int64_t kMaxRobotSteps = 10000000;  // bounds the trajectory file (about 1.6 GB)

nlohmann::json pose_json(const Pose2& p) {
  return {{"x_m", p.x_m}, {"y_m", p.y_m}, {"yaw_rad", p.yaw_rad}};
}

}  // namespace

int simulate_main(const std::vector<std::string>& argv) {
  const Args args(argv,
                  {"arena", "robots", "controller", "wheels", "steps", "seed", "out", "rab",
                   "wheel-noise", "ir-noise", "rab-range", "mcap-compression", "mcap-every"},
                  {"mcap"});
  SimulationSpec spec;
  auto arena = config::load_arena(args.required("arena"));
  if (!arena.ok()) {
    std::string msg = "--arena: ";
    for (const auto& p : arena.problems) msg += "\n  " + to_string(p);
    throw UsageError(msg);
  }
  spec.arena = arena.value;
  spec.robots = static_cast<int>(args.integer("robots", 4, 1, kMaxRobots));
  const int64_t steps = args.integer("steps", 1000, 1, kMaxSteps);
  if (steps * spec.robots > kMaxRobotSteps)
    throw UsageError("--steps x --robots must be at most " + std::to_string(kMaxRobotSteps));
  spec.seed = args.u64("seed", 1);
  spec.rab.enabled = args.on_off("rab", false);
  spec.rab.range_m = args.number("rab-range", spec.rab.range_m, 0.01, 100.0);
  spec.motors.wheel_noise_fraction = args.number("wheel-noise", 0.0, 0.0, 0.5);
  spec.ir.noise_scale = args.number("ir-noise", 1.0, 0.0, 10.0);
  const std::string out_dir = args.required("out");
  const McapOption mcap = mcap_option(args, steps);

  const std::string kind = args.required("controller");
  ControllerFactory factory;
  nlohmann::json controller_json = {{"name", kind}};
  if (kind == "constant") {
    const double wmax = spec.epuck.max_wheel_speed_rad_s;
    const auto w = args.has("wheels") ? args.number_list("wheels", 2, -wmax, wmax)
                                      : std::vector<double>{wmax, wmax};
    factory = constant_controllers({w[0], w[1]});
    controller_json["wheels_rad_s"] = w;
  } else if (kind == "braitenberg") {
    factory = braitenberg_controllers(spec.epuck);
  } else if (kind == "random") {
    factory = random_walk_controllers(spec.epuck, spec.physics.control_period_s);
  } else {
    throw UsageError("--controller: expected constant, braitenberg or random, got '" + kind + "'");
  }
  if (args.has("wheels") && kind != "constant")
    throw UsageError("--wheels: only with --controller constant");

  auto created = Simulation::create(spec, factory);
  if (!created.ok()) {
    // name the command-line argument behind each problem where there is one
    std::string msg;
    for (auto p : created.problems) {
      if (p.path == "robots") p.path = "--robots";
      if (p.path.rfind("rab.range_m", 0) == 0) p.path = "--rab-range";
      msg += (msg.empty() ? "" : "\n  ") + to_string(p);
    }
    throw UsageError(msg);
  }
  Simulation& sim = *created.value;
  const std::vector<Pose2> initial = sim.poses();

  std::filesystem::path dir(out_dir);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw UsageError("--out: cannot create directory '" + out_dir + "'" +
                     (ec ? ": " + ec.message() : ""));
  CsvTrajectoryWriter csv(dir / "trajectories.csv");
  if (!csv.ok()) throw UsageError("--out: cannot write in '" + out_dir + "'");
  sim.add_observer(&csv);
  // the recording's map: the shared mapper at its defaults (these controllers do not read it)
  std::optional<SharedMapper> mapper;
  std::optional<McapFile> recording;
  if (mcap.enabled) {
    mapper.emplace(spec.arena, MappingParams{}, spec.epuck, spec.ir);
    mapper->mark_footprints(sim.poses());
    sim.add_observer(&*mapper);
    sim.set_shared_map(&*mapper);
    recording.emplace(dir / "recording.mcap", mcap, steps,
                      mcap::Metadata{{"command", "swarmmap simulate"}, {"controller", kind}});
    sim.add_observer(recording->observer());
  }
  const auto t0 = std::chrono::steady_clock::now();
  sim.run(steps);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  csv.finish();
  if (recording) recording->finish();

  nlohmann::json summary;
  summary["arena"] = spec.arena.name;
  summary["controller"] = controller_json;
  summary["seed"] = spec.seed;
  summary["steps"] = steps;
  summary["control_period_s"] = spec.physics.control_period_s;
  summary["trajectory_hash"] = csv.hash();
  const StepHealth& h = sim.health();
  summary["health"] = {{"failed", h.failed()},
                       {"invalid_commands", h.invalid_commands},
                       {"unresolved_contacts", h.unresolved_contacts},
                       {"stalled_robots", h.stalled_robots},
                       {"projection_passes", h.projection_passes},
                       {"escaped_robots", h.escaped_robots},
                       {"max_penetration_m", h.max_penetration_m}};
  nlohmann::json robots = nlohmann::json::array();
  for (int i = 0; i < sim.num_robots(); ++i) {
    const RobotStats& st = sim.robot_stats()[i];
    robots.push_back({{"id", i},
                      {"distance_m", st.distance_m},
                      {"collisions", st.collisions},
                      {"contact_steps", st.contact_steps},
                      {"initial_pose", pose_json(initial[i])},
                      {"final_pose", pose_json(sim.poses()[i])}});
  }
  summary["robots"] = robots;
  {
    std::ofstream out(dir / "summary.json", std::ios::binary);
    out << summary.dump(2) << '\n';
    if (!out) {
      std::cerr << "swarmmap simulate: cannot write " << (dir / "summary.json").string() << "\n";
      return kExitFailure;
    }
  }
  std::printf("simulated %d robots x %lld steps in %s (%.3f s wall, %.0f robot-steps/s)\n",
              sim.num_robots(), static_cast<long long>(steps), spec.arena.name.c_str(), wall_s,
              wall_s > 0 ? sim.num_robots() * steps / wall_s : 0.0);
  std::printf("trajectories: %s\nsummary:      %s\n", (dir / "trajectories.csv").c_str(),
              (dir / "summary.json").c_str());
  if (recording)
    std::printf("recording:    %s (%.2f MB)\n", recording->path().c_str(),
                recording->bytes() / 1e6);
  return h.failed() ? kExitFailure : kExitOk;
}

}  // namespace swarm::cli

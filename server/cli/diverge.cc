// `swarmmap diverge A B`: where two runs' trajectories part, and by how much at most.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "app/args.h"
#include "cli/commands.h"
#include "cli/trajectory_diff.h"

namespace swarm::cli {
namespace {

// A trajectories.csv, or a directory holding one (simulate's and replay's output directories).
std::ifstream open_trajectories(const std::string& given, const char* which) {
  std::filesystem::path p(given);
  std::error_code ec;
  if (std::filesystem::is_directory(p, ec)) p /= "trajectories.csv";
  std::ifstream in(p, std::ios::binary);
  if (!in) throw UsageError(std::string(which) + ": cannot read " + p.string());
  return in;
}

nlohmann::json at_json(const DiffAt& d) {
  return {{"value", d.value}, {"step", d.step}, {"robot", d.robot}};
}

}  // namespace

int diverge_main(const std::vector<std::string>& argv) {
  // the two files first, then the options
  std::vector<std::string> files;
  size_t k = 0;
  for (; k < argv.size() && argv[k].rfind("--", 0) != 0; ++k) files.push_back(argv[k]);
  const std::vector<std::string> options(argv.begin() + static_cast<ptrdiff_t>(k), argv.end());
  const Args args(options, {"tolerance-m", "tolerance-rad"}, {"json"});
  if (files.size() != 2) throw UsageError("diverge takes two trajectory files (A and B)");
  const double tol_m = args.number("tolerance-m", 0.0, 0.0, 1e3);
  const double tol_rad = args.number("tolerance-rad", 0.0, 0.0, 4.0);
  std::ifstream a = open_trajectories(files[0], "A"), b = open_trajectories(files[1], "B");
  TrajectoryDiff d;
  try {
    d = diff_trajectories(a, b, "A (" + files[0] + ")", "B (" + files[1] + ")");
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const bool within = d.within(tol_m, tol_rad);
  if (args.flag("json")) {
    const nlohmann::json j = {{"identical", d.identical()},
                              {"within_tolerance", within},
                              {"tolerance_m", tol_m},
                              {"tolerance_rad", tol_rad},
                              {"steps_a", d.steps_a},
                              {"steps_b", d.steps_b},
                              {"robots", d.robots},
                              {"first_pose_step", d.first_pose_step},
                              {"first_pose_robot", d.first_pose_robot},
                              {"first_ir_step", d.first_ir_step},
                              {"max_position_m", at_json(d.position_m)},
                              {"max_yaw_rad", at_json(d.yaw_rad)},
                              {"max_ir_raw", at_json(d.ir_raw)}};
    std::printf("%s\n", j.dump().c_str());
    return within ? kExitOk : kExitFailure;
  }
  std::printf("%lld steps x %d robots compared",
              static_cast<long long>(std::min(d.steps_a, d.steps_b)), d.robots);
  if (d.steps_a != d.steps_b)
    std::printf(" (A has %lld steps, B %lld)", static_cast<long long>(d.steps_a),
                static_cast<long long>(d.steps_b));
  std::printf("\n");
  if (d.identical()) {
    std::printf("identical: every pose and IR reading the same bit for bit\n");
    return kExitOk;
  }
  if (d.first_pose_step > 0)
    std::printf("first pose difference: step %lld, robot %d\n",
                static_cast<long long>(d.first_pose_step), d.first_pose_robot);
  else
    std::printf("poses identical over the common steps\n");
  if (d.first_ir_step > 0)
    std::printf("first IR difference: step %lld\n", static_cast<long long>(d.first_ir_step));
  std::printf("largest position difference: %.6g m (step %lld, robot %d)\n", d.position_m.value,
              static_cast<long long>(d.position_m.step), d.position_m.robot);
  std::printf("largest heading difference: %.6g rad (step %lld, robot %d)\n", d.yaw_rad.value,
              static_cast<long long>(d.yaw_rad.step), d.yaw_rad.robot);
  std::printf("largest IR difference: %.6g (step %lld, robot %d)\n", d.ir_raw.value,
              static_cast<long long>(d.ir_raw.step), d.ir_raw.robot);
  std::printf("within %g m and %g rad: %s\n", tol_m, tol_rad, within ? "yes" : "no");
  return within ? kExitOk : kExitFailure;
}

}  // namespace swarm::cli

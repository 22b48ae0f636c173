#include "swarm/trajectory.h"

#include "swarm/base.h"

namespace swarm {

void TrajectoryHash::add(const TrajectoryRow& r) {
  h_ = fnv1a(h_, &r.step, sizeof r.step);
  h_ = fnv1a(h_, &r.robot, sizeof r.robot);
  const double pose[3] = {r.pose.x_m, r.pose.y_m, r.pose.yaw_rad};
  h_ = fnv1a(h_, pose, sizeof pose);
  h_ = fnv1a(h_, r.ir_raw.data(), sizeof(double) * r.ir_raw.size());
}

void current_rows(const Simulation& sim, std::vector<TrajectoryRow>& out) {
  out.clear();
  const auto& poses = sim.poses();
  const auto& frames = sim.frames();
  for (int i = 0; i < sim.num_robots(); ++i)
    out.push_back({sim.steps_done(), i, poses[i], frames[i].ir_raw});
}

void TrajectoryRecorder::on_step(const Simulation& sim) {
  current_rows(sim, step_rows_);
  for (const TrajectoryRow& r : step_rows_) {
    hash_.add(r);
    rows_.push_back(r);
  }
}

}  // namespace swarm

#include "swarm/trajectory.h"

#include <cstring>

namespace swarm {

void TrajectoryRecorder::on_step(const Simulation& sim) {
  const auto& poses = sim.poses();
  const auto& frames = sim.frames();
  for (int i = 0; i < sim.num_robots(); ++i)
    rows_.push_back({sim.steps_done(), i, poses[i], frames[i].ir_raw});
}

namespace {
void fnv(uint64_t& h, const void* data, size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t k = 0; k < n; ++k) {
    h ^= p[k];
    h *= 0x100000001B3ULL;
  }
}
}  // namespace

uint64_t TrajectoryRecorder::hash() const {
  uint64_t h = 0xCBF29CE484222325ULL;
  for (const TrajectoryRow& r : rows_) {
    fnv(h, &r.step, sizeof r.step);
    fnv(h, &r.robot, sizeof r.robot);
    const double pose[3] = {r.pose.x_m, r.pose.y_m, r.pose.yaw_rad};
    fnv(h, pose, sizeof pose);
    fnv(h, r.ir_raw.data(), sizeof(double) * r.ir_raw.size());
  }
  return h;
}

}  // namespace swarm

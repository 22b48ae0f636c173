#include "swarm/mapper.h"

#include <algorithm>
#include <cmath>

namespace swarm {

Problems validate(const MappingParams& p, const ArenaSpec& a) {
  Problems out;
  if (!std::isfinite(p.resolution_m) || p.resolution_m < kMinMapResolution_m ||
      p.resolution_m > 0.5) {
    out.push_back({"resolution_m", "must be in [0.002, 0.5]"});
  } else {
    const double w = (a.x_max_m - a.x_min_m + 2 * a.wall_thickness_m) / p.resolution_m;
    const double h = (a.y_max_m - a.y_min_m + 2 * a.wall_thickness_m) / p.resolution_m;
    if (w * h > static_cast<double>(kMaxMapCells))
      out.push_back({"resolution_m", "gives more than 4,000,000 cells for this arena"});
  }
  if (!(p.hit_log_odds > 0.0f) || p.hit_log_odds > 10.0f)
    out.push_back({"hit_log_odds", "must be in (0, 10]"});
  if (!(p.free_log_odds < 0.0f) || p.free_log_odds < -10.0f)
    out.push_back({"free_log_odds", "must be in [-10, 0)"});
  if (!(p.min_log_odds < 0.0f) || p.min_log_odds < -100.0f)
    out.push_back({"min_log_odds", "must be in [-100, 0)"});
  if (!(p.max_log_odds > 0.0f) || p.max_log_odds > 100.0f)
    out.push_back({"max_log_odds", "must be in (0, 100]"});
  if (!std::isfinite(p.teammate_margin_m) || p.teammate_margin_m < 0.0 || p.teammate_margin_m > 0.1)
    out.push_back({"teammate_margin_m", "must be in [0, 0.1]"});
  return out;
}

SharedMapper::SharedMapper(const ArenaSpec& arena, const MappingParams& params,
                           const EpuckParams& epuck, const IrParams& ir)
    : p_(params),
      radius_m_(epuck.body_radius_m),
      range_m_(ir.range_m),
      grid_(make_grid(arena, params.resolution_m)) {
  const IrResponse far = ir_response(range_m_);
  no_return_raw_ = far.value * (1.0 + 3.0 * far.relative_noise_sd * ir.noise_scale);
}

void SharedMapper::add(int i, int j, float delta) {
  float& l = grid_.log_odds[grid_.index(i, j)];
  l = std::clamp(l + delta, p_.min_log_odds, p_.max_log_odds);
  // exactly 0 means "never observed": keep an observed cell distinguishable
  if (l == 0.0f) l = delta > 0 ? 1e-6f : -1e-6f;
}

void SharedMapper::trace(Vec2 from, Vec2 to, bool hit) {
  const int hi = grid_.cell_x(to.x), hj = grid_.cell_y(to.y);
  for_each_cell_on_segment(grid_, from, to, [&](int i, int j) {
    if (hit && i == hi && j == hj)
      add(i, j, p_.hit_log_odds);
    else
      add(i, j, p_.free_log_odds);
  });
}

void SharedMapper::mark_footprints(const std::vector<Pose2>& poses) {
  const double r2 = radius_m_ * radius_m_;
  for (const Pose2& q : poses) {
    const int i0 = grid_.cell_x(q.x_m - radius_m_), i1 = grid_.cell_x(q.x_m + radius_m_);
    const int j0 = grid_.cell_y(q.y_m - radius_m_), j1 = grid_.cell_y(q.y_m + radius_m_);
    for (int j = std::max(0, j0); j <= std::min(grid_.height - 1, j1); ++j)
      for (int i = std::max(0, i0); i <= std::min(grid_.width - 1, i1); ++i) {
        const Vec2 c = grid_.cell_center(i, j);
        const double dx = c.x - q.x_m, dy = c.y - q.y_m;
        if (dx * dx + dy * dy > r2) continue;
        const int k = grid_.index(i, j);
        if (!grid_.visited[k]) {
          grid_.visited[k] = 1;
          add(i, j, p_.free_log_odds);
        }
      }
  }
}

void SharedMapper::on_step(const Simulation& sim) {
  // the readings were sensed at the start of the step, from the poses before it moved: map
  // them from those poses (the frame's pose), not the new ones
  const auto& poses = sim.sensed_poses();
  const auto& frames = sim.frames();
  const auto& mounts = epuck_ir_mounts();
  const int n = sim.num_robots();
  const double mate_r = radius_m_ + p_.teammate_margin_m;
  for (int r = 0; r < n; ++r) {
    const Pose2& q = poses[r];
    const double c = std::cos(q.yaw_rad), s = std::sin(q.yaw_rad);
    for (int k = 0; k < kNumIr; ++k) {
      const Vec2 o = q.position() + rotate(mounts[k].position_m, c, s);
      const Vec2 d = rotate(mounts[k].direction, c, s);
      const double raw = frames[r].ir_raw[k];
      if (raw <= no_return_raw_) {
        trace(o, o + d * range_m_, false);
        continue;
      }
      const double dist = std::min(ir_distance_from_raw(raw), range_m_);
      const Vec2 p = o + d * dist;
      bool teammate = false;
      for (int m = 0; m < n && !teammate; ++m)
        if (m != r && length(p - poses[m].position()) <= mate_r) teammate = true;
      if (teammate) {
        // free up to the team-mate, nothing written at it
        if (dist > grid_.resolution_m) trace(o, o + d * (dist - grid_.resolution_m), false);
        continue;
      }
      trace(o, p, true);
    }
  }
  mark_footprints(sim.poses());
}

}  // namespace swarm

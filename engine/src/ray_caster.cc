#include "swarm/ray_caster.h"

#include <algorithm>
#include <cmath>

#include "swarm/simulation.h"

namespace swarm {

RayCaster::RayCaster(const std::vector<Box2>& statics, double robot_radius_m, double ir_range_m,
                     Aabb2 bounds)
    : statics_(statics), radius_m_(robot_radius_m), range_m_(ir_range_m), bounds_(bounds) {
  double mount_r = 0.0;
  for (const IrMount& m : epuck_ir_mounts()) mount_r = std::max(mount_r, length(m.position_m));
  reach_m_ = mount_r + range_m_;
  for (const Box2& b : statics_) static_aabbs_.push_back(aabb_of(b));
  robot_grid_ = UniformGrid(bounds, std::max(0.05, reach_m_ + radius_m_));
  // static boxes per cell: every box within reach of some point of the cell
  snx_ = std::max(1, static_cast<int>(std::ceil((bounds.max.x - bounds.min.x) / static_cell_m_)));
  sny_ = std::max(1, static_cast<int>(std::ceil((bounds.max.y - bounds.min.y) / static_cell_m_)));
  static_cells_.assign(static_cast<size_t>(snx_) * sny_, {});
  for (int cy = 0; cy < sny_; ++cy)
    for (int cx = 0; cx < snx_; ++cx) {
      const Vec2 lo{bounds.min.x + cx * static_cell_m_ - reach_m_,
                    bounds.min.y + cy * static_cell_m_ - reach_m_};
      const Vec2 hi{bounds.min.x + (cx + 1) * static_cell_m_ + reach_m_,
                    bounds.min.y + (cy + 1) * static_cell_m_ + reach_m_};
      for (size_t k = 0; k < statics_.size(); ++k) {
        const Aabb2& a = static_aabbs_[k];
        if (a.max.x >= lo.x && a.min.x <= hi.x && a.max.y >= lo.y && a.min.y <= hi.y)
          static_cells_[cy * snx_ + cx].push_back(static_cast<int>(k));
      }
    }
}

void RayCaster::set_robots(const std::vector<Vec2>& centres) {
  robots_ = centres;
  // a linear scan beats the grid for small swarms
  use_grid_ = robots_.size() > kGridMinRobots;
  if (use_grid_) robot_grid_.build(robots_);
}

void RayCaster::cast_ir(int self, const Pose2& pose, Vec2 heading, std::array<IrHit, kNumIr>& out) {
  const Vec2 c = pose.position();
  for (auto& h : out) h = IrHit{range_m_, IrHit::kNone, -1};

  // candidates: boxes and robots whose nearest point lies within reach of the centre
  std::vector<int>& boxes = box_candidates_;
  std::vector<int>& mates = mate_candidates_;
  boxes.clear();
  mates.clear();
  const int cx = std::clamp(static_cast<int>((c.x - bounds_.min.x) / static_cell_m_), 0, snx_ - 1);
  const int cy = std::clamp(static_cast<int>((c.y - bounds_.min.y) / static_cell_m_), 0, sny_ - 1);
  for (int k : static_cells_[cy * snx_ + cx])
    if (point_box_distance(c, statics_[k]) <= reach_m_) boxes.push_back(k);
  const double near2 = (reach_m_ + radius_m_) * (reach_m_ + radius_m_);
  auto consider = [&](int j) {
    if (j == self) return;
    const Vec2 d = robots_[j] - c;
    if (dot(d, d) <= near2) mates.push_back(j);
  };
  if (use_grid_) {
    robot_grid_.query(c, reach_m_ + radius_m_, consider);
  } else {
    for (int j = 0; j < static_cast<int>(robots_.size()); ++j) consider(j);
  }
  if (boxes.empty() && mates.empty()) return;

  const double cs = heading.x, sn = heading.y;
  const auto& mounts = epuck_ir_mounts();
  for (int s = 0; s < kNumIr; ++s) {
    const Vec2 o = c + rotate(mounts[s].position_m, cs, sn);
    const Vec2 d = rotate(mounts[s].direction, cs, sn);
    IrHit& h = out[s];
    for (int k : boxes) {
      const double t = ray_box(o, d, h.distance_m, statics_[k]);
      if (t >= 0.0 && (h.kind == IrHit::kNone || t < h.distance_m)) h = {t, IrHit::kStatic, k};
    }
    for (int j : mates) {
      const double t = ray_circle(o, d, h.distance_m, robots_[j], radius_m_);
      if (t >= 0.0 && (h.kind == IrHit::kNone || t < h.distance_m)) h = {t, IrHit::kRobot, j};
    }
  }
}

bool RayCaster::line_of_sight(Vec2 a, Vec2 b) const {
  const double x0 = std::min(a.x, b.x), x1 = std::max(a.x, b.x);
  const double y0 = std::min(a.y, b.y), y1 = std::max(a.y, b.y);
  for (size_t k = 0; k < statics_.size(); ++k) {
    const Aabb2& bb = static_aabbs_[k];
    if (bb.max.x < x0 || bb.min.x > x1 || bb.max.y < y0 || bb.min.y > y1) continue;
    if (segment_hits_box(a, b, statics_[k])) return false;
  }
  return true;
}

}  // namespace swarm

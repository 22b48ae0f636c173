#include "ray_caster.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "swarm/base.h"
#include "swarm/simulation.h"

namespace swarm {

IrScene::IrScene(const std::vector<Box2>& statics_in, double robot_radius_m, double ir_range_m,
                 Aabb2 bounds_in)
    : statics(statics_in), radius_m(robot_radius_m), range_m(ir_range_m), bounds(bounds_in) {
  double mount_r = 0.0;
  for (const IrMount& m : epuck_ir_mounts()) mount_r = std::max(mount_r, length(m.position_m));
  reach_m = mount_r + range_m;
  reach2_m2 = max_square_within(reach_m);
  near2_m2 = (reach_m + radius_m) * (reach_m + radius_m);
  for (const Box2& b : statics) static_aabbs.push_back(aabb_of(b));
  // static boxes per cell: every box within reach of some point of the cell
  static_index = BoxIndex(statics, bounds, kStaticCell_m, reach_m);
}

RayCaster::RayCaster(const std::vector<Box2>& statics, double robot_radius_m, double ir_range_m,
                     Aabb2 bounds)
    : RayCaster(std::make_shared<const IrScene>(statics, robot_radius_m, ir_range_m, bounds)) {}

RayCaster::RayCaster(std::shared_ptr<const IrScene> scene)
    : scene_(std::move(scene)),
      statics_(scene_->statics),
      radius_m_(scene_->radius_m),
      range_m_(scene_->range_m),
      reach_m_(scene_->reach_m),
      reach2_m2_(scene_->reach2_m2),
      near2_m2_(scene_->near2_m2),
      static_index_(scene_->static_index),
      robot_grid_(scene_->bounds, std::max(0.05, scene_->reach_m + scene_->radius_m)),
      kernel_(cast_kernel(simd_level())),
      aim_kernel_(aim_kernel(simd_level())) {
  aim_.range_m = range_m_;
}

void RayCaster::set_robots(const std::vector<Vec2>& centres) {
  robots_ = centres;
  // a linear scan beats the grid for small swarms
  use_grid_ = robots_.size() > kGridMinRobots;
  if (use_grid_) {
    robot_grid_.build(robots_);
    return;
  }
  // each pair once, as bits: robot i's team-mates within reach, read lowest index first, are
  // the list a scan of all robots from i gives (and |a - b| = |b - a| exactly)
  static_assert(kGridMinRobots <= 32, "a small swarm's pairs fit a 32-bit mask per robot");
  const int n = static_cast<int>(robots_.size());
  near_mask_.assign(n, 0);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const Vec2 d = robots_[j] - robots_[i];
      if (dot(d, d) <= near2_m2_) near_mask_[i] |= 1u << j, near_mask_[j] |= 1u << i;
    }
}

void RayCaster::cast_ir(int self, const Pose2& pose, Vec2 heading, std::array<IrHit, kNumIr>& out) {
  const Vec2 c = pose.position();
  // (bit for bit: a robot that left the arena may be at NaN)
  SWARM_ASSERT(self >= 0 && self < static_cast<int>(robots_.size()) &&
                   std::memcmp(&robots_[self], &c, sizeof c) == 0,
               "cast_ir: a robot at another place than set_robots gave");
  for (auto& h : out) h = IrHit{range_m_, IrHit::kNone, -1};

  // candidates: boxes and robots whose nearest point lies within reach of the centre
  std::vector<int>& boxes = box_candidates_;
  std::vector<int>& mates = mate_candidates_;
  boxes.clear();
  mates.clear();
  static_index_.for_each_near(c, [&](int k) {
    if (point_box_within(c, statics_[k], reach_m_, reach2_m2_)) boxes.push_back(k);
  });
  auto consider = [&](int j) {
    if (j == self) return;
    const Vec2 d = robots_[j] - c;
    if (dot(d, d) <= near2_m2_) mates.push_back(j);
  };
  if (use_grid_) {
    robot_grid_.query(c, reach_m_ + radius_m_, consider);
  } else {
    for (uint32_t m = near_mask_[self]; m != 0; m &= m - 1) mates.push_back(__builtin_ctz(m));
  }
  if (boxes.empty() && mates.empty()) return;

  // the eight rays as lanes (ray_lanes.h): each ray still meets the boxes in their order and
  // then the team-mates, as one ray at a time would
  RayLanes& r = lanes_;
  aim_.x = c.x, aim_.y = c.y, aim_.c = heading.x, aim_.s = heading.y;
  aim_kernel_(r, aim_);
  kernel_(r, RayTargets{statics_.data(), boxes.data(), static_cast<int>(boxes.size()),
                        robots_.data(), mates.data(), static_cast<int>(mates.size()), radius_m_});
  for (int s = 0; s < kNumIr; ++s)
    if (r.found[s] != 0.0)
      out[s] = IrHit{r.dist[s], static_cast<IrHit::Kind>(static_cast<int>(r.kind[s])),
                     static_cast<int>(r.id[s])};
}

bool RayCaster::line_of_sight(Vec2 a, Vec2 b) const {
  const double x0 = std::min(a.x, b.x), x1 = std::max(a.x, b.x);
  const double y0 = std::min(a.y, b.y), y1 = std::max(a.y, b.y);
  const std::vector<Aabb2>& aabbs = scene_->static_aabbs;
  for (size_t k = 0; k < statics_.size(); ++k) {
    const Aabb2& bb = aabbs[k];
    if (bb.max.x < x0 || bb.min.x > x1 || bb.max.y < y0 || bb.min.y > y1) continue;
    if (segment_hits_box(a, b, statics_[k])) return false;
  }
  return true;
}

}  // namespace swarm

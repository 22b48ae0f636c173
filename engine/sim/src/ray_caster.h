// Exact planar IR ray casting and line-of-sight tests over the arena's boxes and the robots'
// circles, with uniform grids so that a robot only looks at what its rays can reach.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "box_index.h"
#include "ray_lanes.h"
#include "swarm/controller.h"
#include "swarm/epuck.h"
#include "swarm/geometry.h"
#include "uniform_grid.h"

namespace swarm {

class RayCaster {
 public:
  RayCaster(const std::vector<Box2>& statics, double robot_radius_m, double ir_range_m,
            Aabb2 bounds);

  // Indexes the robots at these positions (and, in a small swarm, lists each one's team-mates
  // within reach); call before cast_ir() in a step, whose `self` is then an index of these.
  void set_robots(const std::vector<Vec2>& centres);

  // Casts ps0..ps7 of robot `self` at `pose` (heading = (cos yaw, sin yaw)): the nearest hit
  // of each ray among the boxes and the other robots, or no hit within range.
  // (Not const: it reuses candidate buffers; one RayCaster serves one simulation thread.)
  void cast_ir(int self, const Pose2& pose, Vec2 heading, std::array<IrHit, kNumIr>& out);

  // True when no wall or obstacle crosses the segment a-b.
  bool line_of_sight(Vec2 a, Vec2 b) const;

  double ir_reach_m() const { return reach_m_; }

 private:
  std::vector<Box2> statics_;
  std::vector<Aabb2> static_aabbs_;
  double radius_m_;
  double range_m_;
  double reach_m_;    // farthest point an IR ray can reach from the robot centre
  double reach2_m2_;  // max_square_within(reach_m_)
  double near2_m2_;   // a team-mate's centre within reach + radius: squared
  static constexpr size_t kGridMinRobots = 24;
  std::vector<Vec2> robots_;
  UniformGrid robot_grid_;
  bool use_grid_ = false;
  // static boxes near each cell (within reach of any centre in the cell)
  Aabb2 bounds_{};
  static constexpr double kStaticCell_m = 0.25;
  BoxIndex static_index_;
  CastKernel kernel_;                 // of the SIMD level in effect when the caster was made
  AimKernel aim_kernel_;              // (the same level)
  RayAim aim_;                        // the range; the pose set per cast
  RayLanes lanes_;                    // scratch for cast_ir
  std::vector<int> box_candidates_;   // scratch for cast_ir
  std::vector<int> mate_candidates_;  // scratch for cast_ir
  // without the grid: each robot's team-mates within reach (bit j: robot j), one test per pair
  std::vector<uint32_t> near_mask_;
};

}  // namespace swarm

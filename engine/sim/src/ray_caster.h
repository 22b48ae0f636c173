// Exact planar IR ray casting and line-of-sight tests over the arena's boxes and the robots'
// circles, with uniform grids so that a robot only looks at what its rays can reach.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "box_index.h"
#include "ray_lanes.h"
#include "swarm/controller.h"
#include "swarm/epuck.h"
#include "swarm/geometry.h"
#include "uniform_grid.h"

namespace swarm {

// What every RayCaster of one arena, robot body and IR range shares and only reads: the static
// boxes with their bounding boxes (line of sight) and the index of the boxes each cell's rays
// can reach. Built once (SimulationModel holds one); any number of casters on any threads share it.
struct IrScene {
  IrScene(const std::vector<Box2>& statics, double robot_radius_m, double ir_range_m, Aabb2 bounds);

  static constexpr double kStaticCell_m = 0.25;
  std::vector<Box2> statics;
  std::vector<Aabb2> static_aabbs;
  double radius_m;
  double range_m;
  double reach_m;    // farthest point an IR ray can reach from the robot centre
  double reach2_m2;  // max_square_within(reach_m)
  double near2_m2;   // a team-mate's centre within reach + radius: squared
  Aabb2 bounds;
  BoxIndex static_index;  // static boxes near each cell (within reach of any centre in the cell)
};

class RayCaster {
 public:
  // A caster in a scene that any number of casters share.
  explicit RayCaster(std::shared_ptr<const IrScene> scene);
  // ...and in a scene of its own.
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

  double ir_reach_m() const { return scene_->reach_m; }

 private:
  std::shared_ptr<const IrScene> scene_;
  // (the scene's, read every cast)
  const std::vector<Box2>& statics_;
  const double radius_m_;
  const double range_m_;
  const double reach_m_;
  const double reach2_m2_;
  const double near2_m2_;
  const BoxIndex& static_index_;
  static constexpr size_t kGridMinRobots = 24;
  std::vector<Vec2> robots_;
  UniformGrid robot_grid_;
  bool use_grid_ = false;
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

// The frontier-exploration baselines: multi-robot frontier exploration after Yamauchi (1998),
// as ROS explore_lite does it, on the swarm's shared map. Each robot knows its own pose (its
// localisation's) and of its team-mates what their R&B messages tell: where each is (range and
// bearing) and the goal it announced (in the message's payload, heard the next step), subject to
// the R&B model's range, occlusion and loss; a team-mate is counted while heard within memory_s.
// The upper anchor an evolved reactive swarm is measured against.
//
// Each robot, when it needs a goal:
// 1. reads the shared map into a planning grid of cell_m cells: occupied where any map cell is
//    occupied, free where at least half its map cells are known free, else unknown; occupied
//    cells are inflated by the robot's radius (a free cell beside an occupied one is not
//    traversable);
// 2. finds the frontiers (free cells with an unknown 4-neighbour), clustered 8-connected;
//    clusters below min_frontier_cells are ignored; a cluster's goal is its cell nearest its
//    centroid, moved up to goal_beyond_cells on into the unknown it faces (the IR sees 7 cm:
//    floor is explored by driving over it);
// 3. runs one Dijkstra search from its cell over traversable cells, unknown ones at twice the
//    cost, as move_base plans with allow_unknown (A* with a zero heuristic: one search costs
//    every candidate) and takes the cluster of least cost, path length minus
//    gain_per_cell_m per frontier cell, that no team-mate has claimed (a goal within
//    claim_radius_m of a goal a team-mate announced);
// 4. follows the path by pure pursuit (a look-ahead point lookahead_m along it), with the
//    Braitenberg baseline's IR avoidance taking over when something is close ahead;
// 5. replans when the goal is reached, when it is no longer a frontier or no longer reachable,
//    every replan_s, and when it made no progress for stuck_s (the goal is then blacklisted
//    for this robot, as explore_lite blacklists frontiers it cannot reach).
// frontier_connected takes only goals within link_fraction x the R&B range of a team-mate's
// position, in line of sight on the planning grid; with none it holds still as a relay, and a
// robot out of range of every team-mate plans back toward where it last heard the nearest one.
#pragma once

#include <memory>
#include <vector>

#include "swarm/controller.h"
#include "swarm/geometry.h"
#include "swarm/mapping.h"

namespace swarm {

struct FrontierParams {
  double cell_m = 0.08;
  int min_frontier_cells = 2;
  double gain_per_cell_m = 0.02;
  int goal_beyond_cells = 3;  // the goal lies this many cells past the frontier, into the unknown
  double claim_radius_m = 0.25;
  double lookahead_m = 0.12;
  double goal_reached_m = 0.06;
  double speed_fraction = 0.8;
  double replan_s = 5.0;
  double stuck_s = 6.0;
  double memory_s = 1.0;  // a team-mate's position and goal count this long after it was heard
  bool keep_connected = false;
  double link_fraction = 0.8;
  BraitenbergParams avoid;
};

class FrontierController final : public Controller {
 public:
  FrontierController(const EpuckParams& epuck, double rab_range_m, double control_period_s,
                     FrontierParams params = {});
  FrontierController(const FrontierController& other);  // (its planner's copy)
  FrontierController& operator=(const FrontierController&) = delete;
  ~FrontierController() override;
  WheelCommand act(const SensorFrame& frame) override;
  uint64_t broadcast() const override;  // the announced goal (the controller's payload bits)
  std::unique_ptr<Controller> clone() const override;

 private:
  struct Planner;
  WheelCommand follow(const SensorFrame& f, const Pose2& pose);
  EpuckParams epuck_;
  double range_m_;
  double dt_s_;
  FrontierParams p_;
  BraitenbergController avoid_;
  ValuePtr<Planner> planner_;
};

// The goal a frontier robot announced in its R&B payload (NaN when none), on the shared map whose
// geometry is `map` (for tests and tools: the team-mates decode it so).
Vec2 announced_goal(uint64_t payload, const OccupancyGrid& map);

ControllerFactory frontier_controllers(const EpuckParams& epuck, double rab_range_m,
                                       double control_period_s, bool keep_connected);

}  // namespace swarm

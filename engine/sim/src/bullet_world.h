// Contact detection and resolution for a planar swarm, done by Bullet.
//
// Robots are Bullet spheres centred in the floor plane (z = 0): their cross-section there is the
// exact body circle. Walls and obstacles are Bullet boxes with zero margin, so Bullet's sphere-box
// algorithm reports exact depths. Robots are driven kinematically; after they move, Bullet detects
// every contact and the robots are projected out along Bullet's contact normals (Gauss-Seidel,
// robot pairs share the correction), re-detecting until the deepest contact is within tolerance.
// Only the normal component is removed, so robots slide along walls. Bullet headers stay in the
// .cc file.
#pragma once

#include <memory>
#include <vector>

#include "swarm/geometry.h"

namespace swarm {

struct Contact {
  int a = 0;             // robot index
  int b = 0;             // robot index (> a), or num_robots + static box index
  Vec2 normal;           // unit, pointing from b towards a
  double depth_m = 0.0;  // > 0
};

struct ProjectionResult {
  int iterations = 0;        // detection passes used
  bool converged = true;     // deepest contact <= tolerance at the end
  double max_depth_m = 0.0;  // deepest contact left
};

class BulletWorld {
 public:
  BulletWorld(const std::vector<Box2>& statics, int robots, double robot_radius_m, Aabb2 bounds);
  ~BulletWorld();
  BulletWorld(const BulletWorld&) = delete;
  BulletWorld& operator=(const BulletWorld&) = delete;

  int num_robots() const;

  // Every overlapping pair at the given robot positions, sorted by (a, b).
  void detect(const std::vector<Vec2>& positions, std::vector<Contact>& out);

  // Moves robots out of contacts until the deepest is <= tolerance_m or the pass cap is hit.
  // `first` (optional) receives the contacts of the first pass, before any correction.
  ProjectionResult resolve(std::vector<Vec2>& positions, double tolerance_m, int max_passes,
                           std::vector<Contact>* first);

  // Whether resolve() may leave out a detection pass that could only confirm its last moves
  // (on by default; off runs every pass in Bullet, for tests that compare the two).
  void set_confirm_by_geometry(bool on);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarm

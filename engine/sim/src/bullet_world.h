// Contact detection and resolution for a planar swarm, done by Bullet.
//
// Robots are Bullet spheres centred in the floor plane (z = 0): their cross-section there is the
// exact body circle. Walls and obstacles are Bullet boxes with zero margin, so Bullet's sphere-box
// algorithm reports exact depths. Robots are driven kinematically; after they move, our own
// broadphase lists the pairs within a hair of touching (exact geometry, a box index), Bullet's
// collision algorithms decide each pair's contact, and the robots are projected out along
// Bullet's contact normals (Gauss-Seidel, robot pairs share the correction), re-detecting until
// the deepest contact is within tolerance.
// Only the normal component is removed, so robots slide along walls. Bullet headers stay in the
// .cc file.
#pragma once

#include <memory>
#include <vector>

#include "box_index.h"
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

class BulletWorld;

// What every BulletWorld of one arena and robot body shares and only reads: the static boxes,
// their index for the near test, and Bullet's box shapes (a collision query only reads a
// shape). Built once (SimulationModel holds one); any number of worlds on any threads share it.
class ContactScene {
 public:
  ContactScene(const std::vector<Box2>& statics, double robot_radius_m, Aabb2 bounds);
  ~ContactScene();
  ContactScene(const ContactScene&) = delete;
  ContactScene& operator=(const ContactScene&) = delete;

 private:
  friend class BulletWorld;
  struct Shapes;                                // Bullet's, one per box (bullet_world.cc)
  static constexpr double kNearSlack_m = 1e-7;  // far beyond Bullet's rounding
  static constexpr double kNearCell_m = 0.1;    // of the static index
  std::vector<Box2> statics_;
  double radius_m_;
  Aabb2 bounds_;
  BoxIndex near_statics_;     // boxes near each cell; a centre outside it counts as near
  double near_reach2_ = 0.0;  // max_square_within(radius + kNearSlack_m)
  std::unique_ptr<Shapes> shapes_;
};

class BulletWorld {
 public:
  // A world of `robots` robots in a scene that any number of worlds share.
  BulletWorld(std::shared_ptr<const ContactScene> scene, int robots);
  // ...and in a scene of its own.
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

#include "enki/enki_world.h"

#ifdef SWARM_HAVE_ENKI

#include <algorithm>
#include <cmath>

namespace swarm::cli {

namespace {
constexpr double kCm = 100.0;
double deg(double d) {
  return d * M_PI / 180.0;
}
}  // namespace

EnkiWorld::EnkiWorld(const ArenaSpec& arena, const std::vector<Pose2>& start, unsigned seed)
    : x0_m_(arena.x_min_m), y0_m_(arena.y_min_m), robots_(start.size()) {
  world_ = std::make_unique<Enki::World>((arena.x_max_m - arena.x_min_m) * kCm,
                                         (arena.y_max_m - arena.y_min_m) * kCm);
  world_->setRandomSeed(seed);
  for (const ObstacleSpec& o : arena.obstacles) {
    auto* box = new Enki::PhysicalObject;
    box->setRectangular(o.size_m.x * kCm, o.size_m.y * kCm, 10.0, -1.0);  // static
    box->pos = Enki::Point((o.center_m.x - x0_m_) * kCm, (o.center_m.y - y0_m_) * kCm);
    box->angle = o.rotation_rad;
    world_->addObject(box);
  }
  // Enki's e-puck sensor layout (EPuck.cpp): position (cm), orientation; its response (above)
  // and noise sd 10
  const double pos[8][2] = {{3.35, -1.05}, {2.3, -2.6}, {0.0, -3.3}, {-3.0, -1.8},
                            {-3.0, 1.8},   {0.0, 3.3},  {2.3, 2.6},  {3.35, 1.05}};
  const double dir[8] = {-18, -45, -90, -142, 142, 90, 45, 18};
  for (size_t i = 0; i < start.size(); ++i) {
    Robot& r = robots_[i];
    r.body = new Enki::EPuck(Enki::EPuck::CAPABILITY_NONE);
    for (int k = 0; k < kNumIr; ++k) {
      r.ir.push_back(std::make_unique<ResettingIrSensor>(r.body, Enki::Vector(pos[k][0], pos[k][1]),
                                                         2.5, deg(dir[k]), kEnkiIrRange_m * kCm,
                                                         kEnkiIrMax, kEnkiIrX0_cm, kEnkiIrC, 10));
      r.body->addLocalInteraction(r.ir.back().get());
    }
    r.body->pos = Enki::Point((start[i].x_m - x0_m_) * kCm, (start[i].y_m - y0_m_) * kCm);
    r.body->angle = start[i].yaw_rad;
    world_->addObject(r.body);
  }
}

void EnkiWorld::set_command(int robot, const WheelCommand& c, double wheel_radius_m) {
  robots_[robot].body->leftSpeed = c.left_rad_s * wheel_radius_m * kCm;
  robots_[robot].body->rightSpeed = c.right_rad_s * wheel_radius_m * kCm;
}

void EnkiWorld::step(double dt_s) {
  world_->step(dt_s, 1);
}

Pose2 EnkiWorld::pose(int robot) const {
  const Enki::EPuck& b = *robots_[robot].body;
  return {b.pos.x / kCm + x0_m_, b.pos.y / kCm + y0_m_, wrap_angle(b.angle)};
}

double EnkiWorld::ir_distance_m(int robot, int k) const {
  // Enki's own inverse (IRSensor.h: F-1(v) = x0 + sqrt((x0^2 - c)(1 - m/v))), with its ends
  // made explicit: its getDist() is NaN both above m (nearer than x0) and below 0 (noise, far)
  const double v = robots_[robot].ir[k]->getValue();
  const double m = kEnkiIrMax, x0 = kEnkiIrX0_cm, c = kEnkiIrC;
  if (!(v > 0.0)) return kEnkiIrRange_m;
  if (v >= m) return 0.0;
  const double d_cm = x0 + std::sqrt((x0 * x0 - c) * (1.0 - m / v));
  return std::clamp(d_cm / kCm, 0.0, kEnkiIrRange_m);
}

}  // namespace swarm::cli

#endif

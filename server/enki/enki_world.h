// An arena and its e-pucks in Enki (Debian's libenki-dev): the outer walls as Enki's world
// walls, the obstacles as static boxes, one IR-only e-puck per start pose with Enki's own sensor
// model (EPuck.cpp's layout and response). Built only with Enki (SWARM_HAVE_ENKI).
#pragma once

#ifdef SWARM_HAVE_ENKI

#include <enki/PhysicalEngine.h>
#include <enki/robots/e-puck/EPuck.h>

#include <array>
#include <memory>
#include <vector>

#include "swarm/arena.h"
#include "swarm/controller.h"
#include "swarm/epuck.h"
#include "swarm/geometry.h"

namespace swarm::cli {

// Enki's e-puck IR response (EPuck.cpp): maximum m, position of the maximum x0 and shape c (cm),
// range; ir_distance_m() inverts it with the same numbers
constexpr double kEnkiIrMax = 3731.0;
constexpr double kEnkiIrX0_cm = 0.3;
constexpr double kEnkiIrC = 0.7;
constexpr double kEnkiIrRange_m = 0.12;

// Debian's Enki 1.6.99 never clears a sensor's ray values between steps (IRSensor::init fills
// the empty range [end, end), fixed upstream as [begin, end)): a ray that once saw an obstacle
// keeps reading it, so Braitenberg robots dodge ghosts and crawl at erratic speeds. This
// sensor is Enki's own with that one reset done right; everything else is Debian's library.
class ResettingIrSensor final : public Enki::IRSensor {
 public:
  using Enki::IRSensor::IRSensor;
  void init(double dt, Enki::World* w) override {
    Enki::IRSensor::init(dt, w);
    std::fill(rayValues.begin(), rayValues.end(), 0.0);
  }
};

class EnkiWorld {
 public:
  EnkiWorld(const ArenaSpec& arena, const std::vector<Pose2>& start, unsigned seed = 1);
  int robots() const { return static_cast<int>(robots_.size()); }
  // wheel speeds for the next step (Enki clips them to its e-puck's 12.8 cm/s)
  void set_command(int robot, const WheelCommand& c, double wheel_radius_m);
  void step(double dt_s);
  Pose2 pose(int robot) const;  // in our world frame (m)
  // after a step: sensor k's response (0..3731) and the distance Enki infers from it (m, at
  // most its 12 cm range)
  double ir_value(int robot, int k) const { return robots_[robot].ir[k]->getValue(); }
  // that response on our raw scale (x 4095 / 3731), not clipped
  double ir_scaled(int robot, int k) const { return ir_value(robot, k) / kEnkiIrMax * kIrMaxValue; }
  double ir_distance_m(int robot, int k) const;

 private:
  struct Robot {
    Enki::EPuck* body = nullptr;  // owned by the world
    std::vector<std::unique_ptr<ResettingIrSensor>> ir;
  };
  double x0_m_, y0_m_;
  // the sensors outlive the world, which deletes the robots: robots_ is declared first
  std::vector<Robot> robots_;
  std::unique_ptr<Enki::World> world_;
};

}  // namespace swarm::cli

#endif

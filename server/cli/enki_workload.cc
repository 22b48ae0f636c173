#include "cli/enki_workload.h"

#include <stdexcept>

#ifdef SWARM_HAVE_ENKI
#include <enki/PhysicalEngine.h>
#include <enki/robots/e-puck/EPuck.h>

#include <cmath>
#include <memory>

#include "cli/timed_steps.h"
#include "swarm/controller.h"
#include "swarm/epuck.h"
#endif

namespace swarm::cli {

#ifndef SWARM_HAVE_ENKI

bool enki_available() {
  return false;
}

EnkiRun run_enki(const ArenaSpec&, const std::vector<Pose2>&, double, int64_t) {
  throw std::runtime_error("this swarmmap was built without Enki (libenki-dev)");
}

#else

namespace {

constexpr double kCm = 100.0;
constexpr double kEnkiIrMax = 3731.0;  // Enki's e-puck IR response maximum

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

double deg(double d) {
  return d * M_PI / 180.0;
}

struct Robot {
  Enki::EPuck* body = nullptr;  // owned by the world
  std::vector<std::unique_ptr<ResettingIrSensor> > ir;
  BraitenbergController brain{EpuckParams{}};
  Enki::Point last;
};

}  // namespace

bool enki_available() {
  return true;
}

EnkiRun run_enki(const ArenaSpec& arena, const std::vector<Pose2>& start, double seconds,
                 int64_t steps) {
  const double w_cm = (arena.x_max_m - arena.x_min_m) * kCm;
  const double h_cm = (arena.y_max_m - arena.y_min_m) * kCm;
  // sensors outlive the world, which deletes the robots
  std::vector<Robot> robots(start.size());
  Enki::World world(w_cm, h_cm);
  world.setRandomSeed(1);
  for (const ObstacleSpec& o : arena.obstacles) {
    auto* box = new Enki::PhysicalObject;
    box->setRectangular(o.size_m.x * kCm, o.size_m.y * kCm, 10.0, -1.0);  // static
    box->pos =
        Enki::Point((o.center_m.x - arena.x_min_m) * kCm, (o.center_m.y - arena.y_min_m) * kCm);
    box->angle = o.rotation_rad;
    world.addObject(box);
  }
  // Enki's e-puck sensor layout (EPuck.cpp): position (cm), orientation, range 12 cm, m 3731,
  // x0 0.3, c 0.7, noise sd 10
  const double pos[8][2] = {{3.35, -1.05}, {2.3, -2.6}, {0.0, -3.3}, {-3.0, -1.8},
                            {-3.0, 1.8},   {0.0, 3.3},  {2.3, 2.6},  {3.35, 1.05}};
  const double dir[8] = {-18, -45, -90, -142, 142, 90, 45, 18};
  for (size_t i = 0; i < start.size(); ++i) {
    Robot& r = robots[i];
    r.body = new Enki::EPuck(Enki::EPuck::CAPABILITY_NONE);
    for (int k = 0; k < 8; ++k) {
      r.ir.push_back(std::make_unique<ResettingIrSensor>(r.body, Enki::Vector(pos[k][0], pos[k][1]),
                                                         2.5, deg(dir[k]), 12, kEnkiIrMax, 0.3, 0.7,
                                                         10));
      r.body->addLocalInteraction(r.ir.back().get());
    }
    r.body->pos =
        Enki::Point((start[i].x_m - arena.x_min_m) * kCm, (start[i].y_m - arena.y_min_m) * kCm);
    r.body->angle = start[i].yaw_rad;
    r.last = r.body->pos;
    world.addObject(r.body);
  }
  const double wheel_cm = EpuckParams{}.wheel_radius_m * kCm;
  SensorFrame frame;
  double path_cm = 0.0;
  auto step = [&] {
    for (Robot& r : robots) {
      for (int k = 0; k < 8; ++k) frame.ir_raw[k] = r.ir[k]->getValue() / kEnkiIrMax * kIrMaxValue;
      const WheelCommand c = r.brain.act(frame);
      r.body->leftSpeed = c.left_rad_s * wheel_cm;
      r.body->rightSpeed = c.right_rad_s * wheel_cm;
    }
    world.step(0.1, 1);
    for (Robot& r : robots) {
      path_cm += (r.body->pos - r.last).norm();
      r.last = r.body->pos;
    }
  };
  for (int k = 0; k < 20; ++k) step();  // warm-up, as for ours
  path_cm = 0.0;
  const TimedSteps timed = run_timed(seconds, steps, [&](int64_t n) {
    for (int64_t k = 0; k < n; ++k) step();
  });
  const int64_t done = timed.steps;
  const double elapsed = timed.seconds;
  EnkiRun out;
  out.steps = done;
  out.robot_steps_per_s = static_cast<double>(start.size()) * done / elapsed;
  out.mean_speed_m_s = path_cm / kCm / (static_cast<double>(start.size()) * done * 0.1);
  out.rays_per_robot_step = 8 * 3;
  return out;
}

#endif

}  // namespace swarm::cli

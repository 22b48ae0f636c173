// Tests for engine/sim/src/localisation.cc and its use in the simulation: beliefs against the
// truth (exact odometry tracks it, a pushed wall does not), the EKF's prediction against Monte
// Carlo and its correction against geometry, what reads the beliefs (the view, the mapper),
// and the cooperative estimator against odometry alone.
#include "swarm/localisation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "swarm/arena.h"
#include "swarm/controller.h"
#include "swarm/mapping.h"
#include "swarm/simulation.h"
#include "test_util.h"

namespace swarm {
namespace {

using testing::open_room;
using testing::quiet_spec;

std::unique_ptr<Simulation> make(const SimulationSpec& spec, const ControllerFactory& c) {
  auto sim = Simulation::create(spec, c);
  EXPECT_TRUE(sim.ok()) << (sim.ok() ? "" : to_string(sim.problems.front()));
  return std::move(sim.value);
}

OdometryParams exact_odometry() {
  OdometryParams p = kEpuckOdometry;
  p.wheel_radius_error_sd = p.axle_error_sd = p.slip_sd = 0.0;
  return p;
}

TEST(Localisation, GroundTruthBelievesTheTruthItself) {
  auto sim = make(quiet_spec(open_room(), {{0.0, 0.0, 0.0}}), constant_controllers({3.0, 2.0}));
  sim->run(50);
  // the same vectors, not copies: nothing is computed under ground truth
  EXPECT_EQ(&sim->believed_poses(), &sim->poses());
  EXPECT_EQ(&sim->believed_sensed_poses(), &sim->sensed_poses());
  EXPECT_EQ(sim->pose_error().mean_m, 0.0);
}

TEST(Localisation, ExactOdometryTracksAnArcWithoutContacts) {
  // a wide circle in an empty room: the counts lose at most a step's fraction per wheel
  SimulationSpec spec = quiet_spec(open_room(1.5), {{0.0, -0.6, 0.0}});
  spec.localisation.mode = Localisation::kOdometry;
  spec.localisation.odometry = exact_odometry();
  auto sim = make(spec, constant_controllers({4.0, 4.6}));
  sim->run(600);
  ASSERT_EQ(sim->robot_stats()[0].contact_steps, 0);
  EXPECT_LT(sim->pose_error().final_m, 1e-3);
  EXPECT_LT(sim->pose_error().final_yaw_rad, 1e-2);
  EXPECT_GT(sim->odometry()[0].left_steps(), 1000);
}

TEST(Localisation, CalibrationErrorsMakeTheBeliefDrift) {
  SimulationSpec spec = quiet_spec(open_room(1.5), {{0.0, -0.6, 0.0}});
  spec.localisation.mode = Localisation::kOdometry;  // the e-puck's default errors
  spec.seed = 5;
  auto sim = make(spec, constant_controllers({4.0, 4.6}));
  sim->run(600);
  EXPECT_GT(sim->pose_error().final_m, 0.01);
  EXPECT_GT(sim->pose_error().mean_m, 0.0);
}

TEST(Localisation, ARobotPushingAWallBelievesItMoves) {
  // facing the wall at x = 0.3, 1 cm away: the body stops, the wheels and their counts go on
  const double r = EpuckParams{}.body_radius_m;
  SimulationSpec spec = quiet_spec(open_room(0.3), {{0.3 - r - 0.01, 0.0, 0.0}});
  spec.localisation.mode = Localisation::kOdometry;
  spec.localisation.odometry = exact_odometry();
  auto sim = make(spec, constant_controllers({5.0, 5.0}));
  sim->run(20);  // 2 s at 0.1 m/s
  EXPECT_NEAR(sim->poses()[0].x_m, 0.3 - r, 1e-3);
  EXPECT_NEAR(sim->believed_poses()[0].x_m, 0.3 - r - 0.01 + 20 * 0.1 * 5.0 * 0.0205, 1e-3);
}

TEST(Localisation, TheViewAndTheMapperUseTheBeliefs) {
  // one robot whose believed radii are off by about 20%: its believed path leaves the true one
  SimulationSpec spec = quiet_spec(open_room(1.5), {{-1.0, -1.0, 0.0}});
  spec.localisation.mode = Localisation::kOdometry;
  spec.localisation.odometry = exact_odometry();
  spec.localisation.odometry.wheel_radius_error_sd = 0.2;
  spec.seed = 2;
  struct Recorder final : Controller {
    std::vector<Pose2>* seen;
    WheelCommand act(const SensorFrame& f) override {
      seen->push_back(f.pose);
      return {5.0, 5.0};
    }
    std::unique_ptr<Controller> clone() const override { return std::make_unique<Recorder>(*this); }
  };
  std::vector<Pose2> seen;
  auto sim = make(spec, [&](int, uint64_t) {
    auto c = std::make_unique<Recorder>();
    c->seen = &seen;
    return c;
  });
  SharedMapper mapper(spec.arena, MappingParams{}, spec.epuck, spec.ir);
  sim->add_observer(&mapper);
  sim->run(40);
  ASSERT_EQ(seen.size(), 40u);
  EXPECT_EQ(seen.back(), sim->believed_sensed_poses()[0]);
  const Pose2 truth = sim->poses()[0], belief = sim->believed_poses()[0];
  ASSERT_GT(length(truth.position() - belief.position()), 0.05);
  // the footprint is marked where the robot believes it is, not where it is
  const OccupancyGrid& g = mapper.grid();
  EXPECT_EQ(g.visited[g.index(g.cell_x(belief.x_m), g.cell_y(belief.y_m))], 1);
  EXPECT_EQ(g.visited[g.index(g.cell_x(truth.x_m), g.cell_y(truth.y_m))], 0);
}

TEST(Localisation, PredictionMatchesMonteCarlo) {
  // one step's covariance from a known state: the linearisation against 200,000 samples of the
  // wheels' noise (large travel, so that the arc's curvature matters)
  CooperativeParams p;
  p.wheel_travel_sd = 0.1;
  p.wheel_travel_floor_m = 0.0;
  const double left = 0.02, right = 0.03, axle = 0.053, yaw = 0.7;
  std::array<double, 9> cov{};
  propagate_covariance(cov, yaw, left, right, axle, p);
  Rng rng(9);
  double m[3] = {0, 0, 0}, s[3][3] = {};
  const int n = 200000;
  std::vector<std::array<double, 3>> xs(n);
  for (auto& x : xs) {
    const double l = left * (1.0 + p.wheel_travel_sd * rng.normal());
    const double r = right * (1.0 + p.wheel_travel_sd * rng.normal());
    const double ds = 0.5 * (l + r), dth = (r - l) / axle;
    x = {ds * std::cos(yaw + 0.5 * dth), ds * std::sin(yaw + 0.5 * dth), dth};
    for (int k = 0; k < 3; ++k) m[k] += x[k] / n;
  }
  for (const auto& x : xs)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) s[a][b] += (x[a] - m[a]) * (x[b] - m[b]) / (n - 1);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      EXPECT_NEAR(cov[3 * a + b], s[a][b], 0.03 * std::sqrt(s[a][a] * s[b][b]))
          << "entry " << a << ", " << b;
  EXPECT_EQ(cov[1], cov[3]);  // symmetric
}

TEST(Localisation, CorrectionMovesTheBeliefTowardTheMeasurement) {
  CooperativeParams p;
  p.range_sd_m = 0.01;
  p.bearing_sd_rad = 0.01;
  // the receiver believes itself at the origin facing +x; a certain team-mate at (1, 0) is
  // measured 0.9 m away, straight ahead: the receiver is nearer to it than it believes
  PoseBelief me{{0.0, 0.0, 0.0}, {0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.01}};
  const PoseBelief mate{{1.0, 0.0, 0.0}, {}};
  ASSERT_TRUE(correct_belief(me, mate, 0.9, 0.0, p));
  EXPECT_GT(me.pose.x_m, 0.08);
  EXPECT_LT(me.pose.x_m, 0.1);
  EXPECT_NEAR(me.pose.y_m, 0.0, 1e-12);
  EXPECT_LT(me.cov[0], 0.01 * 0.02);  // the range pins x
  // the bearing (about -y - yaw here) pins their sum: both shrink, and they become
  // anti-correlated
  EXPECT_LT(me.cov[4], 0.01);
  EXPECT_LT(me.cov[8], 0.01);
  EXPECT_LT(me.cov[5], 0.0);
  EXPECT_EQ(me.cov[5], me.cov[7]);
  // a bearing 0.1 rad to the left means the robot faces 0.1 rad to the right of the
  // team-mate (the position being uncertain too, the heading takes part of it)
  PoseBelief turned{{0.0, 0.0, 0.0}, {1e-6, 0, 0, 0, 1e-6, 0, 0, 0, 0.01}};
  ASSERT_TRUE(correct_belief(turned, mate, 1.0, 0.1, p));
  EXPECT_NEAR(turned.pose.yaw_rad, -0.1, 0.002);
  // a gate rejects a message far outside the belief's uncertainty, and changes nothing
  p.gate_chi2 = 9.21;
  PoseBelief gated = me;
  EXPECT_FALSE(correct_belief(gated, mate, 0.5, 0.0, p));
  EXPECT_EQ(gated.pose, me.pose);
}

double mean_pose_error(Localisation mode, uint64_t seed) {
  RoomsParams rooms;
  rooms.seed = 90210;
  SimulationSpec spec;
  spec.arena = generate_rooms(rooms, 0);
  spec.rab.enabled = true;
  spec.rab.range_m = 0.6;
  spec.localisation.mode = mode;
  spec.seed = seed;
  auto sim = make(spec, baseline_controllers("cohesive", spec.epuck, 0.6, 4, 0.1));
  sim->run(1000);
  EXPECT_FALSE(sim->health().failed());
  return sim->pose_error().mean_m;
}

TEST(Localisation, RangeAndBearingCorrectionsBeatOdometryAlone) {
  // a cohesive swarm of 4 on 8 paired seeds: bearings to team-mates pin each robot's heading,
  // the error odometry accumulates fastest
  double odo = 0.0, rab = 0.0;
  int wins = 0;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    const double a = mean_pose_error(Localisation::kOdometry, seed);
    const double b = mean_pose_error(Localisation::kOdometryRab, seed);
    odo += a / 8;
    rab += b / 8;
    wins += b < a;
  }
  EXPECT_GE(wins, 7);
  EXPECT_LT(rab, 0.5 * odo) << "odometry " << odo << " m, with R&B " << rab << " m";
}

TEST(Localisation, BeliefsAreReproducibleFromTheSeed) {
  EXPECT_EQ(mean_pose_error(Localisation::kOdometryRab, 3),
            mean_pose_error(Localisation::kOdometryRab, 3));
  EXPECT_NE(mean_pose_error(Localisation::kOdometryRab, 3),
            mean_pose_error(Localisation::kOdometryRab, 4));
}

TEST(Localisation, ValidateNamesEachField) {
  SimulationSpec spec = quiet_spec(open_room(), {{0.0, 0.0, 0.0}});
  spec.localisation.mode = Localisation::kOdometryRab;
  spec.rab.enabled = false;
  spec.localisation.odometry.slip_sd = -1.0;
  spec.localisation.cooperative.range_sd_m = 0.0;
  std::vector<std::string> paths;
  for (const Problem& p : validate(spec)) paths.push_back(p.path);
  EXPECT_EQ(paths,
            (std::vector<std::string>{"localisation.odometry.slip_sd",
                                      "localisation.cooperative.range_sd_m", "localisation.mode"}));
  Localisation mode;
  EXPECT_TRUE(parse_localisation_name("odometry_rab", mode));
  EXPECT_EQ(mode, Localisation::kOdometryRab);
  EXPECT_FALSE(parse_localisation_name("gps", mode));
  EXPECT_STREQ(localisation_name(Localisation::kGroundTruth), "ground_truth");
}

}  // namespace
}  // namespace swarm

// Where the robots believe they are: wheel odometry and the localisation modes.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "swarm/base.h"
#include "swarm/controller.h"
#include "swarm/epuck.h"
#include "swarm/geometry.h"
#include "swarm/rng.h"

namespace swarm {

// ---------------------------------------------------------------------------------------------
// Dead reckoning from the e-puck's wheel step counts (issue 24, localisation: the first part).
//
// The e-puck's wheels are driven by steppers: 20 steps per motor turn through a 50:1 gearbox,
// 1000 steps per wheel turn (e-puck.org "Mechanics"; Webots' PositionSensor resolution
// 2 pi / 1000). The firmware counts the steps it issues, so a robot knows its wheels' rotation
// to one step (0.128 mm of travel) and integrates its pose from the counts with the wheel radius
// and axle length it believes in. What makes the estimate drift, modelled here:
// - each robot's real wheel radius and axle length differ from the nominal ones it integrates
//   with (tyre wear, assembly: a fixed relative error per robot, drawn once);
// - the wheels slip on the floor: each step's travel differs from what the wheel turned by a
//   relative Gaussian error per wheel and step;
// - the counts are whole steps (the fraction carries over to the next control step).

struct OdometryParams {
  int steps_per_turn = 1000;           // e-puck stepper: 20 steps x 50:1 gearbox
  double wheel_radius_error_sd = 0.0;  // relative, per wheel and robot (0.01 = 1%)
  double axle_error_sd = 0.0;          // relative, per robot
  double slip_sd = 0.0;                // relative, per wheel and control step

  // what validate() accepts (each of the three error sds)
  static constexpr Range kStepsPerTurnRange = closed(1, 1000000);
  static constexpr Range kErrorSdRange = closed(0, 0.2);
};

Problems validate(const OdometryParams& p);

// One robot's odometry: fed each control step with how far its wheels turned to move it as the
// simulation did, it counts the steps (after slip) and integrates its estimate with the geometry
// it believes.
class Odometry {
 public:
  // `errors` draws the robot's calibration errors (once, here).
  Odometry(const Pose2& start, const EpuckParams& model, const OdometryParams& params, Rng& errors);

  // The wheels turned by these angles (rad, + = forward) in one control step; `slip` draws
  // this step's slip.
  void step(double left_rad, double right_rad, Rng& slip);

  const Pose2& pose() const { return pose_; }  // the estimate
  // A correction from outside (the cooperative estimator): integration goes on from `pose`.
  void set_pose(const Pose2& pose) { pose_ = pose; }
  // The last step's counted travel of each wheel, in believed metres (+ = forward).
  double last_left_m() const { return last_left_m_; }
  double last_right_m() const { return last_right_m_; }
  int64_t left_steps() const { return left_steps_; }
  int64_t right_steps() const { return right_steps_; }
  // The geometry the robot integrates with (the nominal one times its calibration errors).
  double believed_left_radius_m() const { return left_radius_m_; }
  double believed_right_radius_m() const { return right_radius_m_; }
  double believed_axle_m() const { return axle_m_; }

 private:
  // counts whole steps of `travel_rad` on top of `fraction`, returns them
  int64_t count(double travel_rad, double& fraction) const;

  OdometryParams p_;
  double left_radius_m_, right_radius_m_, axle_m_;     // believed
  double left_fraction_ = 0.0, right_fraction_ = 0.0;  // steps not yet whole
  int64_t left_steps_ = 0, right_steps_ = 0;
  double last_left_m_ = 0.0, last_right_m_ = 0.0;
  Pose2 pose_;
};

// ---------------------------------------------------------------------------------------------
// Where a robot believes it is: ground truth (the report's choice), its own odometry, or its
// odometry corrected by R&B range and bearing to team-mates (a cooperative EKF, one per robot).
//
// The believed poses are what the shared mapper writes from and what each controller's frame
// carries (map inputs, planners); the true poses only move the bodies, cast the rays and score.
// docs/localisation.md gives the estimator's equations and the error parameters' sources.

enum class Localisation { kGroundTruth = 0, kOdometry = 1, kOdometryRab = 2 };
const char* localisation_name(Localisation mode);
// False (and `mode` untouched) for a name that is none of them.
bool parse_localisation_name(const std::string& name, Localisation& mode);
std::vector<std::string> localisation_names();

// What the cooperative estimator assumes about its errors (a robot cannot know its true ones).
struct CooperativeParams {
  // relative sd of each wheel's counted travel per control step: the process noise, covering
  // slip and the calibration errors the robot does not know (larger than slip alone)
  double wheel_travel_sd = 0.03;
  double wheel_travel_floor_m = 1e-4;  // sd added to every wheel's travel (a still robot drifts)
  double range_sd_m = 0.02;            // the R&B range noise (RabParams::range_noise_sd_m)
  double bearing_sd_rad = 0.0866;      // uniform in [-0.15, 0.15] rad: 0.15 / sqrt(3)
  // a message whose innovation's squared Mahalanobis distance exceeds this is rejected (9.21 is
  // chi2(2)'s 99%). Off by default: R&B has no outliers here, and a gate keeps a robot whose
  // odometry a contact threw off from ever being corrected (docs/localisation.md)
  double gate_chi2 = 1e6;

  static constexpr Range kWheelTravelSdRange = closed(0, 1);
  static constexpr Range kWheelTravelFloorRange = closed(0, 0.1);
  static constexpr Range kRangeSdRange = closed(1e-4, 10);
  static constexpr Range kBearingSdRange = closed(1e-4, kPi, "[1e-4, pi]");
  static constexpr Range kGateChi2Range = closed(0.1, 1e6, "[0.1, 1e6]");
};

// The e-puck's odometry errors (docs/localisation.md, "Error parameters", gives the sources).
constexpr OdometryParams kEpuckOdometry{1000, 0.005, 0.01, 0.02};

struct LocalisationParams {
  Localisation mode = Localisation::kGroundTruth;
  OdometryParams odometry = kEpuckOdometry;
  CooperativeParams cooperative;
};

Problems validate(const LocalisationParams& p);

// One robot's belief: its estimated pose and the covariance of (x, y, yaw), row-major.
struct PoseBelief {
  Pose2 pose;
  std::array<double, 9> cov{};
};

// The EKF's two steps, as free functions of a belief (no state beyond it).
// Prediction: the covariance after one control step whose counted wheel travel (believed
// metres, + = forward) moved the pose from heading `yaw_before_rad` along the arc, with the
// robot's believed axle (the pose itself is the odometry's: Odometry::step).
void propagate_covariance(std::array<double, 9>& cov, double yaw_before_rad, double left_m,
                          double right_m, double axle_m, const CooperativeParams& p);
// Correction by one R&B message: `range_m` and `bearing_rad` (in the receiver's frame) of a
// team-mate whose belief (as it broadcast it) is `sender`. The sender's position covariance is
// added to the measurement noise: the two beliefs' correlation is ignored (see the docs).
// False when the gate rejected the message (the belief is then unchanged).
bool correct_belief(PoseBelief& receiver, const PoseBelief& sender, double range_m,
                    double bearing_rad, const CooperativeParams& p);

// How far the beliefs are from the truth: the mean over robots and steps of the position error,
// and its mean over robots after the last step.
struct PoseError {
  double mean_m = 0.0;
  double final_m = 0.0;
  double final_yaw_rad = 0.0;  // mean absolute heading error after the last step
};

}  // namespace swarm

#include "swarm/localisation.h"

#include <Eigen/Dense>
#include <cmath>

#include "swarm/base.h"

namespace swarm {

namespace {
constexpr EnumName<Localisation> kNames[] = {{Localisation::kGroundTruth, "ground_truth"},
                                             {Localisation::kOdometry, "odometry"},
                                             {Localisation::kOdometryRab, "odometry_rab"}};

using Mat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
}  // namespace

const char* localisation_name(Localisation mode) {
  return name_of(kNames, mode);
}

bool parse_localisation_name(const std::string& name, Localisation& mode) {
  return value_of(kNames, name, mode);
}

std::vector<std::string> localisation_names() {
  return names_of(kNames);
}

Problems validate(const LocalisationParams& p) {
  Problems out;
  Problems odo = validate(p.odometry);
  prefix_paths(odo, "odometry");
  out.insert(out.end(), odo.begin(), odo.end());
  const CooperativeParams& c = p.cooperative;
  using C = CooperativeParams;
  check_in(out, "cooperative.wheel_travel_sd", c.wheel_travel_sd, C::kWheelTravelSdRange);
  check_in(out, "cooperative.wheel_travel_floor_m", c.wheel_travel_floor_m,
           C::kWheelTravelFloorRange);
  check_in(out, "cooperative.range_sd_m", c.range_sd_m, C::kRangeSdRange);
  check_in(out, "cooperative.bearing_sd_rad", c.bearing_sd_rad, C::kBearingSdRange);
  check_in(out, "cooperative.gate_chi2", c.gate_chi2, C::kGateChi2Range);
  return out;
}

void propagate_covariance(std::array<double, 9>& cov, double yaw_before_rad, double left_m,
                          double right_m, double axle_m, const CooperativeParams& p) {
  // the arc's midpoint model: x' = x + ds cos(phi), y' = y + ds sin(phi), yaw' = yaw + dth,
  // with ds = (l + r) / 2, dth = (r - l) / b and phi = yaw + dth / 2
  const double ds = 0.5 * (left_m + right_m);
  const double dth = (right_m - left_m) / axle_m;
  const double phi = yaw_before_rad + 0.5 * dth;
  const double c = std::cos(phi), s = std::sin(phi);
  Mat3 F = Mat3::Identity();
  F(0, 2) = -ds * s;
  F(1, 2) = ds * c;
  Eigen::Matrix<double, 3, 2> G;
  const double k = ds / (2.0 * axle_m);
  G << 0.5 * c + k * s, 0.5 * c - k * s,  //
      0.5 * s - k * c, 0.5 * s + k * c,   //
      -1.0 / axle_m, 1.0 / axle_m;
  const double sl = p.wheel_travel_sd * std::abs(left_m) + p.wheel_travel_floor_m;
  const double sr = p.wheel_travel_sd * std::abs(right_m) + p.wheel_travel_floor_m;
  const Eigen::Vector2d q(sl * sl, sr * sr);
  Eigen::Map<Mat3> P(cov.data());
  const Mat3 next = F * P * F.transpose() + G * q.asDiagonal() * G.transpose();
  P = 0.5 * (next + next.transpose());
}

bool correct_belief(PoseBelief& receiver, const PoseBelief& sender, double range_m,
                    double bearing_rad, const CooperativeParams& p) {
  const Pose2& xi = receiver.pose;
  const double dx = sender.pose.x_m - xi.x_m, dy = sender.pose.y_m - xi.y_m;
  const double q = dx * dx + dy * dy;
  if (!(q > 1e-12) || !std::isfinite(range_m) || !std::isfinite(bearing_rad)) return false;
  const double r = std::sqrt(q);
  // the predicted measurement and its Jacobians: in the receiver's (x, y, yaw) and in the
  // sender's position
  const Eigen::Vector2d innovation(range_m - r,
                                   wrap_angle(bearing_rad - (std::atan2(dy, dx) - xi.yaw_rad)));
  Eigen::Matrix<double, 2, 3> Hi;
  Hi << -dx / r, -dy / r, 0.0,  //
      dy / q, -dx / q, -1.0;
  Eigen::Matrix2d Hj;
  Hj << dx / r, dy / r,  //
      -dy / q, dx / q;
  const Eigen::Map<const Mat3> Pj(sender.cov.data());
  Eigen::Map<Mat3> P(receiver.cov.data());
  // the measurement's noise, the sender's uncertainty included
  Eigen::Matrix2d R = Hj * Pj.topLeftCorner<2, 2>() * Hj.transpose();
  R(0, 0) += p.range_sd_m * p.range_sd_m;
  R(1, 1) += p.bearing_sd_rad * p.bearing_sd_rad;
  const Eigen::Matrix2d S = Hi * P * Hi.transpose() + R;
  const Eigen::Matrix2d S_inv = S.inverse();
  const double d2 = innovation.dot(S_inv * innovation);
  if (!std::isfinite(d2) || d2 > p.gate_chi2) return false;
  const Eigen::Matrix<double, 3, 2> K = P * Hi.transpose() * S_inv;
  const Eigen::Vector3d dxv = K * innovation;
  receiver.pose.x_m += dxv(0);
  receiver.pose.y_m += dxv(1);
  receiver.pose.yaw_rad = wrap_angle(receiver.pose.yaw_rad + dxv(2));
  // Joseph's form: stays symmetric and positive semi-definite under rounding
  const Mat3 A = Mat3::Identity() - K * Hi;
  const Mat3 next = A * P * A.transpose() + K * R * K.transpose();
  P = 0.5 * (next + next.transpose());
  return true;
}

}  // namespace swarm

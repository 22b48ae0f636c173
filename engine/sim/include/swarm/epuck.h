// The e-puck robot model (numbers and sources in ../shared/docs/EPUCK.md, Part A).
//
// Robot frame: x forward, y to the left, origin at the wheel-axle centre on the floor.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "swarm/base.h"
#include "swarm/geometry.h"

namespace swarm {

struct EpuckParams {
  double body_radius_m = 0.037;         // Webots collision cylinder
  double wheel_radius_m = 0.0205;       // ARGoS / e-puck.org
  double axle_length_m = 0.053;         // wheel spacing, ARGoS / e-puck.org
  double max_wheel_speed_rad_s = 6.28;  // 1000 motor steps/s, one wheel turn per second
  double max_speed_m_s() const { return wheel_radius_m * max_wheel_speed_rad_s; }

  // what validate() accepts (the job file's schema and docs state the same ranges)
  static constexpr Range kBodyRadiusRange = closed(0.005, 0.5);
  static constexpr Range kWheelRadiusRange = closed(0.001, 0.5);
  static constexpr Range kAxleLengthRange = closed(0.001, 1);
  static constexpr Range kMaxWheelSpeedRange = closed(0, 100);
};

constexpr int kNumIr = 8;

// One IR proximity sensor: mounting point and ray direction in the robot frame.
struct IrMount {
  Vec2 position_m;
  double yaw_rad;
  Vec2 direction;  // (cos yaw, sin yaw), precomputed
};

// ps0..ps7 from the Webots E-puck.proto (numbered clockwise seen from above, ps0 front-right).
const std::array<IrMount, kNumIr>& epuck_ir_mounts();

constexpr double kIrMaxValue = 4095.0;  // 12-bit ADC

// One row of the Webots e-puck distance sensor lookup table.
struct IrTableRow {
  double distance_m;
  double value;              // raw reading, 0..4095
  double relative_noise_sd;  // standard deviation as a fraction of the value

  // each row's own (that distances rise and values fall row by row is a rule between rows)
  static constexpr Range kDistanceRange = closed(0, 0.5);
  static constexpr Range kValueRange = closed(0, kIrMaxValue);
  static constexpr Range kRelativeNoiseRange = closed(0, 1);
};

constexpr int kIrTableRows = 10;
const std::array<IrTableRow, kIrTableRows>& webots_ir_table();

constexpr double kIrRange_m = 0.07;  // last row of the table

// Noise-free response and relative noise at a distance (linear interpolation, clamped at both
// ends as WbLookupTable does: beyond the range the sensor still reads about 67).
struct IrResponse {
  double value;
  double relative_noise_sd;
};
IrResponse ir_response(double distance_m);

// The distance at which the noise-free table gives `raw` (the inverse of the table, which falls
// strictly with distance): 0 at or above 4095, kIrRange_m at or below the far end.
double ir_distance_from_raw(double raw);

// The same for another table (a robot's own, re-fitted from measured pairs by `swarmmap
// calibrate`): rows by strictly increasing distance from 0, readings strictly falling. Empty
// means Webots' table (the functions above, which these then equal).
using IrTable = std::vector<IrTableRow>;
IrResponse ir_response(const IrTable& table, double distance_m);
double ir_distance_from_raw(const IrTable& table, double raw);
// Problems of a table, paths "[k].distance_m" and so on ("" for the whole).
std::vector<std::pair<std::string, std::string>> ir_table_problems(const IrTable& table);

}  // namespace swarm

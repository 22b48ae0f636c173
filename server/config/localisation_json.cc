#include "config/localisation_json.h"

namespace swarm::config {

namespace {

json odometry_json(const OdometryParams& o) {
  return {{"steps_per_turn", o.steps_per_turn},
          {"wheel_radius_error_sd", o.wheel_radius_error_sd},
          {"axle_error_sd", o.axle_error_sd},
          {"slip_sd", o.slip_sd}};
}

json cooperative_json(const CooperativeParams& c) {
  return {{"wheel_travel_sd", c.wheel_travel_sd},
          {"wheel_travel_floor_m", c.wheel_travel_floor_m},
          {"range_sd_m", c.range_sd_m},
          {"bearing_sd_rad", c.bearing_sd_rad},
          {"gate_chi2", c.gate_chi2}};
}

}  // namespace

std::string localisation_modes_message() {
  std::string names;
  for (const std::string& n : localisation_names()) names += (names.empty() ? "" : ", ") + n;
  return "must be one of " + names;
}

bool read_localisation_mode(const json& v, const std::string& path, Localisation& mode,
                            Problems& problems) {
  if (v.is_string() && parse_localisation_name(v.get<std::string>(), mode)) return true;
  problems.push_back({path, localisation_modes_message()});
  return false;
}

void read_localisation(const json& v, const std::string& path, LocalisationParams& out,
                       Problems& problems) {
  if (v.is_string()) {
    read_localisation_mode(v, path, out.mode, problems);
    return;
  }
  Reader r(v, path, problems);
  if (!r.expect_object({"mode", "odometry", "cooperative"})) return;
  if (r.has("mode"))
    read_localisation_mode(r.at("mode"), r.path_of("mode"), out.mode, problems);
  else
    r.problem("mode", "is required");
  if (r.has("odometry")) {
    Reader o(r.at("odometry"), r.path_of("odometry"), problems);
    if (o.expect_object({"steps_per_turn", "wheel_radius_error_sd", "axle_error_sd", "slip_sd"})) {
      int64_t steps = out.odometry.steps_per_turn;
      o.integer_in("steps_per_turn", steps, 1, 1000000);
      out.odometry.steps_per_turn = static_cast<int>(steps);
      o.number("wheel_radius_error_sd", out.odometry.wheel_radius_error_sd);
      o.number("axle_error_sd", out.odometry.axle_error_sd);
      o.number("slip_sd", out.odometry.slip_sd);
    }
  }
  if (r.has("cooperative")) {
    Reader c(r.at("cooperative"), r.path_of("cooperative"), problems);
    CooperativeParams& p = out.cooperative;
    if (c.expect_object({"wheel_travel_sd", "wheel_travel_floor_m", "range_sd_m", "bearing_sd_rad",
                         "gate_chi2"})) {
      c.number("wheel_travel_sd", p.wheel_travel_sd);
      c.number("wheel_travel_floor_m", p.wheel_travel_floor_m);
      c.number("range_sd_m", p.range_sd_m);
      c.number("bearing_sd_rad", p.bearing_sd_rad);
      c.number("gate_chi2", p.gate_chi2);
    }
  }
}

json localisation_to_json(const LocalisationParams& p) {
  const LocalisationParams defaults;
  const json odometry = odometry_json(p.odometry), cooperative = cooperative_json(p.cooperative);
  const bool odometry_default = odometry == odometry_json(defaults.odometry);
  const bool cooperative_default = cooperative == cooperative_json(defaults.cooperative);
  if (odometry_default && cooperative_default) return localisation_name(p.mode);
  json j = {{"mode", localisation_name(p.mode)}};
  if (!odometry_default) j["odometry"] = odometry;
  if (!cooperative_default) j["cooperative"] = cooperative;
  return j;
}

Schema localisation_schema() {
  static const Schema schema = Schema::parse(R"json({
 "oneOf": [
  {
   "enum": [
    "ground_truth",
    "odometry",
    "odometry_rab"
   ],
   "description": "ground_truth: the mapper and the controllers' view use the true poses (the default). odometry: each robot integrates its wheel step counts. odometry_rab: the same, corrected by R&B range and bearing to team-mates (an EKF per robot; needs R&B)."
  },
  {
   "type": "object",
   "properties": {
    "mode": {
     "enum": [
      "ground_truth",
      "odometry",
      "odometry_rab"
     ],
     "description": "ground_truth: the mapper and the controllers' view use the true poses (the default). odometry: each robot integrates its wheel step counts. odometry_rab: the same, corrected by R&B range and bearing to team-mates (an EKF per robot; needs R&B)."
    },
    "odometry": {
     "type": "object",
     "properties": {
      "steps_per_turn": {
       "type": "integer",
       "minimum": 1,
       "description": "Stepper steps per wheel turn (e-puck: 1000)."
      },
      "wheel_radius_error_sd": {
       "type": "number",
       "description": "Relative sd of each wheel's true radius from the nominal one, per robot (default 0.005)."
      },
      "axle_error_sd": {
       "type": "number",
       "description": "Relative sd of the true axle length, per robot (default 0.01)."
      },
      "slip_sd": {
       "type": "number",
       "description": "Relative sd of each wheel's slip, per control step (default 0.02)."
      }
     },
     "additionalProperties": false,
     "description": "The odometry's error model."
    },
    "cooperative": {
     "type": "object",
     "properties": {
      "wheel_travel_sd": {
       "type": "number",
       "description": "The EKF's process noise: relative sd of each wheel's counted travel per step (default 0.03)."
      },
      "wheel_travel_floor_m": {
       "type": "number",
       "description": "Process noise added to every wheel's travel, m (default 1e-4)."
      },
      "range_sd_m": {
       "type": "number",
       "description": "The R&B range noise the EKF assumes, m (default 0.02)."
      },
      "bearing_sd_rad": {
       "type": "number",
       "description": "The R&B bearing noise the EKF assumes, rad (default 0.0866)."
      },
      "gate_chi2": {
       "type": "number",
       "description": "Messages whose squared Mahalanobis innovation exceeds this are rejected (default 1e6: off)."
      }
     },
     "additionalProperties": false,
     "description": "What the odometry_rab estimator assumes."
    }
   },
   "required": [
    "mode"
   ],
   "additionalProperties": false
  }
 ]
})json");
  return schema;
}

}  // namespace swarm::config

#include "config/localisation_json.h"

#include "config/field_table.h"

namespace swarm::config {

namespace {

using L = LocalisationParams;

const Table<L>& localisation_table() {
  static const Table<L> table = [] {
    auto odometry = std::make_shared<Table<L>>();
    odometry->doc = "The odometry's error model.";
    odometry->fields = {
        ranged<L>("steps_per_turn", SWARM_AT(odometry.steps_per_turn),
                  OdometryParams::kStepsPerTurnRange,
                  "Stepper steps per wheel turn (e-puck: 1000)."),
        field<L>("wheel_radius_error_sd", SWARM_AT(odometry.wheel_radius_error_sd),
                 "Relative sd of each wheel's true radius from the nominal one, per robot.")
            .in(OdometryParams::kErrorSdRange),
        field<L>("axle_error_sd", SWARM_AT(odometry.axle_error_sd),
                 "Relative sd of the true axle length, per robot.")
            .in(OdometryParams::kErrorSdRange),
        field<L>("slip_sd", SWARM_AT(odometry.slip_sd),
                 "Relative sd of each wheel's slip, per control step.")
            .in(OdometryParams::kErrorSdRange),
    };
    auto cooperative = std::make_shared<Table<L>>();
    cooperative->doc = "What the odometry_rab estimator assumes.";
    using C = CooperativeParams;
    cooperative->fields = {
        field<L>("wheel_travel_sd", SWARM_AT(cooperative.wheel_travel_sd),
                 "The EKF's process noise: relative sd of each wheel's counted travel per step.")
            .in(C::kWheelTravelSdRange),
        field<L>("wheel_travel_floor_m", SWARM_AT(cooperative.wheel_travel_floor_m),
                 "Process noise added to every wheel's travel.")
            .in(C::kWheelTravelFloorRange)
            .unit_is("m"),
        field<L>("range_sd_m", SWARM_AT(cooperative.range_sd_m),
                 "The R&B range noise the EKF assumes.")
            .in(C::kRangeSdRange)
            .unit_is("m"),
        field<L>("bearing_sd_rad", SWARM_AT(cooperative.bearing_sd_rad),
                 "The R&B bearing noise the EKF assumes.")
            .in(C::kBearingSdRange)
            .unit_is("rad"),
        field<L>("gate_chi2", SWARM_AT(cooperative.gate_chi2),
                 "Messages whose squared Mahalanobis innovation exceeds this are rejected (1e6: "
                 "off).")
            .in(C::kGateChi2Range),
    };
    Table<L> t;
    t.doc = "The mode and the error parameters.";
    Field<L> mode;
    mode.key = "mode";
    mode.type = FieldType::kEnum;
    mode.names = localisation_names();
    mode.doc =
        "ground_truth: the mapper and the controllers' view use the true poses (the default). "
        "odometry: each robot integrates its wheel step counts. odometry_rab: the same, "
        "corrected by R&B range and bearing to team-mates (an EKF per robot; needs R&B).";
    mode.read = [](Reader& r, L& p) {
      read_localisation_mode(r.at("mode"), r.path_of("mode"), p.mode, r.problems());
    };
    mode.write = [](const L& p) { return json(localisation_name(p.mode)); };
    t.fields.push_back(std::move(mode).is_required());
    // (each section written only when it is not the default: a mode alone is the mode's name)
    t.fields.push_back(section<L>("odometry", odometry).omitted_when_default());
    t.fields.push_back(section<L>("cooperative", cooperative).omitted_when_default());
    return t;
  }();
  return table;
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
  read_table(r, localisation_table(), out);
}

json localisation_to_json(const LocalisationParams& p) {
  json j = write_table(localisation_table(), p, LocalisationParams{});
  return j.size() == 1 ? j["mode"] : j;
}

Schema localisation_schema() {
  // a mode's name, or the object of the mode and its parameters
  const Table<L>& t = localisation_table();
  Schema name = value_schema(FieldType::kEnum, {}, t.fields.front().names, 0);
  name["description"] = t.fields.front().doc;
  return {{"oneOf", {name, table_schema(t, LocalisationParams{})}}};
}

}  // namespace swarm::config

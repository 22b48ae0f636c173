// Robot-model files: a robot's own sensor calibration, re-fitted from measured pairs by
// `swarmmap calibrate` (docs/reality-gap.md), which a job names with "robot_model".
//   {"format": "swarmmap.robot_model", "schema_version": 1, "name": "...", "source": "...",
//    "ir": {"table": [{"distance_m": 0, "value": 4095, "relative_noise_sd": 0.01}, ...]},
//    "rab": {"range_scale": 1.04, "range_offset_m": 0.012, "range_noise_sd_m": 0.03}}
// Either section may be missing (that sensor keeps the job's model).
#pragma once

#include <optional>
#include <string>

#include "config/json_reader.h"
#include "swarm/simulation.h"

namespace swarm::config {

struct RobotModel {
  std::string name;
  std::string source;  // how it was measured (free text)
  std::optional<IrTable> ir_table;
  struct Rab {
    double range_scale = 1.0;
    double range_offset_m = 0.0;
    double range_noise_sd_m = 0.02;
  };
  std::optional<Rab> rab;
};

constexpr const char* kRobotModelFormat = "swarmmap.robot_model";

Result<RobotModel> robot_model_from_json(const json& j, const std::string& path = "");
json robot_model_to_json(const RobotModel& m);
// A file (only from the command line: requests name no files).
Result<RobotModel> load_robot_model(const std::string& path);
// The model's sensors into a simulation spec (what it does not give stays).
void apply_robot_model(const RobotModel& m, SimulationSpec& sim);

// The IR table as the job file writes it ("sensors.ir.table"), and back; its JSON Schema (the
// rows' fields and ranges, from one row table).
json ir_table_to_json(const IrTable& t);
void read_ir_table(const json& v, const std::string& path, IrTable& out, Problems& problems);
Schema ir_table_schema();

// The file's JSON Schema, made from its field table (docs/schemas/robot-model.json).
Schema robot_model_schema();
std::string robot_model_fields_markdown();  // (its docs' field table)

}  // namespace swarm::config

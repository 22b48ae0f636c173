// The job's "localisation": a mode name, or an object with the mode and the error parameters.
//   "localisation": "odometry_rab"
//   "localisation": {"mode": "odometry", "odometry": {"wheel_radius_error_sd": 0.005, ...},
//                    "cooperative": {"range_sd_m": 0.02, ...}}
#pragma once

#include <string>

#include "config/json_reader.h"
#include "swarm/localisation.h"

namespace swarm::config {

// "must be one of ground_truth, odometry, odometry_rab" (every message naming the modes).
std::string localisation_modes_message();
// A mode's name at `path` (a job's, a replay request's); false with a problem otherwise.
bool read_localisation_mode(const json& v, const std::string& path, Localisation& mode,
                            Problems& problems);
// Reads `v` (at `path`) into `out`; problems name their keys. The ranges are the engine's to
// check (validate(SimulationSpec) names them localisation.*).
void read_localisation(const json& v, const std::string& path, LocalisationParams& out,
                       Problems& problems);
// The mode's name alone when the parameters are the defaults, else the object.
json localisation_to_json(const LocalisationParams& p);

// Its JSON Schema, as a job file's section (no description).
Schema localisation_schema();

}  // namespace swarm::config

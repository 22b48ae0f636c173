// The JSON of the API's resources: jobs, their generations, replays.
#pragma once

#include <nlohmann/json.hpp>

#include "store/store.h"

namespace swarm::api {

// queue_position: 1-based, 0 = not queued. Without the spec for lists and event streams.
nlohmann::json job_json(const store::JobRecord& j, int queue_position, bool with_spec);
nlohmann::json generation_json(const store::GenerationRecord& g);
// A validated generation: its best candidate's scores and every candidate's.
nlohmann::json validation_json(const store::ValidationRecord& v);
// BASIC: state and the metrics; FULL adds the request, maps and trajectories.
nlohmann::json replay_json(const store::ReplayRecord& r, bool full);

}  // namespace swarm::api

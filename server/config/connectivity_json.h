// The connectivity layer's parameters (ConnectivityParams) as a job's "controller.connectivity"
// and a command line's --connectivity give them: one table (connectivity_table) for the reader,
// the writer, the schema and the docs. (A replay request's "connectivity", a mode name only, is
// still read by replay_json.cc with its own message.)
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "config/field_table.h"
#include "swarm/controller.h"

namespace swarm::config {

const Table<ConnectivityParams>& connectivity_table();

// A mode name ("none", "tether", "k_nearest") or an object of "mode" and the layer's numbers;
// `key` of `parent`. Ranges are the engine's to check.
void read_connectivity(Reader& parent, const char* key, ConnectivityParams& out);
nlohmann::json connectivity_to_json(const ConnectivityParams& p);
// Its JSON Schema: a mode name or the object.
Schema connectivity_schema();
// A command line's --connectivity: a mode name, or that object as JSON text; the layer's
// problems (named "connectivity...") otherwise.
Problems connectivity_from_text(const std::string& text, ConnectivityParams& out);

}  // namespace swarm::config

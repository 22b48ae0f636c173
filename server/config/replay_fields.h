// The replay request's fields that are more than a value (a suite, genome, arenas, seeds,
// baselines) and the rules between its fields: read by the request's table (replay_table.cc),
// written in replay_json.cc. Each reads its key of the request's object, which is given.
#pragma once

#include "config/json_reader.h"
#include "config/replay_json.h"

namespace swarm::config::replay_fields {

void read_suite(Reader& r, ReplayRequest& q);      // a built-in suite by name, or inline
void read_baselines(Reader& r, ReplayRequest& q);  // only beside a suite
void read_genome(Reader& r, ReplayRequest& q);     // a shipped genome by name, or inline
void read_arenas(Reader& r, ReplayRequest& q);     // built-in names or inline, never files
void read_seeds(Reader& r, ReplayRequest& q);

// What one field cannot say alone: arenas or a suite; generation needs job; for controller
// genome exactly one of genome and job, and no spec; a genome only for controller genome.
void check(Reader& r, const ReplayRequest& q);

}  // namespace swarm::config::replay_fields

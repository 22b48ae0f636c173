// The job table's entries that are more than one value of one type: each with its reader, its
// writer and its schema, for job_table.cc.
#pragma once

#include "config/field_table.h"
#include "config/job_table.h"

namespace swarm::config {

using JobField = Field<Experiment>;

JobField preset_entry();
JobField schema_version_entry();
JobField seed_entry();
JobField arena_entry(JobReading reading);
JobField arenas_entry(JobReading reading);
JobField robots_entry();
JobField ir_table_entry();
JobField connectivity_entry();
JobField selection_entry();
JobField initial_genome_entry();
JobField validation_entry(JobReading reading);
JobField archive_entry();
JobField localisation_entry();
JobField robot_model_entry(JobReading reading);

// validation's own numbers (every, top, seeds, min_connected)
const Table<ValidationSpec>& validation_table();

}  // namespace swarm::config

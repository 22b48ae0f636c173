// The job's "evolution.archive" (MAP-Elites, docs/evolution.md):
//   "archive": {"descriptors": ["connected_fraction", "coverage"], "bins": [20, 20],
//               "ranges": [[0, 1], [0, 1]], "emitter": "iso_line", "sigma": 0.01,
//               "line_sigma": 0.2, "reevaluate": true}
// ranges default to each descriptor's natural range; the rest to ArchiveSpec's defaults.
#pragma once

#include "config/json_reader.h"
#include "swarm/archive.h"
#include "swarm/evaluation.h"

namespace swarm::config {

// Reads `v` (at `path`) into `out`; problems name their keys. The ranges of the numbers are the
// engine's to check (validate(ArchiveSpec), named archive.*).
void read_archive(const json& v, const std::string& path, ArchiveSpec& out, Problems& problems);
// Every field, the ranges resolved (so that a stored spec does not depend on our defaults).
json archive_to_json(const ArchiveSpec& s);

// One cell as the API and archive.json give it: {"index", "bin": [...], "descriptors": {name:
// value}, "quality", "generation", "genome_index", "evaluations", "trials"} and, with `genes`,
// "genes".
// {"name": value} of each descriptor of `s`
json archive_descriptors_json(const ArchiveSpec& s, const std::vector<double>& values);
json archive_cell_json(const Archive& a, int cell, const Elite& e, bool genes);
// Every filled cell, by index.
json archive_cells_json(const Archive& a, bool genes);

// archive.json (`swarmmap evolve` of a map_elites job): the archive's settings, its figures,
// the job (so that every cell's genome replays anywhere) and its cells with their genes.
json archive_file_json(const Experiment& job, const Archive& a, int generation);

constexpr size_t kMaxArchiveFileBytes = 64u << 20;

struct ArchiveFile {
  Experiment job;
  int generation = 0;
  Archive archive{ArchiveSpec{}};
};
// Reads archive.json: the job as a stored spec, then each cell (problems name their paths).
Result<ArchiveFile> archive_file_from_json(const json& doc);
Result<ArchiveFile> load_archive_file(const std::string& path);

// Its JSON Schema, as a job file's section (no description).
Schema archive_schema();

}  // namespace swarm::config

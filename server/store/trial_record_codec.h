// A generation's recorded trial (swarm::TrialRecord) as bytes for the store: a small header,
// then zlib-deflated little-endian fields. The grid is kept exactly (log-odds and visited per
// cell); paths are stored as float32 (for pictures: about 1 µm in a 10 m arena), final poses and
// metrics as float64. Sizes are bounded by the engine's limits (4M map cells, 200k recorded
// poses): at most about 15 MB before compression. A `report` generation: 41 KB on average
// (the float paths deflate little).
#pragma once

#include <optional>
#include <string>

#include "swarm/evolution.h"

namespace swarm::store {

// 2 appends the field metrics (FieldMetrics) and the coverage while connected; 1 is still read
constexpr int kTrialRecordFormat = 2;

std::string encode_trial_record(const TrialRecord& r);
// nullopt on anything malformed (wrong magic or format, truncated, sizes out of bounds).
std::optional<TrialRecord> decode_trial_record(const std::string& bytes);

}  // namespace swarm::store

// A trial's result (swarm::TrialResult) as bytes, for the store's trial records and the MPI
// evaluator's messages: the fields format 1 of the records holds, in its order.
// (coverage_while_connected and arena are not among them: the MPI messages add them.)
#pragma once

#include "codec/bytes.h"
#include "swarm/evaluation.h"

namespace swarm::codec {

inline void put_trial_result(ByteWriter& w, const TrialResult& r) {
  w.put<double>(r.fitness);
  w.put<int32_t>(static_cast<int32_t>(r.failure));
  w.put<uint8_t>(r.mapped);
  w.put<double>(r.map.coverage);
  w.put<double>(r.map.occupied_precision);
  w.put<double>(r.map.occupied_recall);
  w.put<int64_t>(r.map.mapped_occupied);
  w.put<int64_t>(r.map.true_surface);
  w.put<double>(r.connected_fraction);
  w.put<uint32_t>(static_cast<uint32_t>(r.path_length_m.size()));
  w.put_array(r.path_length_m.data(), r.path_length_m.size());
  const StepHealth& h = r.health;
  w.put<int64_t>(h.invalid_commands);
  w.put<int64_t>(h.unresolved_contacts);
  w.put<int64_t>(h.stalled_robots);
  w.put<int64_t>(h.escaped_robots);
  w.put<double>(h.max_penetration_m);
  w.put<int32_t>(h.max_projection_passes);
  w.put<int64_t>(h.projection_passes);
}

// False on a failure kind or robot count out of range, or bytes that end too soon.
inline bool get_trial_result(ByteReader& r, TrialResult& res) {
  res.fitness = r.get<double>();
  const int32_t failure = r.get<int32_t>();
  if (failure < 0 || failure > static_cast<int32_t>(TrialFailure::kNoStartPoses)) return false;
  res.failure = static_cast<TrialFailure>(failure);
  res.mapped = r.get<uint8_t>() != 0;
  res.map.coverage = r.get<double>();
  res.map.occupied_precision = r.get<double>();
  res.map.occupied_recall = r.get<double>();
  res.map.mapped_occupied = r.get<int64_t>();
  res.map.true_surface = r.get<int64_t>();
  res.connected_fraction = r.get<double>();
  const uint32_t robots = r.get<uint32_t>();
  if (!r.ok() || robots > static_cast<uint32_t>(kMaxRobots)) return false;
  res.path_length_m.resize(robots);
  res.robots = static_cast<int>(robots);
  if (!r.get_array(res.path_length_m.data(), robots)) return false;
  StepHealth& h = res.health;
  h.invalid_commands = r.get<int64_t>();
  h.unresolved_contacts = r.get<int64_t>();
  h.stalled_robots = r.get<int64_t>();
  h.escaped_robots = r.get<int64_t>();
  h.max_penetration_m = r.get<double>();
  h.max_projection_passes = r.get<int32_t>();
  h.projection_passes = r.get<int64_t>();
  return r.ok();
}

// What format 2 of the records adds, and the MPI messages carry.
inline void put_field_metrics(ByteWriter& w, const TrialResult& r) {
  w.put<double>(r.coverage_while_connected);
  w.put<double>(r.field.lcn_final_m2);
  w.put<double>(r.field.lcn_mean_m2);
  w.put<double>(r.field.t50_s);
  w.put<double>(r.field.t90_s);
  w.put<double>(r.field.overlap_rate);
}

inline bool get_field_metrics(ByteReader& r, TrialResult& res) {
  res.coverage_while_connected = r.get<double>();
  res.field.lcn_final_m2 = r.get<double>();
  res.field.lcn_mean_m2 = r.get<double>();
  res.field.t50_s = r.get<double>();
  res.field.t90_s = r.get<double>();
  res.field.overlap_rate = r.get<double>();
  return r.ok();
}

}  // namespace swarm::codec

#include "config/connectivity_json.h"

#include <memory>

namespace swarm::config {

using nlohmann::json;
using C = ConnectivityParams;

const Table<C>& connectivity_table() {
  static const Table<C> table{
      "The connectivity layer every robot's controller runs under (docs/connectivity.md).",
      {
          choice<C>("mode", SWARM_AT(mode), connectivity_mode_name,
                    "none: off; tether: a spanning tree kept to the root robot; k_nearest: "
                    "links kept to the nearest team-mates. Needs R&B."),
          field<C>("safe_fraction", SWARM_AT(safe_fraction),
                   "Of the R&B range: a needed link is kept within it.")
              .in(C::kSafeFractionRange),
          field<C>("gain_per_s", SWARM_AT(gain_per_s),
                   "How fast a needed link may approach the safe range.")
              .in(C::kGainRange)
              .unit_is("1/s"),
          field<C>("memory_s", SWARM_AT(memory_s),
                   "A team-mate not heard for longer is no longer known.")
              .in(C::kMemoryRange)
              .unit_is("s"),
          field<C>("stale_s", SWARM_AT(stale_s),
                   "tether: a root counter not advancing this long means cut off.")
              .in(C::kStaleRange)
              .unit_is("s"),
          field<C>("retrace_s", SWARM_AT(retrace_s),
                   "The length of own path remembered, to back along when lost.")
              .in(C::kRetraceRange)
              .unit_is("s"),
          field<C>("search_s", SWARM_AT(search_s),
                   "How long it backs along it for a needed team-mate gone silent.")
              .in(C::kSearchRange)
              .unit_is("s"),
          field<C>("overshoot_s", SWARM_AT(overshoot_s), "And how much longer once heard again.")
              .in(C::kOvershootRange)
              .unit_is("s"),
          field<C>("turn_gain", SWARM_AT(turn_gain),
                   "Turn rate per rad of bearing toward a link beyond the safe range.")
              .in(C::kTurnGainRange)
              .unit_is("rad/s per rad"),
      }};
  return table;
}

void read_connectivity(Reader& parent, const char* key, ConnectivityParams& out) {
  const Field<C>& mode = connectivity_table().fields.front();
  if (parent.at(key).is_string()) {
    // the mode alone: read as the object's "mode" would be, at `key`
    const json doc = {{"mode", parent.at(key)}};
    Problems pr;
    Reader r(doc, "", pr);
    mode.read(r, out);
    for (const Problem& p : pr) parent.problem(key, p.message);
    return;
  }
  Reader c(parent.at(key), parent.path_of(key), parent.problems());
  read_table(c, connectivity_table(), out);
}

json connectivity_to_json(const ConnectivityParams& p) {
  return write_table(connectivity_table(), p, C{});
}

Schema connectivity_schema() {
  const Field<C>& mode = connectivity_table().fields.front();
  return {{"oneOf",
           {value_schema(mode.type, mode.bounds, mode.names, mode.max_length),
            table_schema(connectivity_table(), C{})}}};
}

Problems connectivity_from_text(const std::string& text, ConnectivityParams& out) {
  Problems pr;
  json doc = {{"connectivity", text}};
  if (!text.empty() && text.front() == '{') {
    doc["connectivity"] = json::parse(text, nullptr, false);
    if (doc["connectivity"].is_discarded()) return {{"connectivity", "is not valid JSON"}};
  }
  Reader r(doc, "", pr);
  read_connectivity(r, "connectivity", out);
  Problems more = validate(out);
  prefix_paths(more, "connectivity");
  pr.insert(pr.end(), more.begin(), more.end());
  return pr;
}

}  // namespace swarm::config

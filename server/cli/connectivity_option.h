// --connectivity MODE|JSON of the commands that run a genome or a baseline (replay, benchmark).
#pragma once

#include <string>

#include "cli/commands.h"
#include "config/job_json.h"
#include "swarm/controller.h"

namespace swarm::cli {

// The layer given: a mode name (none, tether, k_nearest) or the job file's object as JSON text
// ('{"mode": "tether", "safe_fraction": 0.8}'); UsageError naming the field otherwise.
inline ConnectivityParams connectivity_option(const Args& args) {
  ConnectivityParams p;
  const std::string text = args.str("connectivity", "");
  const Problems problems = config::connectivity_from_text(text, p);
  if (!problems.empty()) throw UsageError("--" + to_string(problems.front()));
  return p;
}

}  // namespace swarm::cli

// The Enki options of the commands that can run Enki beside ours (replay, benchmark).
#pragma once

#include <string>

#include "cli/commands.h"
#include "enki/enki_trial.h"
#include "enki/enki_workload.h"

namespace swarm::cli {

// `enki` says whether the command's own flag (`flag`, for the messages: "--engine enki",
// "--compare enki") turned Enki on. UsageError when it did and this build has no Enki, or for
// an --enki-ir without it or not distance|value.
inline EnkiIr enki_ir_option(const Args& args, bool enki, const std::string& flag) {
  if (enki && !enki_available())
    throw UsageError(flag + ": this swarmmap was built without Enki (install libenki-dev)");
  EnkiIr mode = EnkiIr::kDistance;
  if (args.has("enki-ir") && (!enki || !parse_enki_ir(args.str("enki-ir", ""), mode)))
    throw UsageError("--enki-ir: expected distance or value, with " + flag);
  return mode;
}

}  // namespace swarm::cli

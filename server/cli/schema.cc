// `swarmmap schema KIND [--markdown]`: the JSON Schema a file kind's table makes (as
// swarmmapd serves it at /v1/schemas/KIND.json), or its docs' field table.
#include <cstdio>
#include <string>

#include "cli/commands.h"
#include "config/job_table.h"

namespace swarm::cli {

int schema_main(const std::vector<std::string>& argv) {
  const std::string usage = "usage: swarmmap schema job [--markdown]";
  if (argv.empty() || argv[0].rfind("--", 0) == 0) throw UsageError(usage);
  const Args args(std::vector<std::string>(argv.begin() + 1, argv.end()), {}, {"markdown"});
  if (argv[0] != "job")
    throw UsageError("schema: the kinds made from a field table are: job; got '" + argv[0] + "'");
  const std::string text =
      args.flag("markdown") ? config::job_fields_markdown() : config::job_schema().dump(2) + "\n";
  std::fputs(text.c_str(), stdout);
  return kExitOk;
}

}  // namespace swarm::cli

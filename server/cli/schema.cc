// `swarmmap schema job|arena [--markdown]`: the JSON Schema a file kind's table makes (as
// swarmmapd serves it at /v1/schemas/KIND.json), or its docs' field table.
#include <cstdio>
#include <string>

#include "cli/commands.h"
#include "config/arena_json.h"
#include "config/job_table.h"

namespace swarm::cli {

int schema_main(const std::vector<std::string>& argv) {
  const std::string usage = "usage: swarmmap schema job|arena [--markdown]";
  if (argv.empty() || argv[0].rfind("--", 0) == 0) throw UsageError(usage);
  const Args args(std::vector<std::string>(argv.begin() + 1, argv.end()), {}, {"markdown"});
  const bool markdown = args.flag("markdown");
  std::string text;
  if (argv[0] == "job")
    text = markdown ? config::job_fields_markdown() : config::job_schema().dump(2) + "\n";
  else if (argv[0] == "arena")
    text = markdown ? config::arena_fields_markdown() : config::arena_schema().dump(2) + "\n";
  else
    throw UsageError("schema: the kinds made from a field table are job and arena; got '" +
                     argv[0] + "'");
  std::fputs(text.c_str(), stdout);
  return kExitOk;
}

}  // namespace swarm::cli

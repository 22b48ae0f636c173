// `swarmmap schema job|arena|replay-request [--markdown]`: the JSON Schema the code makes for a
// kind (as swarmmapd serves it at /v1/schemas/KIND.json), or its docs' field table (job, arena).
#include <cstdio>
#include <string>

#include "cli/commands.h"
#include "config/arena_json.h"
#include "config/contract_files.h"
#include "config/job_table.h"

namespace swarm::cli {

int schema_main(const std::vector<std::string>& argv) {
  const std::string usage = "usage: swarmmap schema job|arena|replay-request [--markdown]";
  if (argv.empty() || argv[0].rfind("--", 0) == 0) throw UsageError(usage);
  const Args args(std::vector<std::string>(argv.begin() + 1, argv.end()), {}, {"markdown"});
  const bool markdown = args.flag("markdown");
  std::string text;
  const std::optional<config::Schema> schema = config::generated_schema(argv[0]);
  if (!schema)
    throw UsageError("schema: the kinds the code makes are job, arena and replay-request; got '" +
                     argv[0] + "'");
  if (markdown && argv[0] == "job")
    text = config::job_fields_markdown();
  else if (markdown && argv[0] == "arena")
    text = config::arena_fields_markdown();
  else if (markdown)
    throw UsageError("schema: --markdown is for job and arena (the field tables of the docs)");
  else
    text = schema->dump(2) + "\n";
  std::fputs(text.c_str(), stdout);
  return kExitOk;
}

}  // namespace swarm::cli

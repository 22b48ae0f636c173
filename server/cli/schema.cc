// `swarmmap schema KIND [--markdown]`: the JSON Schema the code makes for a kind (as swarmmapd
// serves it at /v1/schemas/KIND.json), or its docs' field table (the file kinds).
#include <cstdio>
#include <string>

#include "cli/commands.h"
#include "config/contract_files.h"

namespace swarm::cli {

int schema_main(const std::vector<std::string>& argv) {
  const std::string usage =
      "usage: swarmmap schema job|arena|genome|suite|server-config|robot-model|replay-request "
      "[--markdown]";
  if (argv.empty() || argv[0].rfind("--", 0) == 0) throw UsageError(usage);
  const Args args(std::vector<std::string>(argv.begin() + 1, argv.end()), {}, {"markdown"});
  const bool markdown = args.flag("markdown");
  std::string text;
  const std::optional<config::Schema> schema = config::generated_schema(argv[0]);
  if (!schema) {
    std::string kinds;
    for (const std::string& k : config::generated_schema_kinds())
      kinds += (kinds.empty() ? "" : ", ") + k;
    throw UsageError("the kinds are " + kinds + "; got '" + argv[0] + "'");
  }
  const std::optional<std::string> table = config::generated_fields_markdown(argv[0]);
  if (markdown && !table) throw UsageError("--markdown is for the file kinds (not replay-request)");
  text = markdown ? *table : schema->dump(2) + "\n";
  std::fputs(text.c_str(), stdout);
  return kExitOk;
}

}  // namespace swarm::cli

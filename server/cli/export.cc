// `swarmmap export GENOME --target epuck2 --out DIR`: a genome as e-puck2 firmware code.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "app/args.h"
#include "cli/commands.h"
#include "cli/connectivity_option.h"
#include "export/epuck2_export.h"

namespace swarm::cli {

int export_main(const std::vector<std::string>& argv) {
  std::vector<std::string> rest = argv;
  if (rest.empty() || rest[0].rfind("--", 0) == 0)
    throw UsageError("export: give a GENOME.json (or a shipped genome's name) first");
  const std::string genome_path = rest[0];
  rest.erase(rest.begin());
  const Args args(rest, {"target", "out", "connectivity"}, {});
  const std::string target = args.required("target");
  if (target != "epuck2") throw UsageError("--target: expected epuck2, got '" + target + "'");
  config::GenomeFile g = load_genome_or_usage(genome_path);
  // the layer the genome was trained with, unless given (as replay and benchmark take it)
  if (args.has("connectivity")) {
    const ConnectivityParams trained = g.job.connectivity;
    g.job.connectivity = connectivity_option(args);
    if (!g.provenance.is_object()) g.provenance = nlohmann::json::object();
    g.provenance["connectivity_at_export"] =
        std::string(connectivity_mode_name(g.job.connectivity.mode)) +
        " (given to swarmmap export; trained with " + connectivity_mode_name(trained.mode) + ")";
  }
  const exporter::Epuck2Module m = exporter::export_epuck2(g, genome_path);

  const std::filesystem::path dir(args.required("out"));
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw UsageError("--out: cannot create directory '" + dir.string() + "'");
  const std::pair<const char*, const std::string*> files[] = {
      {exporter::kHeaderFile, &m.header},
      {exporter::kSourceFile, &m.source},
      {exporter::kExampleFile, &m.example_main},
      {exporter::kReadmeFile, &m.readme}};
  for (const auto& [name, text] : files) {
    std::ofstream out(dir / name, std::ios::binary);
    out << *text;
    if (!out) throw std::runtime_error("cannot write " + (dir / name).string());
  }
  std::printf("%s: %s, %s, %s, %s in %s\n", genome_path.c_str(), exporter::kHeaderFile,
              exporter::kSourceFile, exporter::kExampleFile, exporter::kReadmeFile, dir.c_str());
  return kExitOk;
}

}  // namespace swarm::cli

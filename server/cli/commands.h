// The sub-commands of `swarmmap`. Each returns the process exit code.
#pragma once

#include <string>
#include <vector>

#include "app/args.h"
#include "config/genome_json.h"

namespace swarm::cli {

// (the flags and exit codes are app/'s, shared with swarmmapd)
using app::Args;
using app::kExitFailure;
using app::kExitOk;
using app::kExitUsage;
using app::parse_integer;
using app::parse_number;
using app::UsageError;

int simulate_main(const std::vector<std::string>& args);
int bench_main(const std::vector<std::string>& args);
int arenas_main(const std::vector<std::string>& args);
int validate_main(const std::vector<std::string>& args);
int evolve_main(const std::vector<std::string>& args);
int replay_main(const std::vector<std::string>& args);
int benchmark_main(const std::vector<std::string>& args);
int sub_main(const std::vector<std::string>& args);
int render_main(const std::vector<std::string>& args);
int diverge_main(const std::vector<std::string>& args);
int export_main(const std::vector<std::string>& args);
int archive_main(const std::vector<std::string>& args);
int calibrate_main(const std::vector<std::string>& args);
int schema_main(const std::vector<std::string>& args);

// A genome file or a shipped genome's name; bad ones are a UsageError listing every problem.
config::GenomeFile load_genome_or_usage(const std::string& path_or_name);

// Shortest text that reads back as the same double (std::to_chars).
std::string format_double(double v);

}  // namespace swarm::cli

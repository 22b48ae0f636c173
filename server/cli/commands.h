// The sub-commands of `swarmmap`. Each returns the process exit code.
#pragma once

#include <string>
#include <vector>

namespace swarm::cli {

int simulate_main(const std::vector<std::string>& args);
int bench_main(const std::vector<std::string>& args);
int arenas_main(const std::vector<std::string>& args);
int validate_main(const std::vector<std::string>& args);
int evolve_main(const std::vector<std::string>& args);
int replay_main(const std::vector<std::string>& args);
int benchmark_main(const std::vector<std::string>& args);
int sub_main(const std::vector<std::string>& args);
int render_main(const std::vector<std::string>& args);

// Shortest text that reads back as the same double (std::to_chars).
std::string format_double(double v);

}  // namespace swarm::cli

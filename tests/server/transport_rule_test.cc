// The transport rule: HTTP (server/api), the renderer (server/render) and DDS (server/dds and
// the bridge in server/app) show what a job recorded; no file there builds a simulation, runs a
// trial or evaluates a genome.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace swarm {
namespace {

// The engine's and the runners' entry points that simulate.
const std::vector<std::string> kSimulating = {
    "Simulation::create", "run_trial",          "evaluate_genome",     "record_trial",
    "record_generation",  "run_generation",     "run_generations",     "Evolution",
    "Evaluator",          "SharedMapper",       "ThreadPoolEvaluator", "braitenberg_controllers",
    "genome_controllers", "neural_controllers", "run_replay"};

// Every use of a simulating name in `text` (comments included: they should not invite it).
std::vector<std::string> uses(const std::string& text) {
  std::vector<std::string> out;
  for (const std::string& name : kSimulating) {
    for (size_t at = text.find(name); at != std::string::npos; at = text.find(name, at + 1)) {
      const auto ident = [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
      };
      const bool starts = at == 0 || !ident(text[at - 1]);
      const bool ends = at + name.size() >= text.size() || !ident(text[at + name.size()]);
      if (starts && ends) out.push_back(name);
    }
  }
  return out;
}

TEST(TransportRule, TheScanFindsASimulatingCall) {
  // the scan itself can fail: a line that simulates is caught, a similar name is not
  EXPECT_EQ(uses("auto s = Simulation::create(spec, c);"),
            std::vector<std::string>{"Simulation::create"});
  EXPECT_EQ(uses("jobs::run_trial(e, f, 1);"), std::vector<std::string>{"run_trial"});
  EXPECT_TRUE(uses("recorded_trial(id, g); run_trials_done").empty());
}

TEST(TransportRule, ApiRenderAndDdsNeverSimulate) {
  const std::filesystem::path root = SWARM_SOURCE_DIR;
  int files = 0;
  // (and the DDS bridge, which is wiring in server/app beside the binaries, which do simulate)
  std::vector<std::filesystem::path> paths = {root / "server/app/dds_bridge.cc",
                                              root / "server/app/dds_bridge.h"};
  for (const char* dir : {"server/api", "server/render", "server/dds"})
    for (const auto& entry : std::filesystem::directory_iterator(root / dir))
      paths.push_back(entry.path());
  for (const auto& path : paths) {
    const auto ext = path.extension();
    if (ext != ".cc" && ext != ".h") continue;
    std::ifstream in(path);
    ASSERT_TRUE(in) << path;
    std::stringstream text;
    text << in.rdbuf();
    ++files;
    for (const std::string& name : uses(text.str()))
      ADD_FAILURE() << path.lexically_relative(root).string() << " uses " << name
                    << ": transports read recorded results (GenerationResult, TrialRecord)";
  }
  EXPECT_GE(files, 30);  // the directories were really read
}

}  // namespace
}  // namespace swarm

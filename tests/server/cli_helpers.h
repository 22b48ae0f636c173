// Helpers of the `swarmmap` end-to-end tests (cli_test.cc, cli_engines_test.cc).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "child_process.h"

namespace swarm::testing::cli {

using CliRun = swarm::testing::CommandRun;

inline CliRun swarmmap(const std::string& args) {
  return swarm::testing::run_command(swarm::testing::binary("swarmmap") + " " + args);
}

inline std::string temp_dir(const std::string& name) {
  const auto d = std::filesystem::path(::testing::TempDir()) / ("swarmmap_cli_" + name);
  std::filesystem::remove_all(d);
  return d.string();
}

// The JSON documents of a --json output, one per line (lines not starting with '{' skipped).
inline std::vector<nlohmann::json> json_lines(const std::string& output) {
  std::stringstream ss(output);
  std::string line;
  std::vector<nlohmann::json> docs;
  while (std::getline(ss, line))
    if (!line.empty() && line[0] == '{') docs.push_back(nlohmann::json::parse(line));
  return docs;
}

// Width and height from a PNG's IHDR chunk.
inline std::pair<int, int> png_size(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  unsigned char h[24] = {0};
  f.read(reinterpret_cast<char*>(h), 24);
  if (!f || h[1] != 'P' || h[2] != 'N' || h[3] != 'G') return {0, 0};
  auto be = [&](int k) { return (h[k] << 24) | (h[k + 1] << 16) | (h[k + 2] << 8) | h[k + 3]; };
  return {be(16), be(20)};
}

}  // namespace swarm::testing::cli

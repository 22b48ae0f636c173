// What the docs tests share: a repository file's whole text.
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace swarm::docs_test {

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace swarm::docs_test

// Tests for docs/layout.md against the engine's public surface: at most 20 public headers, each
// one named in the layout, and every header the docs name exists.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "doc_files.h"

namespace {

namespace fs = std::filesystem;

using swarm::docs_test::read_file;

std::set<std::string> public_headers(const fs::path& root) {
  std::set<std::string> out;
  for (const char* lib : {"sim", "evo"})
    for (const auto& e : fs::directory_iterator(root / "engine" / lib / "include" / "swarm"))
      if (e.path().extension() == ".h") out.insert(e.path().filename().string());
  return out;
}

TEST(Layout, TheEngineHasAtMost20PublicHeadersAndTheLayoutNamesEach) {
  const fs::path root = SWARM_SOURCE_DIR;
  const std::set<std::string> headers = public_headers(root);
  EXPECT_GE(headers.size(), 10u);  // (the directories were read)
  EXPECT_LE(headers.size(), 20u);
  const std::string layout = read_file(root / "docs" / "layout.md");
  for (const std::string& h : headers)
    EXPECT_NE(layout.find(" " + h), std::string::npos) << h << " is not in docs/layout.md";
}

TEST(Layout, EveryPublicHeaderTheDocsNameExists) {
  const fs::path root = SWARM_SOURCE_DIR;
  const std::set<std::string> headers = public_headers(root);
  const std::regex named(R"(swarm/([a-z_0-9]+\.h))");
  int seen = 0;
  for (const auto& e : fs::directory_iterator(root / "docs")) {
    if (e.path().extension() != ".md") continue;
    const std::string text = read_file(e.path());
    for (std::sregex_iterator m(text.begin(), text.end(), named), end; m != end; ++m, ++seen)
      EXPECT_TRUE(headers.count((*m)[1].str()))
          << e.path().filename().string() << " names swarm/" << (*m)[1].str()
          << ", which is not a public header";
  }
  EXPECT_GE(seen, 3);  // (the docs do name headers: the check ran)
}

}  // namespace

namespace {

// "swarm_cli_lib" -> "cli", the engine's two -> "engine", the generated IDL types -> ""
std::string module_of(const std::string& target) {
  if (target == "swarm_sim" || target == "swarm_evo") return "engine";
  if (target == "swarm_idl") return "";
  std::string m = target.substr(std::string("swarm_").size());
  if (m == "cli_lib") m = "cli";
  return m;
}

}  // namespace

TEST(Layout, ServerModulesLinkAsTheTableSays) {
  const fs::path root = SWARM_SOURCE_DIR;
  const std::string cmake = read_file(root / "server" / "CMakeLists.txt");
  std::map<std::string, std::set<std::string>> links;
  const std::regex call(R"(target_link_libraries\((swarm_\w+)([^)]*)\))");
  const std::regex target(R"(swarm_\w+)");
  for (std::sregex_iterator m(cmake.begin(), cmake.end(), call), end; m != end; ++m) {
    const std::string args = (*m)[2].str();
    std::set<std::string>& to = links[module_of((*m)[1].str())];
    for (std::sregex_iterator t(args.begin(), args.end(), target); t != end; ++t)
      if (!module_of(t->str()).empty()) to.insert(module_of(t->str()));
  }
  EXPECT_GE(links.size(), 12u);  // (the CMake file was read)
  std::map<std::string, std::set<std::string>> table;
  const std::string layout = read_file(root / "docs" / "layout.md");
  const std::regex row(R"(\| `([a-z]+)` \| ([a-z, ]+) \|)");
  for (std::sregex_iterator m(layout.begin(), layout.end(), row), end; m != end; ++m) {
    std::stringstream list((*m)[2].str());
    std::string name;
    while (std::getline(list, name, ',')) {
      name.erase(0, name.find_first_not_of(' '));
      table[(*m)[1].str()].insert(name);
    }
  }
  EXPECT_EQ(table, links);
}

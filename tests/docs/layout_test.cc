// Tests for docs/layout.md against the engine's public surface: at most 20 public headers, each
// one named in the layout, and every header the docs name exists.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <set>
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

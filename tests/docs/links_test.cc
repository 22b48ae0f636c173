// Tests for README.md and docs/: every relative link leads to a file of the repository, and the
// README stays a front door.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "doc_files.h"

namespace {

namespace fs = std::filesystem;

using swarm::docs_test::read_file;

// The link targets of a Markdown text: [text](target) and ![alt](target), outside code
// (fenced blocks and `spans`), without a "title".
std::vector<std::string> link_targets(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream lines(text);
  std::string line;
  bool fenced = false;
  while (std::getline(lines, line)) {
    if (line.rfind("```", 0) == 0) {
      fenced = !fenced;
      continue;
    }
    if (fenced) continue;
    bool in_code = false;
    for (size_t i = 0; i < line.size(); ++i) {
      if (line[i] == '`') in_code = !in_code;
      if (in_code || line[i] != ']' || i + 1 >= line.size() || line[i + 1] != '(') continue;
      const size_t close = line.find(')', i + 2);
      if (close == std::string::npos) continue;
      std::string target = line.substr(i + 2, close - i - 2);
      if (const size_t space = target.find(' '); space != std::string::npos)
        target = target.substr(0, space);
      out.push_back(target);
      i = close;
    }
  }
  return out;
}

// Why a link from `file` to `target` is dead ("" when it is not): a missing file, or a path
// that leaves the repository at `root`. Addresses with a scheme and anchors alone are not files.
std::string dead(const fs::path& root, const fs::path& file, const std::string& target) {
  if (target.empty()) return "an empty link";
  if (target.find("://") != std::string::npos || target.rfind("mailto:", 0) == 0 ||
      target[0] == '#')
    return "";
  const std::string path = target.substr(0, target.find('#'));
  if (path.empty()) return "";
  const fs::path resolved = fs::weakly_canonical(file.parent_path() / path);
  const fs::path top = fs::weakly_canonical(root);
  const std::string r = resolved.string(), t = top.string();
  if (r.compare(0, t.size(), t) != 0 || (r.size() > t.size() && r[t.size()] != '/'))
    return "leads out of the repository";
  if (!fs::exists(resolved)) return "no such file";
  return "";
}

// Every dead link of the README and of docs/ under `root`, as "file: target (why)".
std::vector<std::string> dead_links(const fs::path& root) {
  std::vector<fs::path> files{root / "README.md"};
  if (fs::is_directory(root / "docs"))
    for (const auto& e : fs::recursive_directory_iterator(root / "docs"))
      if (e.path().extension() == ".md") files.push_back(e.path());
  std::vector<std::string> out;
  for (const fs::path& f : files)
    for (const std::string& t : link_targets(read_file(f)))
      if (const std::string why = dead(root, f, t); !why.empty())
        out.push_back(fs::relative(f, root).string() + ": " + t + " (" + why + ")");
  return out;
}

TEST(DocLinks, EveryRelativeLinkOfTheReadmeAndTheDocsLeadsToAFile) {
  const fs::path root = SWARM_SOURCE_DIR;
  const std::vector<std::string> dead = dead_links(root);
  std::string list;
  for (const std::string& d : dead) list += "\n  " + d;
  EXPECT_TRUE(dead.empty()) << "dead links:" << list;
  // (and the checker saw the links: the README links every page of docs/)
  EXPECT_GE(link_targets(read_file(root / "README.md")).size(), 15u);
}

TEST(DocLinks, TheCheckerFindsDeadAndEscapingLinks) {
  const fs::path root = fs::path(::testing::TempDir()) / "swarmmap_doc_links";
  fs::remove_all(root);
  fs::create_directories(root / "docs" / "images");
  std::ofstream(root / "docs" / "images" / "a.png") << "png";
  std::ofstream(root / "docs" / "page.md") << "# Page\n[back](../README.md#two-commands)\n";
  std::ofstream(root / "README.md")
      << "[page](docs/page.md) ![a](docs/images/a.png \"title\") [site](https://example.org)\n"
         "[anchor](#here) `[not a link](nowhere.md)`\n```\n[in code](nowhere.md)\n```\n"
         "[gone](docs/gone.md) [outside](../shared/docs/SEED.md) [moved](docs/images/b.png)\n";
  const std::vector<std::string> dead = dead_links(root);
  ASSERT_EQ(dead.size(), 3u);
  EXPECT_EQ(dead[0], "README.md: docs/gone.md (no such file)");
  EXPECT_EQ(dead[1], "README.md: ../shared/docs/SEED.md (leads out of the repository)");
  EXPECT_EQ(dead[2], "README.md: docs/images/b.png (no such file)");
}

TEST(DocLinks, TheReadmeIsAFrontDoorOfAtMost200Lines) {
  const std::string text = read_file(fs::path(SWARM_SOURCE_DIR) / "README.md");
  int lines = 0;
  for (char c : text) lines += c == '\n';
  EXPECT_LE(lines, 200);
  // the two set-up commands
  EXPECT_NE(text.find("scripts/run "), std::string::npos);
  EXPECT_NE(text.find("scripts/test "), std::string::npos);
}

}  // namespace

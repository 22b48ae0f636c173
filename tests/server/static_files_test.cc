// Tests for server/api/static_files.cc: what the dashboard's web root serves.
#include "api/static_files.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>

namespace swarm::api {
namespace {

TEST(StaticFiles, PathsAreNormalisedAndCannotLeaveTheRoot) {
  EXPECT_EQ(normalise_web_path("/"), "");
  EXPECT_EQ(normalise_web_path("/js/api.js"), "js/api.js");
  EXPECT_EQ(normalise_web_path("//js//./api.js"), "js/api.js");
  EXPECT_EQ(normalise_web_path("/css/../package.json"), "package.json");
  EXPECT_EQ(normalise_web_path("/a/b/../../c"), "c");
  EXPECT_EQ(normalise_web_path("/../x"), std::nullopt);
  EXPECT_EQ(normalise_web_path("/a/../../x"), std::nullopt);
  EXPECT_EQ(normalise_web_path("/a\\..\\x"), std::nullopt);
  EXPECT_EQ(normalise_web_path(std::string("/a\0b", 4)), std::nullopt);
}

TEST(StaticFiles, TheDenyListAppliesToTheNormalisedPath) {
  for (const char* p :
       {"/./package.json", "//node_modules/x", "/css/../package.json", "/package-lock.json",
        "/js/node_modules/a.js", "/.git/config", "/js/.env"}) {
    const auto rel = normalise_web_path(p);
    ASSERT_TRUE(rel) << p;
    EXPECT_TRUE(denied_web_path(*rel)) << p;
  }
  EXPECT_FALSE(denied_web_path("js/package.js"));  // only the root's package files
  EXPECT_FALSE(denied_web_path("index.html"));
}

class StaticRoot : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ =
        std::filesystem::path(::testing::TempDir()) / ("swarmmap_web_" + std::to_string(getpid()));
    std::filesystem::remove_all(root_);
    std::filesystem::create_directories(root_ / "js");
    std::filesystem::create_directories(root_ / "docs");
    write(root_ / "index.html", "<html>");
    write(root_ / "js" / "app.js", "x = 1;");
    write(root_ / "docs" / "index.html", "docs");
    write(root_ / "package.json", "{}");
    outside_ = root_.parent_path() / ("swarmmap_secret_" + std::to_string(getpid()));
    write(outside_, "secret");
    std::filesystem::create_symlink(outside_, root_ / "link.txt");
    std::filesystem::create_directory_symlink(root_.parent_path(), root_ / "up");
    ASSERT_EQ(::mkfifo((root_ / "fifo.js").c_str(), 0600), 0);
  }
  void TearDown() override {
    std::filesystem::remove_all(root_);
    std::filesystem::remove(outside_);
  }
  static void write(const std::filesystem::path& p, const std::string& text) {
    std::ofstream(p) << text;
  }
  std::filesystem::path root_, outside_;
};

TEST_F(StaticRoot, ServesRegularFilesInsideOnly) {
  StaticFiles web(root_);
  auto index = web.find("/");
  ASSERT_TRUE(index);
  EXPECT_EQ(index->body, "<html>");
  EXPECT_EQ(index->content_type, "text/html; charset=utf-8");
  auto js = web.find("/js/app.js");
  ASSERT_TRUE(js);
  EXPECT_EQ(js->body, "x = 1;");
  EXPECT_EQ(js->content_type, "text/javascript; charset=utf-8");
  ASSERT_TRUE(web.find("/docs/"));
  EXPECT_EQ(web.find("/docs")->body, "docs");
  // links out (to a file, to a directory), a FIFO (it would block the reader), package files,
  // missing files: nothing
  EXPECT_FALSE(web.find("/link.txt"));
  EXPECT_FALSE(web.find("/up/" + outside_.filename().string()));
  EXPECT_FALSE(web.find("/fifo.js"));
  EXPECT_FALSE(web.find("/package.json"));
  EXPECT_FALSE(web.find("/./package.json"));
  EXPECT_FALSE(web.find("/js/../package.json"));
  EXPECT_FALSE(web.find("/nothing.html"));
  EXPECT_FALSE(StaticFiles("").find("/"));
}

}  // namespace
}  // namespace swarm::api

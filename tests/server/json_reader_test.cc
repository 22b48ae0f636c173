// Tests for server/config/json_reader.cc: what a document may be before it is parsed.
#include "config/json_reader.h"

#include <gtest/gtest.h>

#include <string>

namespace swarm::config {
namespace {

TEST(ParseDocument, SizeDepthAndValueCountAreBoundedBeforeParsing) {
  json j;
  Problems p;
  EXPECT_TRUE(parse_document(R"({"a": [1, 2, {"b": "x,y:z"}]})", j, p));
  // 200,000 values pass (a generous genome), one more does not (in a string it does not count)
  std::string many = "[0";
  for (size_t i = 1; i < kMaxDocumentValues; ++i) many += ",0";
  EXPECT_TRUE(parse_document(many + "]", j, p)) << (p.empty() ? "" : p.front().message);
  EXPECT_EQ(j.size(), kMaxDocumentValues);
  p.clear();
  EXPECT_FALSE(parse_document(many + ",0]", j, p));
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p.front().message, "more than 200000 values (keys included)");
  p.clear();
  EXPECT_TRUE(parse_document("[\"" + std::string(300000, ',') + "\"]", j, p));
  p.clear();
  EXPECT_FALSE(parse_document(std::string(33, '[') + std::string(33, ']'), j, p));
  EXPECT_NE(p.front().message.find("nesting deeper than 32"), std::string::npos);
  p.clear();
  EXPECT_FALSE(parse_document(std::string(kMaxDocumentBytes + 1, ' '), j, p));
  EXPECT_NE(p.front().message.find("larger than"), std::string::npos);
}

// A key given twice in one object is refused naming where (nlohmann took the last silently).
TEST(ParseDocument, AKeyGivenTwiceIsRefusedNamingIt) {
  json j;
  Problems p;
  EXPECT_FALSE(parse_document(R"({"seed": 1, "seed": 2})", j, p));
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p.front().path, "seed");
  EXPECT_NE(p.front().message.find("twice"), std::string::npos);
  p.clear();
  EXPECT_FALSE(parse_document(
      R"({"evolution": {"population": 4}, "arenas": [{"name": "a"}, {"x": 1, "y": [], "x": 2}]})",
      j, p));
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p.front().path, "arenas[1].x");
  p.clear();
  EXPECT_FALSE(parse_document(R"({"a": {"b": {"c": 1, "c": 1}}})", j, p));
  EXPECT_EQ(p.front().path, "a.b.c");
  // the same key in sibling objects, or a key equal to a value, is fine
  p.clear();
  EXPECT_TRUE(parse_document(R"({"a": {"k": 1}, "b": {"k": 2}, "c": ["k", "k"], "k": "k"})", j, p))
      << (p.empty() ? "" : to_string(p.front()));
  EXPECT_EQ(j["b"]["k"], 2);
}

}  // namespace
}  // namespace swarm::config

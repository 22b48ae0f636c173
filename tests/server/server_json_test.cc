// Tests for server/config/server_json.cc: the server configuration file.
#include "config/server_json.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace swarm::config {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(ServerConfig, TheShippedFileParsesToItsDocumentedValues) {
  const auto c =
      parse_server_config(read_file(std::string(SWARM_SOURCE_DIR) + "/configs/server.json"));
  ASSERT_TRUE(c.ok()) << to_string(c.problems.front());
  EXPECT_EQ(c.value.bind, "127.0.0.1");
  EXPECT_EQ(c.value.port, 8080);
  EXPECT_EQ(c.value.limits.http_threads, 48);
  EXPECT_EQ(c.value.limits.max_event_streams, 32);
  EXPECT_TRUE(c.value.dds.enabled);
  EXPECT_TRUE(c.value.dds.ros2);
  EXPECT_EQ(c.value.limits.max_database_mb, 10240);
  // the shipped file says what the defaults are (a test that the two agree)
  const ServerLimits d;
  EXPECT_EQ(c.value.limits.header_timeout_s, d.header_timeout_s);
  EXPECT_EQ(c.value.limits.keep_alive_timeout_s, d.keep_alive_timeout_s);
  EXPECT_EQ(c.value.limits.event_heartbeat_s, d.event_heartbeat_s);
  EXPECT_EQ(c.value.limits.body_min_bytes_per_s, d.body_min_bytes_per_s);
  EXPECT_EQ(c.value.limits.max_header_bytes, d.max_header_bytes);
  EXPECT_EQ(c.value.limits.max_header_count, d.max_header_count);
  EXPECT_EQ(c.value.limits.max_connections, d.max_connections);
  EXPECT_EQ(c.value.limits.max_replay_map_cells, d.max_replay_map_cells);
  EXPECT_EQ(c.value.auth.token_file, "");
  EXPECT_FALSE(c.value.auth.reads);
}

TEST(ServerConfig, UnknownKeysAndOutOfRangeValuesAreNamed) {
  auto c = parse_server_config(R"({"schema_version": 1, "colour": "red"})");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.problems.front().path, "colour");
  c = parse_server_config(R"({"schema_version": 1, "limits": {"max_database_mb": -1}})");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.problems.front().path, "limits.max_database_mb");
  c = parse_server_config(R"({"schema_version": 1, "dds": {"domain_id": 5000}})");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.problems.front().path, "dds.domain_id");
  c = parse_server_config(R"({"schema_version": 1, "limits": {"header_timeout_s": 0}})");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.problems.front().path, "limits.header_timeout_s");
  c = parse_server_config(R"({"schema_version": 1, "auth": {"token": "inline"}})");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.problems.front().path, "auth.token");
  c = parse_server_config(
      R"({"schema_version": 1, "auth": {"token_file": "/run/t", "reads": true}})");
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c.value.auth.token_file, "/run/t");
  EXPECT_TRUE(c.value.auth.reads);
  c = parse_server_config(R"({"schema_version": 1, "limits": {"max_database_mb": 64}})");
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c.value.limits.max_database_mb, 64);
}

}  // namespace
}  // namespace swarm::config

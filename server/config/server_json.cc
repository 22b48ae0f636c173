#include "config/server_json.h"

#include "config/json_reader.h"

namespace swarm::config {

namespace {

void read_int(Reader& r, const char* key, int& out, int64_t lo, int64_t hi) {
  int64_t v = out;
  r.integer_in(key, v, lo, hi);
  out = static_cast<int>(v);
}

Result<ServerConfig> server_from_json(const json& j) {
  Result<ServerConfig> res;
  ServerConfig& c = res.value;
  Reader r(j, "", res.problems);
  if (!r.expect_object({"schema_version", "bind", "port", "data_dir", "workers", "max_running_jobs",
                        "web_root", "limits", "auth", "dds"}))
    return res;
  int64_t version = 1;
  r.integer_in("schema_version", version, 1, 1);
  r.string("bind", c.bind, false, 64);
  read_int(r, "port", c.port, 0, 65535);
  r.string("data_dir", c.data_dir, false, 4096);
  read_int(r, "workers", c.workers, 0, 1024);
  read_int(r, "max_running_jobs", c.max_running_jobs, 1, 64);
  r.string("web_root", c.web_root, false, 4096);
  if (r.has("limits")) {
    Reader l(r.at("limits"), "limits", res.problems);
    ServerLimits& m = c.limits;
    if (l.expect_object({"max_body_bytes",
                         "max_queued_jobs",
                         "max_page_size",
                         "default_page_size",
                         "max_event_streams",
                         "max_replay_runs",
                         "max_replay_robot_steps",
                         "max_queued_replays",
                         "http_threads",
                         "max_png_px",
                         "max_database_mb",
                         "max_event_streams_per_client",
                         "max_replay_map_cells",
                         "header_timeout_s",
                         "keep_alive_timeout_s",
                         "body_min_bytes_per_s",
                         "max_header_bytes",
                         "max_header_count",
                         "max_connections",
                         "event_heartbeat_s",
                         "max_connections_per_client",
                         "max_job_genes"})) {
      int64_t body = static_cast<int64_t>(m.max_body_bytes);
      l.integer_in("max_body_bytes", body, 1024, 64 << 20);
      m.max_body_bytes = static_cast<size_t>(body);
      read_int(l, "max_queued_jobs", m.max_queued_jobs, 1, 100000);
      read_int(l, "max_page_size", m.max_page_size, 1, 100000);
      read_int(l, "default_page_size", m.default_page_size, 1, 100000);
      read_int(l, "max_event_streams", m.max_event_streams, 1, 10000);
      read_int(l, "max_event_streams_per_client", m.max_event_streams_per_client, 1, 10000);
      read_int(l, "max_replay_runs", m.max_replay_runs, 1, 100000);
      l.number_in("max_replay_robot_steps", m.max_replay_robot_steps, 1, 1e12);
      l.number_in("max_replay_map_cells", m.max_replay_map_cells, 1, 1e10);
      read_int(l, "max_queued_replays", m.max_queued_replays, 1, 100000);
      read_int(l, "http_threads", m.http_threads, 2, 1024);
      read_int(l, "max_png_px", m.max_png_px, 16, 16384);
      read_int(l, "max_database_mb", m.max_database_mb, 0, 16 << 20);
      l.number_in("header_timeout_s", m.header_timeout_s, 0.1, 600);
      l.number_in("keep_alive_timeout_s", m.keep_alive_timeout_s, 0.1, 3600);
      l.number_in("event_heartbeat_s", m.event_heartbeat_s, 0.1, 3600);
      l.number_in("body_min_bytes_per_s", m.body_min_bytes_per_s, 1, 1e9);
      read_int(l, "max_header_bytes", m.max_header_bytes, 1024, 1 << 20);
      read_int(l, "max_header_count", m.max_header_count, 8, 10000);
      read_int(l, "max_connections", m.max_connections, 16, 1 << 20);
      read_int(l, "max_connections_per_client", m.max_connections_per_client, 4, 1 << 20);
      l.number_in("max_job_genes", m.max_job_genes, 1, 1e10);
      if (m.max_connections_per_client > m.max_connections)
        l.problem("max_connections_per_client", "must not exceed max_connections");
      if (m.max_event_streams > m.http_threads - 8)
        l.problem("max_event_streams", "must leave 8 of http_threads for other requests");
      if (m.default_page_size > m.max_page_size)
        l.problem("default_page_size", "must not exceed max_page_size");
    }
  }
  if (r.has("auth")) {
    Reader a(r.at("auth"), "auth", res.problems);
    if (a.expect_object({"token_file", "reads"})) {
      a.string("token_file", c.auth.token_file, false, 4096);
      a.boolean("reads", c.auth.reads);
    }
  }
  if (r.has("dds")) {
    Reader d(r.at("dds"), "dds", res.problems);
    DdsSettings& o = c.dds;
    if (d.expect_object({"enabled", "domain_id", "config_uri", "ros2", "poses"})) {
      d.boolean("enabled", o.enabled);
      read_int(d, "domain_id", o.domain_id, 0, kMaxDdsDomainId);
      d.string("config_uri", o.config_uri, false, 4096);
      d.boolean("ros2", o.ros2);
      if (d.has("poses")) {
        Reader p(d.at("poses"), "dds.poses", res.problems);
        if (p.expect_object({"every_steps", "realtime_factor"})) {
          read_int(p, "every_steps", o.poses_every_steps, 1, 1000000);
          p.number_in("realtime_factor", o.poses_realtime_factor, 0, 1000);
        }
      }
    }
  }
  return res;
}

}  // namespace

Result<ServerConfig> parse_server_config(std::string_view text) {
  return parse_with<ServerConfig>(text, server_from_json);
}

Result<ServerConfig> load_server_config(const std::string& path) {
  Result<ServerConfig> res;
  std::string text;
  if (!read_text_file(path, "server config", text, res.problems)) return res;
  res = parse_server_config(text);
  for (auto& p : res.problems) p.path = path + (p.path.empty() ? "" : ": " + p.path);
  return res;
}

}  // namespace swarm::config

#include "config/server_json.h"

#include <memory>

#include "config/field_table.h"
#include "config/json_reader.h"

namespace swarm::config {

namespace {

using C = ServerConfig;

std::shared_ptr<const Table<C>> limits_table() {
  auto t = std::make_shared<Table<C>>();
  t->doc = "Request, stream and connection limits.";
  auto& f = t->fields;
  // (in the order of the "allowed:" list an unknown key is told)
  f.push_back(ranged<C>("max_body_bytes", SWARM_AT(limits.max_body_bytes), closed(1024, 64 << 20),
                        "Larger requests get 413.")
                  .unit_is("bytes"));
  f.push_back(ranged<C>("max_queued_jobs", SWARM_AT(limits.max_queued_jobs), closed(1, 100000),
                        "Jobs not ended (queued, running, paused); then 429."));
  f.push_back(ranged<C>("max_page_size", SWARM_AT(limits.max_page_size), closed(1, 100000),
                        "Largest page."));
  f.push_back(ranged<C>("default_page_size", SWARM_AT(limits.default_page_size), closed(1, 100000),
                        "Page size when none is asked."));
  f.push_back(ranged<C>("max_event_streams", SWARM_AT(limits.max_event_streams), closed(1, 10000),
                        "Concurrent event streams; more get 429."));
  f.push_back(ranged<C>("max_replay_runs", SWARM_AT(limits.max_replay_runs), closed(1, 100000),
                        "Runs in one replay (arenas x seeds, x contenders for a suite, x (1 + "
                        "branches))."));
  f.push_back(ranged<C>("max_replay_robot_steps", SWARM_AT(limits.max_replay_robot_steps),
                        closed(1, 1e12), "Robots x steps x runs in one replay."));
  f.push_back(ranged<C>("max_queued_replays", SWARM_AT(limits.max_queued_replays),
                        closed(1, 100000), "Replays not ended."));
  f.push_back(ranged<C>("http_threads", SWARM_AT(limits.http_threads), closed(2, 1024),
                        "Requests handled at once (an event stream holds one)."));
  f.push_back(ranged<C>("max_png_px", SWARM_AT(limits.max_png_px), closed(16, 16384),
                        "Largest rendered image side.")
                  .unit_is("px"));
  f.push_back(ranged<C>("max_database_mb", SWARM_AT(limits.max_database_mb), closed(0, 16 << 20),
                        "Database quota (0: none): beyond it writes fail as on a full disk (507).")
                  .unit_is("MB"));
  f.push_back(ranged<C>("max_event_streams_per_client",
                        SWARM_AT(limits.max_event_streams_per_client), closed(1, 10000),
                        "Event streams from one remote address."));
  f.push_back(ranged<C>("max_replay_map_cells", SWARM_AT(limits.max_replay_map_cells),
                        closed(1, 1e10),
                        "Map cells x runs in one replay (its result holds them)."));
  f.push_back(ranged<C>("header_timeout_s", SWARM_AT(limits.header_timeout_s), closed(0.1, 600),
                        "A request's headers, from its first byte.")
                  .unit_is("s"));
  f.push_back(ranged<C>("keep_alive_timeout_s", SWARM_AT(limits.keep_alive_timeout_s),
                        closed(0.1, 3600), "Idle between requests, then closed.")
                  .unit_is("s"));
  f.push_back(ranged<C>("body_min_bytes_per_s", SWARM_AT(limits.body_min_bytes_per_s),
                        closed(1, 1e9), "A body's deadline: header_timeout_s + length / this.")
                  .unit_is("bytes/s"));
  f.push_back(ranged<C>("max_header_bytes", SWARM_AT(limits.max_header_bytes),
                        closed(1024, 1 << 20), "Request line and headers.")
                  .unit_is("bytes"));
  f.push_back(ranged<C>("max_header_count", SWARM_AT(limits.max_header_count), closed(8, 10000),
                        "Header lines."));
  f.push_back(ranged<C>("max_connections", SWARM_AT(limits.max_connections), closed(16, 1 << 20),
                        "Connections open at once."));
  f.push_back(ranged<C>("event_heartbeat_s", SWARM_AT(limits.event_heartbeat_s), closed(0.1, 3600),
                        "A quiet event stream writes a comment this often (so that a client that "
                        "left is noticed).")
                  .unit_is("s"));
  f.push_back(ranged<C>("max_connections_per_client", SWARM_AT(limits.max_connections_per_client),
                        closed(4, 1 << 20),
                        "Open at once from one remote address; more get 429 and are closed (at "
                        "most max_connections)."));
  f.push_back(ranged<C>("max_job_genes", SWARM_AT(limits.max_job_genes), closed(1, 1e10),
                        "Population x genes of one job (its checkpoint holds 8 bytes a gene); "
                        "beyond it a submission gets 400 naming evolution.population and "
                        "controller."));
  // the rules across fields (named in tests/contracts/rules.mjs)
  t->check = [](Reader& l, const C& c) {
    const ServerLimits& m = c.limits;
    if (m.max_connections_per_client > m.max_connections)
      l.problem("max_connections_per_client", "must not exceed max_connections");
    if (m.max_event_streams > m.http_threads - 8)
      l.problem("max_event_streams", "must leave 8 of http_threads for other requests");
    if (m.default_page_size > m.max_page_size)
      l.problem("default_page_size", "must not exceed max_page_size");
  };
  return t;
}

std::shared_ptr<const Table<C>> auth_table() {
  auto t = std::make_shared<Table<C>>();
  t->doc = "Access.";
  t->fields.push_back(text<C>("token_file", SWARM_AT(auth.token_file), 4096,
                              "A file holding the bearer token (empty: none; mutating calls then "
                              "need same-origin JSON only)."));
  t->fields.push_back(
      field<C>("reads", SWARM_AT(auth.reads), "The token is needed to read the API too."));
  return t;
}

std::shared_ptr<const Table<C>> dds_table() {
  auto poses = std::make_shared<Table<C>>();
  poses->doc = "Replay pose streams.";
  poses->fields.push_back(ranged<C>("every_steps", SWARM_AT(dds.poses_every_steps),
                                    closed(1, 1000000), "Publish every Nth step."));
  poses->fields.push_back(ranged<C>("realtime_factor", SWARM_AT(dds.poses_realtime_factor),
                                    closed(0, 1000),
                                    "Pace replays at this speed (0: as fast as possible)."));
  auto t = std::make_shared<Table<C>>();
  t->doc = "DDS topics.";
  t->fields.push_back(field<C>("enabled", SWARM_AT(dds.enabled), "Publish over DDS."));
  t->fields.push_back(
      ranged<C>("domain_id", SWARM_AT(dds.domain_id), closed(0, kMaxDdsDomainId), "DDS domain."));
  t->fields.push_back(text<C>("config_uri", SWARM_AT(dds.config_uri), 4096,
                              "A Cyclone DDS config URI (empty: $CYCLONEDDS_URI)."));
  t->fields.push_back(field<C>("ros2", SWARM_AT(dds.ros2), "Also publish ROS 2 types."));
  t->fields.push_back(section<C>("poses", poses));
  return t;
}

const Table<C>& server_table() {
  static const Table<C> table = [] {
    Table<C> t;
    t.doc =
        "swarmmapd's configuration file (--config FILE; configs/server.json holds the defaults). "
        "Flags override it.";
    t.fields.push_back(custom<C>(
        "schema_version", "1", {}, {{"const", 1}},
        [](Reader& r, C&) {
          int64_t version = 1;
          r.integer_in("schema_version", version, 1, 1);
        },
        [](const C&) { return nlohmann::json(1); }, "Always 1."));
    t.fields.push_back(text<C>("bind", SWARM_AT(bind), 64, "Address to listen on."));
    t.fields.push_back(
        ranged<C>("port", SWARM_AT(port), closed(0, 65535), "TCP port (0: any free one)."));
    t.fields.push_back(text<C>("data_dir", SWARM_AT(data_dir), 4096, "Where the database lives."));
    t.fields.push_back(ranged<C>("workers", SWARM_AT(workers), closed(0, 1024),
                                 "Evaluation threads (0: one per hardware thread)."));
    t.fields.push_back(ranged<C>("max_running_jobs", SWARM_AT(max_running_jobs), closed(1, 64),
                                 "Jobs evolving at once."));
    t.fields.push_back(
        text<C>("web_root", SWARM_AT(web_root), 4096, "The dashboard's directory (empty: none)."));
    t.fields.push_back(field<C>(
        "recordings", SWARM_AT(recordings),
        "Keep each generation's recorded trial and each replay run as an MCAP recording too (their "
        "recording.mcap downloads: ROS 2 messages for Foxglove and rosbag2, about 1 MB for 4 "
        "robots x 1000 steps)."));
    t.fields.push_back(ranged<C>(
        "recordings_every_generations", SWARM_AT(recordings_every_generations),
        closed(1, 1000000),
        "With recordings on, a job's generations 0, k, 2k, ... and its last are recorded (a "
        "recording is 1 to 4 MB: 100 generations of the report preset keep about 110 MB)."));
    t.fields.push_back(section<C>("limits", limits_table()));
    t.fields.push_back(section<C>("auth", auth_table()));
    t.fields.push_back(section<C>("dds", dds_table()));
    return t;
  }();
  return table;
}

Result<ServerConfig> server_from_json(const json& j) {
  Result<ServerConfig> res;
  Reader r(j, "", res.problems);
  read_table(r, server_table(), res.value);
  return res;
}

}  // namespace

Schema server_config_schema() {
  return document_schema("server-config.json", "swarmmapd configuration", server_table(), C{});
}

std::string server_config_fields_markdown() {
  return fields_markdown(server_table(), C{});
}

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

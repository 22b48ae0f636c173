// configs/server.json: where swarmmapd listens and stores, how many threads it uses and the
// limits it enforces. Command-line flags override the file.
#pragma once

#include <string>
#include <string_view>

#include "config/json_reader.h"
#include "swarm/base.h"

namespace swarm::config {

struct ServerLimits {
  size_t max_body_bytes = 1 << 20;  // larger requests get 413
  int max_queued_jobs = 100;        // jobs not ended (queued, running, paused); then 429
  int max_page_size = 1000;
  int default_page_size = 50;
  int max_event_streams = 32;            // concurrent SSE clients; more get 429
  int max_event_streams_per_client = 8;  // from one remote address
  // a quiet event stream writes a comment this often, so that a client that left is noticed
  double event_heartbeat_s = 5;
  int max_replay_runs = 500;            // arenas x seeds (x contenders, suites) in one replay
  double max_replay_robot_steps = 5e7;  // robots x steps x runs in one replay
  double max_replay_map_cells = 2e7;    // map cells x runs in one replay (its result holds them)
  int max_queued_replays = 100;
  // population x genes of one job (what its checkpoint holds: 8 bytes a gene; 4e6 is 32 MB):
  // beyond it a submission gets 400 naming evolution.population and controller
  double max_job_genes = 4e6;
  int http_threads = 48;  // requests handled at once (SSE streams hold one each)
  // Connections (api/guarded_server.h): read by one loop, so that slow or idle clients hold no
  // thread; beyond these they get 408, 431 or 503.
  double header_timeout_s = 5;           // a request's headers, from its first byte
  double keep_alive_timeout_s = 5;       // idle between requests, then closed
  double body_min_bytes_per_s = 16384;   // a body's deadline: header_timeout_s + length / this
  int max_header_bytes = 16384;          // request line and headers
  int max_header_count = 64;             // header lines
  int max_connections = 1024;            // open at once
  int max_connections_per_client = 256;  // open at once from one remote address
  int max_png_px = 4096;                 // reserved for rendered images
  // the database's size quota (0 = none): beyond it writes fail as on a full disk (507)
  int max_database_mb = 10240;
};

struct AuthConfig {
  std::string token_file;  // empty: no token (mutating calls need same-origin JSON only)
  bool reads = false;      // the token is needed to read the API too
  std::string token;       // read from token_file by swarmmapd (never from JSON)
};

// The server file's "dds" section (the DDS module's own dds::DdsOptions are made from it by
// app/dds_bridge.h: the config module knows no DDS).
struct DdsSettings {
  bool enabled = true;
  int domain_id = 0;
  std::string config_uri;  // "" = $CYCLONEDDS_URI
  bool ros2 = true;
  int poses_every_steps = 1;
  double poses_realtime_factor = 0;
};
constexpr int kMaxDdsDomainId = 230;  // (dds::kMaxDomainId: app/dds_bridge.cc checks they agree)

struct ServerConfig {
  std::string bind = "127.0.0.1";
  int port = 8080;  // 0 = any free port (printed at start)
  std::string data_dir = "data";
  int workers = 0;  // evaluation threads; 0 = all cores
  int max_running_jobs = 1;
  std::string web_root = "web";
  // each generation's recorded trial and each replay run kept as an MCAP recording too
  bool recordings = true;
  int recordings_every_generations = 1;  // of a job's generations: 0, k, 2k, ... and the last
  ServerLimits limits;
  AuthConfig auth;
  DdsSettings dds;
};

Result<ServerConfig> parse_server_config(std::string_view text);
Result<ServerConfig> load_server_config(const std::string& path);

// From the file's field table (server_json.cc): its JSON Schema (docs/schemas/server-config.json)
// and its docs' field table (docs/operations.md).
Schema server_config_schema();
std::string server_config_fields_markdown();

}  // namespace swarm::config

// Tests for server/dds: swarmmapd (or `swarmmap evolve --dds`) publishes while a separate
// `swarmmap sub` process receives, over the loopback configuration, each test on a domain of its
// own: late joiners get the latest map and progress, the map equals the REST API's cell for
// cell, the ROS 2 topics carry the ROS type names, replays stream poses.
#include <gtest/gtest.h>
#include <httplib.h>
#include <sqlite3.h>

#include <array>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>

#include "child_process.h"
#include "dds/participant.h"

namespace {

using nlohmann::json;
using swarm::testing::CommandRun;
using swarm::testing::read_file;
const auto run = swarm::testing::run_command;
namespace fs = std::filesystem;

fs::path temp_path(const std::string& name) {
  return swarm::testing::temp_path("swarmmap_dds", name);
}

// A command line in the background.
class Process : public swarm::testing::ChildProcess {
 public:
  Process(const std::string& cmd, const fs::path& log) : ChildProcess(shell(cmd), log) {}
  int wait(double timeout_s) { return exit_code(timeout_s); }
};

std::string bin(const std::string& name) {
  return swarm::testing::binary(name);
}

// swarmmapd on `domain` with the built-in loopback DDS configuration.
class Server {
 public:
  // `data`: a data directory to keep (empty: a fresh one)
  Server(const std::string& name, int domain, const fs::path& data = {})
      : proc_(bin("swarmmapd") + " --port 0 --workers 2 --data-dir " +
                  (data.empty() ? temp_path(name + "_data") : data).string() + " --dds-domain " +
                  std::to_string(domain),
              temp_path(name + "_log")) {
    port_ = proc_.wait_for_port();
  }
  int port() const { return port_; }
  json get(const std::string& path) {
    httplib::Client c("127.0.0.1", port_);
    auto r = c.Get(path.c_str());
    return r ? json::parse(r->body, nullptr, false) : json();
  }
  json post(const std::string& path, const std::string& body) {
    httplib::Client c("127.0.0.1", port_);
    auto r = c.Post(path.c_str(), body, "application/json");
    return r ? json::parse(r->body, nullptr, false) : json();
  }
  json wait_state(const std::string& path, const std::string& state) {
    json j;
    for (int i = 0; i < 6000; ++i) {
      j = get(path);
      if (j.value("state", "") == state) return j;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ADD_FAILURE() << path << " never " << state << ": " << j.dump().substr(0, 300);
    return j;
  }
  std::string log() const { return proc_.log(); }
  int stop() {
    proc_.signal(SIGINT);
    return proc_.wait(30);
  }

 private:
  Process proc_;
  int port_ = 0;
};

std::string sub(int domain, const std::string& args) {
  return bin("swarmmap") + " sub --domain " + std::to_string(domain) + " " + args;
}

TEST(Dds, ALateSubscriberGetsTheLatestMapEqualToTheRestApis) {
  constexpr int kDomain = 151;
  Server s("late", kDomain);
  ASSERT_GT(s.port(), 0) << s.log();
  const std::string id = s.post(
      "/v1/jobs", read_file(std::string(SWARM_SOURCE_DIR) + "/configs/jobs/quick.json"))["id"];
  s.wait_state("/v1/jobs/" + id, "SUCCEEDED");
  // subscribed only now: transient-local QoS hands over the last sample
  const fs::path received = temp_path("late_map.json"), png = temp_path("late_map.png");
  const CommandRun m = run(sub(kDomain, "--topic map --job " + id + " --once --timeout 20 --json " +
                                            received.string() + " --png " + png.string()));
  ASSERT_EQ(m.code, 0) << m.output;
  EXPECT_NE(m.output.find("type swarmmap::SharedMap"), std::string::npos) << m.output;
  const json got = json::parse(read_file(received));
  const json served = s.get("/v1/jobs/" + id + "/map");
  EXPECT_EQ(got["generation"], 7);
  EXPECT_EQ(got["generation"], served["generation"]);
  EXPECT_EQ(got["width"], served["width"]);
  EXPECT_EQ(got["height"], served["height"]);
  EXPECT_EQ(got["resolution_m"], served["resolution_m"]);
  EXPECT_EQ(got["origin_m"], served["origin_m"]);
  ASSERT_EQ(got["cells"].size(), served["cells"].size());
  EXPECT_EQ(got["cells"], served["cells"]);  // cell for cell
  const json metrics = s.get("/v1/jobs/" + id + "/metrics?generation=7");
  EXPECT_EQ(got["coverage"], metrics["trials"][0]["coverage"]);  // the first trial's map
  EXPECT_GT(fs::file_size(png), 100u);

  const CommandRun p =
      run(sub(kDomain, "--topic progress --job " + id + " --until-done --timeout 20"));
  ASSERT_EQ(p.code, 0) << p.output;
  EXPECT_NE(p.output.find("progress " + id + " SUCCEEDED generation 8/8"), std::string::npos)
      << p.output;
  // nothing for a job that does not exist: a timeout, exit 3
  const CommandRun none = run(sub(kDomain, "--topic map --job job-999999 --once --timeout 1"));
  EXPECT_EQ(none.code, 3) << none.output;
  EXPECT_NE(none.output.find("timed out"), std::string::npos);
}

// Runs `spec` on `s` to its end and takes its last progress sample with `swarmmap sub` (the
// job's id, the sample and the subscriber's run).
struct FinalProgress {
  std::string id;
  json sample;
  CommandRun sub;
};
FinalProgress final_progress(Server& s, int domain, const json& spec, const std::string& tag) {
  FinalProgress out;
  const json posted = s.post("/v1/jobs", spec.dump());
  EXPECT_TRUE(posted.contains("id")) << posted.dump();
  if (!posted.contains("id")) return out;
  out.id = posted["id"];
  s.wait_state("/v1/jobs/" + out.id, "SUCCEEDED");
  const fs::path received = temp_path(tag + "_progress.json");
  out.sub = run(sub(domain, "--topic progress --job " + out.id +
                                " --until-done --timeout 20 --json " + received.string()));
  EXPECT_EQ(out.sub.code, 0) << out.sub.output;
  if (out.sub.code == 0) out.sample = json::parse(read_file(received));
  return out;
}

TEST(Dds, ProgressNamesTheValidationChampionAsTheRestApiDoes) {
  constexpr int kDomain = 161;
  Server s("champion", kDomain);
  ASSERT_GT(s.port(), 0) << s.log();
  json spec = json::parse(read_file(std::string(SWARM_SOURCE_DIR) + "/configs/jobs/quick.json"));
  spec["swarm"]["robots"] = 4;
  spec["sensors"]["rab"]["enabled"] = true;
  spec["evolution"]["generations"] = 4;
  spec["evolution"]["validation"] = {
      {"suite", "validation_floors"}, {"every", 2}, {"top", 2}, {"seeds", 1}};
  const FinalProgress f = final_progress(s, kDomain, spec, "champion");
  ASSERT_EQ(f.sub.code, 0);
  const std::string& id = f.id;
  const json& got = f.sample;
  const CommandRun& p = f.sub;
  const json served = s.get("/v1/jobs/" + id + "/validations");
  ASSERT_TRUE(served.contains("champion")) << served.dump();
  EXPECT_EQ(got["champion_generation"], served["champion"]["generation"]);
  EXPECT_EQ(got["champion_score"], served["champion"]["score"]);
  EXPECT_NE(p.output.find("champion generation"), std::string::npos) << p.output;
}

TEST(Dds, ProgressCarriesAMapElitesArchivesQdScoreAndFilledShare) {
  constexpr int kDomain = 162;
  Server s("map_elites", kDomain);
  ASSERT_GT(s.port(), 0) << s.log();
  json spec = json::parse(read_file(std::string(SWARM_SOURCE_DIR) + "/configs/jobs/quick.json"));
  spec["evolution"] = {
      {"algorithm", "map_elites"},
      {"population", 8},
      {"generations", 3},
      {"archive", {{"descriptors", {"connected_fraction", "path_length_m"}}, {"bins", {5, 5}}}}};
  const FinalProgress f = final_progress(s, kDomain, spec, "qd");
  ASSERT_EQ(f.sub.code, 0);
  const std::string& id = f.id;
  const json& got = f.sample;
  const json served = s.get("/v1/jobs/" + id + "/archive");
  EXPECT_EQ(got["qd_score"], served["qd_score"]);
  EXPECT_EQ(got["filled_share"], served["filled_share"]);
  EXPECT_GT(got["filled_share"].get<double>(), 0.0);
}

TEST(Dds, AfterARestartALateSubscriberGetsTheStoredMap) {
  // the map of a job that finished before the restart comes from its stored record: the same
  // cells as the REST API's (and as before the restart), nothing simulated
  constexpr int kDomain = 156;
  const fs::path data = temp_path("restart_data");
  std::string id;
  json before;
  {
    Server s("restart1", kDomain, data);
    ASSERT_GT(s.port(), 0) << s.log();
    id = s.post("/v1/jobs",
                read_file(std::string(SWARM_SOURCE_DIR) + "/configs/jobs/quick.json"))["id"];
    s.wait_state("/v1/jobs/" + id, "SUCCEEDED");
    before = s.get("/v1/jobs/" + id + "/map");
    ASSERT_EQ(s.stop(), 0) << s.log();
  }
  Server s("restart2", kDomain, data);
  ASSERT_GT(s.port(), 0) << s.log();
  const fs::path received = temp_path("restart_map.json");
  const CommandRun m = run(
      sub(kDomain, "--topic map --job " + id + " --once --timeout 20 --json " + received.string()));
  ASSERT_EQ(m.code, 0) << m.output << s.log();
  const json got = json::parse(read_file(received));
  EXPECT_EQ(got["generation"], 7);
  EXPECT_EQ(got["cells"], before["cells"]);
  EXPECT_EQ(got["cells"], s.get("/v1/jobs/" + id + "/map")["cells"]);
  const CommandRun p =
      run(sub(kDomain, "--topic progress --job " + id + " --until-done --timeout 20"));
  EXPECT_NE(p.output.find("progress " + id + " SUCCEEDED generation 8/8"), std::string::npos)
      << p.output;
}

// A job whose latest generation and its recorded trial are damaged: swarmmapd with DDS on still
// starts (republishing the stored maps read them and the DataLoss ended it at every start), the
// job's progress still goes out, and the damage answers DATA_LOSS over REST.
TEST(Dds, ADamagedRecordDoesNotStopTheStartWithDdsOn) {
  constexpr int kDomain = 157;
  const fs::path data = temp_path("damaged_dds_data");
  std::string id;
  {
    Server s("damaged_dds1", kDomain, data);
    ASSERT_GT(s.port(), 0) << s.log();
    id = s.post("/v1/jobs",
                read_file(std::string(SWARM_SOURCE_DIR) + "/configs/jobs/quick.json"))["id"];
    s.wait_state("/v1/jobs/" + id, "SUCCEEDED");
    ASSERT_EQ(s.stop(), 0) << s.log();
  }
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open((data / "swarmmap.db").c_str(), &db), SQLITE_OK);
    for (const char* table : {"generations", "generation_results"}) {
      const std::string sql = std::string("UPDATE ") + table +
                              " SET crc = crc + 1 WHERE job_id = '" + id + "' AND generation = 7";
      ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
    }
    sqlite3_close(db);
  }
  Server s("damaged_dds2", kDomain, data);
  ASSERT_GT(s.port(), 0) << s.log();
  EXPECT_EQ(s.get("/healthz")["status"], "ok") << s.log();
  EXPECT_EQ(s.get("/v1/jobs/" + id + "/map")["error"]["status"], "DATA_LOSS");
  const CommandRun p =
      run(sub(kDomain, "--topic progress --job " + id + " --until-done --timeout 20"));
  EXPECT_NE(p.output.find("progress " + id + " SUCCEEDED generation 8/8"), std::string::npos)
      << p.output << s.log();
}

TEST(Dds, Ros2TopicsCarryRosTypesAndAValidGrid) {
  constexpr int kDomain = 152;
  Server s("ros", kDomain);
  ASSERT_GT(s.port(), 0) << s.log();
  const std::string id = s.post(
      "/v1/jobs", read_file(std::string(SWARM_SOURCE_DIR) + "/configs/jobs/quick.json"))["id"];
  s.wait_state("/v1/jobs/" + id, "SUCCEEDED");
  const fs::path received = temp_path("ros_map.json");
  const CommandRun m =
      run(sub(kDomain, "--topic ros-map --once --timeout 20 --json " + received.string()));
  ASSERT_EQ(m.code, 0) << m.output;
  EXPECT_NE(m.output.find("writer on rt/swarmmap/map: type nav_msgs::msg::dds_::OccupancyGrid_"),
            std::string::npos)
      << m.output;
  const json got = json::parse(read_file(received));
  EXPECT_EQ(got["frame_id"], "map");
  EXPECT_EQ(got["orientation"], json::array({0.0, 0.0, 0.0, 1.0}));  // a valid quaternion
  EXPECT_EQ(got["data_length"].get<size_t>(),
            got["width"].get<size_t>() * got["height"].get<size_t>());
  EXPECT_EQ(got["cells"], s.get("/v1/jobs/" + id + "/map")["cells"]);
  const CommandRun p = run(sub(kDomain, "--topic ros-progress --once --timeout 20"));
  ASSERT_EQ(p.code, 0) << p.output;
  EXPECT_NE(p.output.find("type std_msgs::msg::dds_::String_"), std::string::npos) << p.output;
  EXPECT_NE(p.output.find("SUCCEEDED"), std::string::npos) << p.output;
}

TEST(Dds, ReplaysStreamPosesWithLinks) {
  constexpr int kDomain = 153;
  Server s("poses", kDomain);
  ASSERT_GT(s.port(), 0) << s.log();
  // volatile topics: the subscribers must be there before the replay starts
  Process own(sub(kDomain, "--topic poses --count 150 --timeout 60"), temp_path("poses_sub"));
  Process ros(sub(kDomain, "--topic ros-poses --count 150 --timeout 60"),
              temp_path("poses_ros_sub"));
  ASSERT_TRUE(own.wait_for("writer on swarmmap/poses", 30)) << own.log();
  ASSERT_TRUE(ros.wait_for("writer on rt/swarmmap/poses", 30)) << ros.log();
  const json r = s.post("/v1/replays", R"({"controller": "braitenberg", "arenas": ["empty"],
                                          "robots": 6, "steps": 200, "seeds": [3]})");
  ASSERT_TRUE(r.contains("id")) << r.dump();
  EXPECT_EQ(own.wait(60), 0) << own.log();
  EXPECT_EQ(ros.wait(60), 0) << ros.log();
  const std::string text = own.log();
  // (the first steps may go out before the writer has matched the new reader)
  EXPECT_NE(text.find("poses " + r["id"].get<std::string>() + " run 0 empty seed 3 step "),
            std::string::npos)
      << text.substr(0, 500);
  // the robots start close together with R&B on: some steps carry links
  EXPECT_TRUE(std::regex_search(text, std::regex("robots 6 links [1-9]"))) << text.substr(0, 500);
  EXPECT_NE(text.find("links"), std::string::npos);
  EXPECT_NE(ros.log().find("ros-poses frame map poses 6"), std::string::npos) << ros.log();
  s.wait_state("/v1/replays/" + r["id"].get<std::string>() + "?view=BASIC", "SUCCEEDED");
  httplib::Client c("127.0.0.1", s.port());
  auto metrics = c.Get("/metrics");
  ASSERT_TRUE(metrics);
  EXPECT_NE(metrics->body.find("swarmmap_dds_samples_total{kind=\"poses\"} 200"), std::string::npos)
      << metrics->body;
  EXPECT_NE(metrics->body.find("swarmmap_dds_write_failures_total 0"), std::string::npos);
}

TEST(Dds, EvolveWithDdsPublishesTheSameTopics) {
  constexpr int kDomain = 154;
  Process progress(sub(kDomain, "--topic progress --until-done --timeout 90"),
                   temp_path("cli_sub"));
  Process maps(sub(kDomain, "--topic map --generation 7 --timeout 90"), temp_path("cli_maps"));
  // the readers must exist before the CLI starts: its writers are transient-local, but leave
  // when it ends
  ASSERT_TRUE(progress.wait_for("swarmmap sub: reading", 30)) << progress.log();
  ASSERT_TRUE(maps.wait_for("swarmmap sub: reading", 30)) << maps.log();
  const CommandRun evolve =
      run(bin("swarmmap") + " evolve quick --quiet --dds --dds-domain " + std::to_string(kDomain) +
          " --out " + temp_path("cli_out").string());
  ASSERT_EQ(evolve.code, 0) << evolve.output;
  EXPECT_NE(evolve.output.find("DDS: publishing job cli-"), std::string::npos);
  EXPECT_EQ(progress.wait(90), 0) << progress.log();
  EXPECT_NE(progress.log().find("SUCCEEDED generation 8/8"), std::string::npos) << progress.log();
  EXPECT_EQ(maps.wait(90), 0) << maps.log();
  EXPECT_NE(maps.log().find("map cli-"), std::string::npos) << maps.log();
}

TEST(Dds, BuiltInConfigIsTheShippedLoopbackFile) {
  // the file without its comments, header and layout whitespace
  std::string file = read_file(std::string(SWARM_SOURCE_DIR) + "/configs/cyclonedds-loopback.xml");
  for (size_t a; (a = file.find("<!--")) != std::string::npos;)
    file.erase(a, file.find("-->", a) + 3 - a);
  file.erase(0, file.find("<CycloneDDS"));
  std::string compact;
  bool in_tag = false;
  for (char c : file) {
    if (c == '<') in_tag = true;
    if (c == '>') in_tag = false;
    if (!in_tag && (c == ' ' || c == '\n')) continue;
    compact += c;
  }
  EXPECT_EQ(compact, swarm::dds::kLoopbackConfig);
}

}  // namespace

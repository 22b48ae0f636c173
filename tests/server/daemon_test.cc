// Tests for server/daemon: swarmmapd as a process. Killed with SIGKILL in the middle of a job,
// or stopped with SIGINT, it resumes at the next start and ends with exactly the history of an
// uninterrupted `swarmmap evolve` of the same spec. Bad start-ups fail with a clear message.
#include <arpa/inet.h>
#include <gtest/gtest.h>

#include <netinet/in.h>
#include <png.h>
#include <sqlite3.h>
#include <sys/socket.h>
#include <unistd.h>
#include <cstring>

#include <httplib.h>
#include <algorithm>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "child_process.h"
#include "daemon_helpers.h"

namespace {

using nlohmann::json;
using swarm::testing::read_file;
using namespace swarm::testing::daemon;
namespace fs = std::filesystem;

// Runs `spec` in swarmmapd, SIGKILLs it after 3 generations, restarts it on the same data and
// expects the history the CLI gives without interruption.
void kill_resume_and_compare(const std::string& spec, const std::string& tag) {
  const fs::path data = temp_path(tag + "_data");
  std::string id;
  int killed_at = 0;
  {
    Daemon d(data, temp_path(tag + "_log1"));
    const int port = d.wait_for_port();
    ASSERT_GT(port, 0) << d.log();
    int status = 0;
    id = post(port, "/v1/jobs", spec, &status)["id"];
    ASSERT_EQ(status, 201);
    const json j = wait_until(port, id, [](const json& j) { return j["generation"] >= 3; });
    d.signal(SIGKILL);
    EXPECT_EQ(d.exit_code(10), 128 + SIGKILL);
    killed_at = j["generation"];
  }
  Daemon d(data, temp_path(tag + "_log2"));
  const int port = d.wait_for_port();
  ASSERT_GT(port, 0) << d.log();
  const json resumed = get(port, "/v1/jobs/" + id);
  ASSERT_LT(resumed["generation"].get<int>(), 60) << "the job ended before the kill";
  EXPECT_GE(resumed["generation"].get<int>(), killed_at);  // nothing committed was lost
  wait_until(port, id, [](const json& j) { return j["state"] == "SUCCEEDED"; });
  expect_same_history(port, id, cli_evolve(spec, temp_path(tag + "_cli")));
}

TEST(Daemon, RecoversFromSigkillWithTheUninterruptedHistory) {
  kill_resume_and_compare(long_spec(), "kill");
}

TEST(Daemon, PagmoAlgorithmsResumeFromSigkillBitForBit) {
  // their checkpoint holds the algorithm's state (CMA-ES, xNES: mean, covariance, step size,
  // generator; NSGA-II: its generator and the population it selects from)
  for (const char* algorithm : {"cmaes", "xnes", "nsga2"}) {
    SCOPED_TRACE(algorithm);
    json spec = json::parse(long_spec());
    spec["evolution"] = {{"algorithm", algorithm}, {"population", 12}, {"generations", 60}};
    kill_resume_and_compare(spec.dump(), std::string("kill_") + algorithm);
  }
}

TEST(Daemon, ValidationScoresAndTheChampionResumeFromSigkillBitForBit) {
  // validated every 4 generations on a shipped suite: what was validated before the kill and
  // after the restart is what an uninterrupted `swarmmap evolve` validated, and the same champion
  json spec = json::parse(long_spec());
  spec["swarm"]["robots"] = 4;
  spec["evolution"]["validation"] = {
      {"suite", "validation_floors"}, {"every", 4}, {"top", 2}, {"seeds", 1}};
  kill_resume_and_compare(spec.dump(), "kill_validation");
}

TEST(Daemon, AMapElitesArchiveResumesFromSigkillBitForBit) {
  // its checkpoint holds the archive, the waiting challengers and the re-evaluation slots; the
  // stored changes rebuild the archive `swarmmap evolve` ends with, uninterrupted
  json spec = json::parse(long_spec());
  spec["evolution"] = {
      {"algorithm", "map_elites"},
      {"population", 12},
      {"generations", 60},
      {"archive", {{"descriptors", {"connected_fraction", "path_length_m"}}, {"bins", {6, 6}}}}};
  kill_resume_and_compare(spec.dump(), "kill_map_elites");
}

TEST(Daemon, ABackupTakenWhileAJobRunsResumesToTheUninterruptedHistory) {
  const fs::path data = temp_path("backup_data");
  const fs::path copy = temp_path("backup_copy");
  fs::create_directories(copy);
  const std::string spec = long_spec();
  std::string id;
  {
    Daemon d(data, temp_path("backup_log1"));
    const int port = d.wait_for_port();
    ASSERT_GT(port, 0) << d.log();
    int status = 0;
    id = post(port, "/v1/jobs", spec, &status)["id"];
    ASSERT_EQ(status, 201);
    wait_until(port, id, [](const json& j) { return j["generation"] >= 3; });
    const swarm::testing::CommandRun b = swarm::testing::run_command(
        swarm::testing::binary("swarmmapd") + " --backup " + (copy / "swarmmap.db").string() +
        " --data-dir " + data.string());
    EXPECT_EQ(b.code, 0) << b.output;
    EXPECT_NE(b.output.find("integrity check ok"), std::string::npos) << b.output;
    // never over an existing file
    const swarm::testing::CommandRun again = swarm::testing::run_command(
        swarm::testing::binary("swarmmapd") + " --backup " + (copy / "swarmmap.db").string() +
        " --data-dir " + data.string());
    EXPECT_EQ(again.code, 1) << again.output;
    EXPECT_NE(again.output.find("exists"), std::string::npos) << again.output;
    const json j = get(port, "/v1/jobs/" + id);
    ASSERT_LT(j["generation"].get<int>(), 60) << "the job ended before the backup was checked";
    d.signal(SIGKILL);
    EXPECT_EQ(d.exit_code(10), 128 + SIGKILL);
  }
  // the copy is a database of its own: the job resumes from the checkpoint it holds
  Daemon d(copy, temp_path("backup_log2"));
  const int port = d.wait_for_port();
  ASSERT_GT(port, 0) << d.log();
  wait_until(port, id, [](const json& j) { return j["state"] == "SUCCEEDED"; });
  expect_same_history(port, id, cli_evolve(spec, temp_path("backup_cli")));
}

TEST(Daemon, SigintCheckpointsStopsAndResumes) {
  const fs::path data = temp_path("int_data");
  const std::string spec = long_spec();
  std::string id;
  {
    Daemon d(data, temp_path("int_log1"));
    const int port = d.wait_for_port();
    ASSERT_GT(port, 0) << d.log();
    id = post(port, "/v1/jobs", spec)["id"];
    wait_until(port, id, [](const json& j) { return j["generation"] >= 2; });
    d.signal(SIGINT);
    EXPECT_EQ(d.exit_code(30), 0) << d.log();
    EXPECT_NE(d.log().find("swarmmapd: stopped"), std::string::npos) << d.log();
  }
  Daemon d(data, temp_path("int_log2"));
  const int port = d.wait_for_port();
  ASSERT_GT(port, 0) << d.log();
  wait_until(port, id, [](const json& j) { return j["state"] == "SUCCEEDED"; });
  expect_same_history(port, id, cli_evolve(spec, temp_path("int_cli")));
}

TEST(Daemon, SubmitFlagIsIdempotentAcrossRestarts) {
  const fs::path data = temp_path("submit_data");
  std::string second_log;
  for (int run = 0; run < 2; ++run) {
    Daemon d(data, temp_path("submit_log" + std::to_string(run)), {"--submit", "quick"});
    const int port = d.wait_for_port();
    ASSERT_GT(port, 0) << d.log();
    const json list = get(port, "/v1/jobs");
    EXPECT_EQ(list["total_size"], 1) << list.dump();
    d.signal(SIGTERM);
    EXPECT_EQ(d.exit_code(60), 0) << d.log();
    second_log = d.log();
  }
  EXPECT_NE(second_log.find("already have job job-000001"), std::string::npos) << second_log;
}

TEST(Daemon, LogsEachJobsStartGenerationsAndEndAsJsonLines) {
  const fs::path log = temp_path("json_log");
  Daemon d(temp_path("json"), log, {"--log-format", "json", "--log-every", "1"});
  const int port = d.wait_for_port();
  ASSERT_GT(port, 0);
  std::string spec = long_spec();
  spec.replace(spec.find("\"generations\": 60"), 17, "\"generations\": 3");
  int status = 0;
  const json job = post(port, "/v1/jobs", spec, &status);
  ASSERT_EQ(status, 201) << job.dump();
  const std::string id = job["id"];
  wait_until(port, id, [](const json& j) { return j["state"] == "SUCCEEDED"; });
  ASSERT_TRUE(d.wait_for("\"job_ended\"", 30)) << d.log();
  std::vector<json> events;
  std::istringstream lines(d.log());
  for (std::string line; std::getline(lines, line);)
    if (!line.empty() && line[0] == '{') events.push_back(json::parse(line));
  std::vector<std::string> seen;
  for (const json& e : events)
    if (e.value("subject", "") == id) seen.push_back(e["event"]);
  EXPECT_EQ(seen, (std::vector<std::string>{"job_started", "generation", "generation", "generation",
                                            "job_ended"}));
  for (const json& e : events)
    if (e["event"] == "job_ended") {
      EXPECT_EQ(e["state"], "SUCCEEDED");
      EXPECT_EQ(e["generation"], 3);
      EXPECT_TRUE(e.contains("time"));
    }
}

TEST(Daemon, HelpListsEveryFlagAndExitsZero) {
  swarm::testing::ChildProcess help({swarm::testing::binary("swarmmapd"), "--help"},
                                    temp_path("help_log"));
  EXPECT_EQ(help.exit_code(30), 0);
  for (const char* flag :
       {"--config", "--bind", "--port", "--data-dir", "--workers", "--max-running-jobs",
        "--web-root", "--submit", "--dds ", "--dds-domain", "--dds-config", "--token-file",
        "--auth-reads", "--insecure-no-token", "--backup", "exit codes"})
    EXPECT_NE(help.log().find(flag), std::string::npos) << flag << " in\n" << help.log();
}

TEST(Daemon, BadStartupsFailWithAClearMessage) {
  {
    const fs::path data = temp_path("garbage");
    fs::create_directories(data);
    std::ofstream(data / "swarmmap.db") << "not a database at all, but someone's file\n";
    const fs::path log = temp_path("garbage_log");
    Daemon d(data, log);
    EXPECT_EQ(d.exit_code(30), 1);
    EXPECT_NE(d.log().find("is not a swarmmap database"), std::string::npos) << d.log();
    EXPECT_EQ(read_file(data / "swarmmap.db"), "not a database at all, but someone's file\n");
  }
  {
    const fs::path log = temp_path("port_log");
    Daemon d(temp_path("port"), log, {"--port", "99999"});
    EXPECT_EQ(d.exit_code(30), 2);
    EXPECT_NE(d.log().find("--port"), std::string::npos) << d.log();
    EXPECT_EQ(d.log().find("given twice"), std::string::npos) << d.log();
  }
  {
    const fs::path log = temp_path("log_format_log");
    Daemon d(temp_path("log_format"), log, {"--log-format", "xml"});
    EXPECT_EQ(d.exit_code(30), 2);
    EXPECT_NE(d.log().find("--log-format"), std::string::npos) << d.log();
  }
  {
    const fs::path log = temp_path("config_log");
    Daemon d(temp_path("config"), log, {"--config", "/nonexistent/server.json"});
    EXPECT_EQ(d.exit_code(30), 2);
    EXPECT_NE(d.log().find("--config"), std::string::npos) << d.log();
  }
  {
    // anyone on the network could act: refused without a token unless said so
    const fs::path log = temp_path("open_bind_log");
    Daemon d(temp_path("open_bind"), log, {"--bind", "0.0.0.0"});
    EXPECT_EQ(d.exit_code(30), 2);
    EXPECT_NE(d.log().find("a non-loopback address needs a token"), std::string::npos) << d.log();
  }
  {
    const fs::path token = temp_path("short_token");
    std::ofstream(token) << "short\n";
    const fs::path log = temp_path("short_token_log");
    Daemon d(temp_path("short_token_data"), log, {"--token-file", token.string()});
    EXPECT_EQ(d.exit_code(30), 2);
    EXPECT_NE(d.log().find("--token-file: token file"), std::string::npos) << d.log();
  }
  {
    const fs::path data = temp_path("twice");
    Daemon first(data, temp_path("twice_log1"));
    ASSERT_GT(first.wait_for_port(), 0);
    Daemon second(data, temp_path("twice_log2"));
    EXPECT_EQ(second.exit_code(30), 1);
    EXPECT_NE(second.log().find("in use by another swarmmapd"), std::string::npos) << second.log();
  }
  {
    // a second server on a port in use exits 1 naming it (no SO_REUSEPORT: it took half the
    // connections before), and the first goes on serving
    // (both on a named port: the kernel already refuses a port that the first got from port 0)
    const int free_port = [] {
      const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
      sockaddr_in a{};
      a.sin_family = AF_INET;
      a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      socklen_t len = sizeof a;
      ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
      ::close(fd);
      return static_cast<int>(ntohs(a.sin_port));
    }();
    Daemon first(temp_path("port_a"), temp_path("port_a_log"),
                 {"--port", std::to_string(free_port)});
    const int port = first.wait_for_port();
    ASSERT_EQ(port, free_port);
    Daemon second(temp_path("port_b"), temp_path("port_b_log"), {"--port", std::to_string(port)});
    EXPECT_EQ(second.exit_code(30), 1);
    EXPECT_NE(second.log().find("port " + std::to_string(port) + ": the port is in use"),
              std::string::npos)
        << second.log();
    EXPECT_EQ(get(port, "/healthz").value("status", ""), "ok");
  }
}

}  // namespace

namespace swarm::testing::daemon {
namespace {

// --workers 0 (all cores): the start-up line says how many, as the next one does (it said 0).
TEST(Daemon, TheStartLineSaysHowManyWorkersAllCoresAre) {
  Daemon d(temp_path("workers0"), temp_path("workers0_log"), {"--workers", "0"});
  ASSERT_GT(d.wait_for_port(), 0) << d.log();
  const std::string all = std::to_string(std::max(1u, std::thread::hardware_concurrency()));
  EXPECT_NE(d.log().find(" workers=" + all + "\n"), std::string::npos) << d.log();
  EXPECT_NE(d.log().find("all " + all + " cores"), std::string::npos) << d.log();
  EXPECT_EQ(d.log().find("workers=0"), std::string::npos) << d.log();
}

// One renderer, one orientation: the CLI's best_map.png is the server's map.png of the same
// genome's recorded trial, byte for byte (it was drawn upside down, without walls or paths).
TEST(Daemon, TheCliBestMapIsTheServersMapPicture) {
  std::string spec = long_spec();
  spec.replace(spec.find("\"generations\": 60"), 17, "\"generations\": 4");
  Daemon d(temp_path("samemap"), temp_path("samemap_log"));
  const int port = d.wait_for_port();
  ASSERT_GT(port, 0) << d.log();
  const std::string id = post(port, "/v1/jobs", spec)["id"];
  wait_until(port, id, [](const json& j) { return j["state"] == "SUCCEEDED"; });
  const fs::path cli_dir = temp_path("samemap_cli");
  const CliRun cli = cli_evolve(spec, cli_dir);
  httplib::Client c("127.0.0.1", port);
  auto png = c.Get(("/v1/jobs/" + id + "/map.png?generation=best").c_str());
  ASSERT_TRUE(png);
  ASSERT_EQ(png->status, 200) << png->body;
  EXPECT_EQ(get(port, "/v1/jobs/" + id + "/metrics?generation=best")["generation"],
            cli.best_generation);
  const std::string file = read_file(cli_dir / "out" / "best_map.png");
  // the same picture: its size, and all but a few pixels (the store keeps a trial's poses as
  // float32, so a robot's disc edge may land a pixel apart); drawn upside down, most would differ
  auto decode = [](const std::string& bytes, png_image& img, std::vector<uint8_t>& rgba) {
    img = png_image{};
    img.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_memory(&img, bytes.data(), bytes.size())) return false;
    img.format = PNG_FORMAT_RGBA;
    rgba.resize(PNG_IMAGE_SIZE(img));
    return png_image_finish_read(&img, nullptr, rgba.data(), 0, nullptr) != 0;
  };
  png_image a, b;
  std::vector<uint8_t> pa, pb;
  ASSERT_TRUE(decode(file, a, pa)) << file.size() << " bytes";
  ASSERT_TRUE(decode(png->body, b, pb));
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  size_t differ = 0;
  for (size_t k = 0; k < pa.size(); k += 4) differ += std::memcmp(&pa[k], &pb[k], 4) != 0;
  EXPECT_LE(differ, pa.size() / 4 / 1000) << differ << " of " << pa.size() / 4 << " pixels differ";
}

// A queued job's record damaged while the server runs: it is not run, the runner goes on with
// the next job and the server stays up (the DataLoss from its read ended the process).
TEST(Daemon, AJobDamagedWhileQueuedIsNotRunAndTheServerGoesOn) {
  const fs::path data = temp_path("damaged_live");
  Daemon d(data, temp_path("damaged_live_log"));
  const int port = d.wait_for_port();
  ASSERT_GT(port, 0) << d.log();
  const std::string running = post(port, "/v1/jobs", long_spec())["id"];
  wait_until(port, running, [](const json& j) { return j["state"] == "RUNNING"; });
  const std::string queued = post(port, "/v1/jobs", long_spec())["id"];
  {
    // a wrong checksum is what a flipped byte leaves (only crc changes: no trigger reseals it)
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open((data / "swarmmap.db").c_str(), &db), SQLITE_OK);
    sqlite3_busy_timeout(db, 10000);
    const std::string sql = "UPDATE jobs SET crc = crc + 1 WHERE id = '" + queued + "'";
    ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK)
        << sqlite3_errmsg(db);
    sqlite3_close(db);
  }
  httplib::Client c("127.0.0.1", port);
  auto r = c.Get(("/v1/jobs/" + queued).c_str());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 500);
  EXPECT_NE(r->body.find("DATA_LOSS"), std::string::npos) << r->body;
  ASSERT_EQ(post(port, "/v1/jobs/" + running + ":cancel", "{}")["state"], "CANCELLED");
  ASSERT_TRUE(d.wait_for("job_not_run", 60)) << d.log();
  std::string quick = long_spec();
  quick.replace(quick.find("\"generations\": 60"), 17, "\"generations\": 2");
  const std::string next = post(port, "/v1/jobs", quick)["id"];
  wait_until(port, next, [](const json& j) { return j["state"] == "SUCCEEDED"; });
  EXPECT_EQ(d.exit_code(0), -1) << "the server ended: " << d.log();
}

// Damaged storage (issue 20): bytes flipped inside the records of one job, with the server
// stopped, pass SQLite's own checks; every read of them answers 500 DATA_LOSS naming the record
// (never a 200 with the damaged bytes), the start-up scan and --check name them, the log stays
// valid UTF-8, and the other job is served as before.
TEST(Daemon, DamagedRecordsAnswerDataLossAndAreNamedAtStart) {
  const fs::path data = temp_path("damage_data");
  std::string spec = long_spec();
  spec.replace(spec.find("\"generations\": 60"), 17, "\"generations\": 3");
  std::string damaged_spec = spec;
  damaged_spec.replace(damaged_spec.find("\"recovery\""), 10, "\"flip-me-please\"");
  std::string ok_id, bad_id;
  {
    Daemon d(data, temp_path("damage_log1"));
    const int port = d.wait_for_port();
    ASSERT_GT(port, 0) << d.log();
    bad_id = post(port, "/v1/jobs", damaged_spec)["id"];
    ok_id = post(port, "/v1/jobs", spec)["id"];
    for (const std::string& id : {bad_id, ok_id})
      wait_until(port, id, [](const json& j) { return j["state"] == "SUCCEEDED"; });
    d.signal(SIGTERM);
    ASSERT_EQ(d.exit_code(60), 0) << d.log();
  }
  // every copy of the name: in the job's row and its spec (since schema 6 a generation row
  // holds its genes, not a genome file with a copy of the job)
  {
    std::fstream f(data / "swarmmap.db", std::ios::in | std::ios::out | std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    int flipped = 0;
    for (size_t at = bytes.find("flip-me-please"); at != std::string::npos;
         at = bytes.find("flip-me-please", at + 1)) {
      f.seekp(static_cast<std::streamoff>(at + 5));
      f.put(static_cast<char>(0xff));  // not UTF-8 either
      ++flipped;
    }
    ASSERT_EQ(flipped, 2);
  }
  {
    ChildProcess check({binary("swarmmapd"), "--check", "--data-dir", data.string()},
                       temp_path("damage_check"));
    EXPECT_EQ(check.exit_code(60), 1) << check.log();
    EXPECT_NE(check.log().find("record_damaged"), std::string::npos) << check.log();
    EXPECT_NE(check.log().find(bad_id), std::string::npos) << check.log();
    EXPECT_EQ(check.log().find(ok_id), std::string::npos) << check.log();
  }
  Daemon d(data, temp_path("damage_log2"));
  const int port = d.wait_for_port();
  ASSERT_GT(port, 0) << d.log();
  EXPECT_NE(d.log().find("swarmmapd: " + bad_id + " record_damaged"), std::string::npos) << d.log();
  httplib::Client c("127.0.0.1", port);
  for (const std::string& path :
       {"/v1/jobs/" + bad_id, "/v1/jobs/" + bad_id + "/genomes/best",
        "/v1/jobs/" + bad_id + "/generations", "/v1/jobs/" + bad_id + "/map.png",
        "/v1/jobs/" + bad_id + "/metrics"}) {
    auto r = c.Get(path.c_str());
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 500) << path << " " << r->body;
    const json body = json::parse(r->body, nullptr, false);
    EXPECT_EQ(body["error"]["status"], "DATA_LOSS") << path << " " << r->body;
    EXPECT_NE(body["error"]["message"].get<std::string>().find(bad_id), std::string::npos);
  }
  const json list = get(port, "/v1/jobs");
  ASSERT_EQ(list["jobs"].size(), 1u) << list.dump();
  EXPECT_EQ(list["jobs"][0]["id"], ok_id);
  EXPECT_EQ(list["damaged_records"][0], bad_id) << list.dump();
  EXPECT_TRUE(get(port, "/healthz").contains("damaged_records"));
  auto best = c.Get(("/v1/jobs/" + ok_id + "/genomes/best").c_str());
  ASSERT_TRUE(best);
  EXPECT_EQ(best->status, 200);
  EXPECT_FALSE(json::parse(best->body, nullptr, false).is_discarded());
  // the damaged bytes never reach the log (log_text escapes what any field holds)
  EXPECT_EQ(d.log().find('\xff'), std::string::npos);
}

}  // namespace
}  // namespace swarm::testing::daemon

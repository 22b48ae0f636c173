// Tests for server/daemon: swarmmapd as a process. Killed with SIGKILL in the middle of a job,
// or stopped with SIGINT, it resumes at the next start and ends with exactly the history of an
// uninterrupted `swarmmap evolve` of the same spec. Bad start-ups fail with a clear message.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

fs::path temp_path(const std::string& name) {
  const auto d =
      fs::path(::testing::TempDir()) / ("swarmmapd_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  return d;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A swarmmapd child process, its output in a log file.
class Daemon {
 public:
  Daemon(const fs::path& data_dir, const fs::path& log, std::vector<std::string> extra = {})
      : log_(log) {
    std::vector<std::string> args = {std::string(SWARM_BINARY_DIR) + "/swarmmapd",
                                     "--port",
                                     "0",
                                     "--data-dir",
                                     data_dir.string(),
                                     "--workers",
                                     "2"};
    args.insert(args.end(), extra.begin(), extra.end());
    pid_ = fork();
    if (pid_ == 0) {
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      dup2(fd, 1);
      dup2(fd, 2);
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
  }
  ~Daemon() {
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  // The port from "listening on http://127.0.0.1:PORT/", or 0 when the process ended first.
  int wait_for_port(double timeout_s = 30) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < until) {
      const std::string text = read_file(log_);
      const size_t at = text.rfind("listening on http://127.0.0.1:");
      if (at != std::string::npos) {
        // the latest start's line
        return std::stoi(text.substr(at + std::string("listening on http://127.0.0.1:").size()));
      }
      if (exit_code(0) >= 0) return 0;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return 0;
  }
  // The exit code once the process has ended within timeout_s (-1: still running; 128+n for a
  // signal).
  int exit_code(double timeout_s) {
    if (exited_) return code_;
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    do {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        exited_ = true;
        code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        return code_;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    } while (std::chrono::steady_clock::now() < until);
    return -1;
  }
  void signal(int sig) { ::kill(pid_, sig); }
  std::string log() const { return read_file(log_); }

 private:
  fs::path log_;
  pid_t pid_ = -1;
  bool exited_ = false;
  int code_ = -1;
};

json get(int port, const std::string& path) {
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(30, 0);
  auto r = c.Get(path.c_str());
  return r ? json::parse(r->body, nullptr, false) : json();
}

json post(int port, const std::string& path, const std::string& body, int* status = nullptr) {
  httplib::Client c("127.0.0.1", port);
  auto r = c.Post(path.c_str(), body, "application/json");
  if (status) *status = r ? r->status : 0;
  return r ? json::parse(r->body, nullptr, false) : json();
}

// Long enough to be killed in the middle: 60 generations of about 40 ms on 2 cores.
std::string long_spec() {
  return R"({"schema_version": 1, "name": "recovery", "seed": 11, "arena": "environment_1",
    "swarm": {"robots": 3}, "sensors": {"rab": {"enabled": true, "range_m": 0.6}},
    "evolution": {"population": 12, "elite": 2, "generations": 60},
    "evaluation": {"trials": 2, "steps": 600}, "fitness": {"name": "report_final"}})";
}

json wait_until(int port, const std::string& id, const std::function<bool(const json&)>& done,
                double timeout_s = 300) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  json j;
  while (std::chrono::steady_clock::now() < until) {
    j = get(port, "/v1/jobs/" + id);
    if (j.is_object() && done(j)) return j;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ADD_FAILURE() << "timed out; last " << j.dump();
  return j;
}

// What `swarmmap evolve` writes for the spec: generations.csv rows and the best genome.
struct CliRun {
  std::vector<std::vector<double>> rows;  // best, mean, worst, std per generation
  std::vector<double> best_genes;
  int best_generation = -1;
};

CliRun cli_evolve(const std::string& spec, const fs::path& dir) {
  fs::create_directories(dir);
  std::ofstream(dir / "spec.json") << spec;
  const std::string cmd = std::string(SWARM_BINARY_DIR) + "/swarmmap evolve " +
                          (dir / "spec.json").string() + " --out " + (dir / "out").string() +
                          " --threads 1 --quiet > /dev/null 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  CliRun run;
  std::ifstream csv(dir / "out" / "generations.csv");
  std::string line;
  std::getline(csv, line);  // header
  while (std::getline(csv, line)) {
    std::stringstream s(line);
    std::string cell;
    std::vector<double> row;
    std::getline(s, cell, ',');  // generation
    for (int k = 0; k < 4 && std::getline(s, cell, ','); ++k) row.push_back(std::stod(cell));
    run.rows.push_back(row);
  }
  const json genome = json::parse(read_file(dir / "out" / "best_genome.json"));
  run.best_genes = genome["genes"].get<std::vector<double>>();
  run.best_generation = genome["generation"];
  return run;
}

void expect_same_history(int port, const std::string& id, const CliRun& cli) {
  const json gens = get(port, "/v1/jobs/" + id + "/generations?page_size=1000");
  ASSERT_EQ(gens["generations"].size(), cli.rows.size());
  for (size_t g = 0; g < cli.rows.size(); ++g) {
    const json& s = gens["generations"][g];
    EXPECT_EQ(s["best"].get<double>(), cli.rows[g][0]) << "generation " << g;
    EXPECT_EQ(s["mean"].get<double>(), cli.rows[g][1]) << "generation " << g;
    EXPECT_EQ(s["worst"].get<double>(), cli.rows[g][2]) << "generation " << g;
    EXPECT_EQ(s["std"].get<double>(), cli.rows[g][3]) << "generation " << g;
  }
  const json best = get(port, "/v1/jobs/" + id + "/genomes/best");
  EXPECT_EQ(best["generation"], cli.best_generation);
  EXPECT_EQ(best["genes"].get<std::vector<double>>(), cli.best_genes);
}

TEST(Daemon, RecoversFromSigkillWithTheUninterruptedHistory) {
  const fs::path data = temp_path("kill_data");
  const std::string spec = long_spec();
  std::string id;
  int killed_at = 0;
  {
    Daemon d(data, temp_path("kill_log1"));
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
  Daemon d(data, temp_path("kill_log2"));
  const int port = d.wait_for_port();
  ASSERT_GT(port, 0) << d.log();
  const json resumed = get(port, "/v1/jobs/" + id);
  ASSERT_LT(resumed["generation"].get<int>(), 60) << "the job ended before the kill";
  EXPECT_GE(resumed["generation"].get<int>(), killed_at);  // nothing committed was lost
  wait_until(port, id, [](const json& j) { return j["state"] == "SUCCEEDED"; });
  expect_same_history(port, id, cli_evolve(spec, temp_path("kill_cli")));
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
  }
  {
    const fs::path log = temp_path("config_log");
    Daemon d(temp_path("config"), log, {"--config", "/nonexistent/server.json"});
    EXPECT_EQ(d.exit_code(30), 2);
    EXPECT_NE(d.log().find("--config"), std::string::npos) << d.log();
  }
  {
    const fs::path data = temp_path("twice");
    Daemon first(data, temp_path("twice_log1"));
    ASSERT_GT(first.wait_for_port(), 0);
    Daemon second(data, temp_path("twice_log2"));
    EXPECT_EQ(second.exit_code(30), 1);
    EXPECT_NE(second.log().find("in use by another swarmmapd"), std::string::npos) << second.log();
  }
}

}  // namespace

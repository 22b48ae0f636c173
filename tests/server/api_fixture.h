// The fixture of the API tests (api_*_test.cc): a store, job manager, replay runner and API
// server in process on a fresh data directory and a free port, and the helpers they share.
#pragma once
#include "api/api_server.h"
#include "api/auth.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "config/job_json.h"
#include "config/replay_json.h"
#include "service/replay_runner.h"
#include "store/replay_run_codec.h"
#include "store/trial_record_codec.h"
#include "swarm/evolution.h"

namespace swarm::api::test_support {

using nlohmann::json;

inline std::string quick_spec(int generations, int steps = 150) {
  json j = json::parse(R"({"schema_version": 1, "name": "t", "seed": 7, "arena": "environment_1",
    "swarm": {"robots": 3}, "sensors": {"rab": {"enabled": true, "range_m": 0.6}},
    "evolution": {"population": 12, "elite": 2, "generations": 4},
    "evaluation": {"trials": 2, "steps": 150}, "fitness": {"name": "report_final"}})");
  j["evolution"]["generations"] = generations;
  j["evaluation"]["steps"] = steps;
  return j.dump();
}

// The generations an uninterrupted run of the spec produces, computed by the engine directly.
inline std::vector<GenerationStats> reference_run(const std::string& spec) {
  auto e = config::parse_job(spec);
  EXPECT_TRUE(e.ok());
  Evolution evo(e.value);
  SerialEvaluator serial;
  std::vector<GenerationStats> out;
  while (!evo.done()) out.push_back(evo.step(serial));
  return out;
}

class ApiTest : public ::testing::Test {
 protected:
  // The data directory start() opens: one per test (and process).
  static std::filesystem::path data_dir() {
    return std::filesystem::path(::testing::TempDir()) /
           ("swarmmap_api_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  // start_jobs false: jobs stay queued (for the queue, paging and action tests)
  void start(bool start_jobs = true, config::ServerConfig cfg = {}, bool images = false,
             bool keep_data = false) {
    dir_ = data_dir();
    if (!keep_data) std::filesystem::remove_all(dir_);
    cfg.port = 0;
    cfg.workers = 2;
    if (cfg.web_root == config::ServerConfig{}.web_root) cfg.web_root = "";  // no dashboard
    cfg_ = cfg;
    store_ = store::Store::open(dir_);
    service::JobManagerOptions options;
    options.workers = 2;
    options.max_running_jobs = 1;
    options.max_queued_jobs = cfg.limits.max_queued_jobs;
    jobs_ = std::make_unique<service::JobManager>(*store_, *hub_, options);
    replays_ = std::make_unique<service::ReplayRunner>(*store_, *hub_, 10);
    if (images) renderer_ = std::make_unique<render::RenderService>();
    api_ = std::make_unique<ApiServer>(cfg, *store_, *jobs_, *replays_, *hub_, nullptr,
                                       renderer_.get());
    port_ = api_->bind();
    ASSERT_GT(port_, 0);
    serving_ = std::thread([this] { api_->serve(); });
    if (start_jobs) jobs_->start();
    replays_->start();
    // wait until the server answers
    for (int i = 0; i < 100; ++i) {
      if (auto r = client().Get("/healthz"); r && r->status == 200) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    FAIL() << "server did not come up";
  }
  void TearDown() override {
    hub_->shutdown();
    if (api_) api_->stop();
    if (serving_.joinable()) serving_.join();
    if (jobs_) jobs_->stop();
    if (replays_) replays_->stop();
  }
  // a process restart: everything closed, then opened again on the same data directory
  void restart(bool images) {
    TearDown();
    api_.reset();
    jobs_.reset();
    replays_.reset();
    renderer_.reset();
    store_.reset();
    hub_ = std::make_unique<service::EventHub>();
    start(true, {}, images, true);
  }
  httplib::Client client() {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(60, 0);
    return c;
  }
  struct Reply {
    int status = 0;
    json body;
    std::string text;
    httplib::Headers headers;
  };
  Reply call(const std::string& method, const std::string& path, const std::string& body = "") {
    auto c = client();
    httplib::Result r = method == "GET"      ? c.Get(path.c_str())
                        : method == "DELETE" ? c.Delete(path.c_str())
                                             : c.Post(path.c_str(), body, "application/json");
    Reply out;
    if (!r) return out;
    out.status = r->status;
    out.text = r->body;
    out.headers = r->headers;
    out.body = json::parse(r->body, nullptr, false);
    return out;
  }
  json wait_for_state(const std::string& id, const std::string& state, double timeout_s = 120) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    json last;
    while (std::chrono::steady_clock::now() < until) {
      last = call("GET", "/v1/jobs/" + id).body;
      if (last.value("state", "") == state) return last;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ADD_FAILURE() << "job " << id << " never reached " << state << "; last: " << last.dump();
    return last;
  }
  void expect_error(const Reply& r, int code, const std::string& status,
                    const std::string& field = "") {
    EXPECT_EQ(r.status, code) << r.text;
    ASSERT_TRUE(r.body.is_object()) << r.text;
    EXPECT_EQ(r.body["error"]["code"], code) << r.text;
    EXPECT_EQ(r.body["error"]["status"], status) << r.text;
    EXPECT_FALSE(r.body["error"]["message"].get<std::string>().empty());
    if (!field.empty()) {
      bool named = false;
      for (const auto& d : r.body["error"].value("details", json::array()))
        named = named || d["field"] == field;
      EXPECT_TRUE(named) << "no detail for " << field << " in " << r.text;
    }
  }

  std::filesystem::path dir_;
  config::ServerConfig cfg_;
  std::unique_ptr<store::Store> store_;
  std::unique_ptr<service::EventHub> hub_ = std::make_unique<service::EventHub>();
  std::unique_ptr<service::JobManager> jobs_;
  std::unique_ptr<service::ReplayRunner> replays_;
  std::unique_ptr<render::RenderService> renderer_;
  std::unique_ptr<ApiServer> api_;
  std::thread serving_;
  int port_ = 0;
};

// Polls `f` until it returns true; a timeout fails the test.
template <class F>
inline bool eventually(F&& f, double timeout_s = 120) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ADD_FAILURE() << "condition not reached in " << timeout_s << " s";
  return false;
}

// Sends raw bytes on a fresh connection and returns what the server answers until it closes
// (or 30 s pass).
inline std::string raw_exchange(int port, const std::string& bytes) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return "";
  }
  timeval tv{30, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  ::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL);
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) {
    out.append(buf, static_cast<size_t>(n));
    const size_t end = out.find("\r\n\r\n");
    if (end == std::string::npos) continue;
    const size_t cl = out.find("Content-Length: ");
    const size_t body = cl == std::string::npos || cl > end ? 0 : std::stoul(out.substr(cl + 16));
    if (out.size() >= end + 4 + body) break;
  }
  ::close(fd);
  return out;
}

// The server's count of open event streams (from /metrics).
inline int open_streams(httplib::Client& c) {
  auto r = c.Get("/metrics");
  if (!r) return -1;
  const std::string key = "\nswarmmap_event_streams ";
  const size_t at = r->body.find(key);
  return at == std::string::npos ? -1 : std::stoi(r->body.substr(at + key.size()));
}

// Reads an event stream until `stop` is in it (or the server ends it); returns the raw text, and
// in *status (when given) the answer's status (0: none came).
inline std::string read_events(int port, const std::string& path,
                               const httplib::Headers& headers = {},
                               const std::string& stop = "event: end", int* status = nullptr) {
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(60, 0);
  std::string text;
  if (status) *status = 0;
  c.Get(
      path.c_str(), headers,
      [&](const httplib::Response& r) {
        if (status) *status = r.status;
        return true;
      },
      [&](const char* data, size_t n) {
        text.append(data, n);
        return text.find(stop) == std::string::npos;
      });
  return text;
}

inline int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Polls a replay until it has ended; a timeout fails the test.
inline json wait_replay(const std::function<json(const std::string&)>& get, const std::string& id) {
  json r;
  eventually([&] {
    r = get(id);
    return r.value("state", "") == "SUCCEEDED" || r.value("state", "") == "FAILED";
  });
  return r;
}

}  // namespace swarm::api::test_support

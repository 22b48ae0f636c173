// Tests for server/api: the REST API in process, over real HTTP (status codes, bodies, state
// transitions, paging, events, replays), against the engine run directly.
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
#include "jobs/replay_runner.h"
#include "store/replay_run_codec.h"
#include "store/trial_record_codec.h"
#include "swarm/evolution.h"
#include "swarm/generation_result.h"

namespace swarm::api {
namespace {

using nlohmann::json;

std::string quick_spec(int generations, int steps = 150) {
  json j = json::parse(R"({"schema_version": 1, "name": "t", "seed": 7, "arena": "environment_1",
    "swarm": {"robots": 3}, "sensors": {"rab": {"enabled": true, "range_m": 0.6}},
    "evolution": {"population": 12, "elite": 2, "generations": 4},
    "evaluation": {"trials": 2, "steps": 150}, "fitness": {"name": "report_final"}})");
  j["evolution"]["generations"] = generations;
  j["evaluation"]["steps"] = steps;
  return j.dump();
}

// The generations an uninterrupted run of the spec produces, computed by the engine directly.
std::vector<GenerationStats> reference_run(const std::string& spec) {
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
  // start_jobs false: jobs stay queued (for the queue, paging and action tests)
  void start(bool start_jobs = true, config::ServerConfig cfg = {}, bool images = false,
             bool keep_data = false) {
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("swarmmap_api_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    if (!keep_data) std::filesystem::remove_all(dir_);
    cfg.port = 0;
    cfg.workers = 2;
    if (cfg.web_root == config::ServerConfig{}.web_root) cfg.web_root = "";  // no dashboard
    cfg_ = cfg;
    store_ = store::Store::open(dir_);
    jobs::JobManagerOptions options;
    options.workers = 2;
    options.max_running_jobs = 1;
    options.max_queued_jobs = cfg.limits.max_queued_jobs;
    jobs_ = std::make_unique<jobs::JobManager>(*store_, *hub_, options);
    replays_ = std::make_unique<jobs::ReplayRunner>(*store_, *hub_, 10);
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
    hub_ = std::make_unique<jobs::EventHub>();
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
  std::unique_ptr<jobs::EventHub> hub_ = std::make_unique<jobs::EventHub>();
  std::unique_ptr<jobs::JobManager> jobs_;
  std::unique_ptr<jobs::ReplayRunner> replays_;
  std::unique_ptr<render::RenderService> renderer_;
  std::unique_ptr<ApiServer> api_;
  std::thread serving_;
  int port_ = 0;
};

// Polls `f` until it returns true; a timeout fails the test.
template <class F>
bool eventually(F&& f, double timeout_s = 120) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ADD_FAILURE() << "condition not reached in " << timeout_s << " s";
  return false;
}

TEST_F(ApiTest, AFullStorageMakesTheJobWaitAndItGoesOnWithTheSameHistory) {
  // the database quota stands in for a full disk: SQLite refuses the writes with SQLITE_FULL,
  // exactly as when the file system is full
  start();
  const std::string spec = quick_spec(6);
  const Reply created = call("POST", "/v1/jobs", spec);
  ASSERT_EQ(created.status, 201) << created.text;
  const std::string id = created.body["id"];
  ASSERT_TRUE(eventually([&] { return call("GET", "/v1/jobs/" + id).body["generation"] >= 1; }));
  store_->set_max_bytes(1);  // no more growth
  // the job waits (RUNNING, saying why), the server says it is degraded, submissions get 507
  json waiting;
  ASSERT_TRUE(eventually([&] {
    waiting = call("GET", "/v1/jobs/" + id).body;
    return waiting.contains("waiting_for_storage");
  }));
  EXPECT_EQ(waiting["state"], "RUNNING");
  EXPECT_NE(waiting["waiting_for_storage"].get<std::string>().find("full"), std::string::npos)
      << waiting.dump();
  const Reply health = call("GET", "/healthz");
  EXPECT_EQ(health.status, 503);
  EXPECT_EQ(health.body["status"], "degraded");
  EXPECT_NE(health.body["reason"].get<std::string>().find("full"), std::string::npos);
  const int stuck_at = waiting["generation"];
  Reply refused;
  for (int i = 0; i < 3 && refused.status != 507; ++i)  // until a submission needs a new page
    refused = call("POST", "/v1/jobs", quick_spec(2));
  expect_error(refused, 507, "RESOURCE_EXHAUSTED");
  EXPECT_EQ(refused.headers.count("Retry-After"), 1u);
  EXPECT_EQ(call("GET", "/v1/jobs/" + id).body["generation"], stuck_at);  // nothing committed

  store_->set_max_bytes(0);  // space returns
  const json done = wait_for_state(id, "SUCCEEDED");
  EXPECT_FALSE(done.contains("waiting_for_storage"));
  EXPECT_EQ(call("GET", "/healthz").status, 200);
  const auto ref = reference_run(spec);
  const Reply gens = call("GET", "/v1/jobs/" + id + "/generations");
  ASSERT_EQ(gens.body["generations"].size(), ref.size());
  for (size_t g = 0; g < ref.size(); ++g) {
    EXPECT_EQ(gens.body["generations"][g]["best"].get<double>(), ref[g].best);
    EXPECT_EQ(gens.body["generations"][g]["mean"].get<double>(), ref[g].mean);
  }
}

// Sends raw bytes on a fresh connection and returns what the server answers until it closes
// (or 30 s pass).
std::string raw_exchange(int port, const std::string& bytes) {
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

TEST_F(ApiTest, BodiesTheServerWouldRefuseAreRefusedBeforeTheyAreRead) {
  start(false);
  // no Content-Length on a POST: no body (as curl sends an action without -d), answered at once
  // (it waited for the read timeout, then said 400; then it said 411)
  std::string r = raw_exchange(port_,
                               "POST /v1/jobs/job-000001:pause HTTP/1.1\r\nHost: 127.0.0.1\r\n"
                               "Content-Type: application/json\r\n\r\n");
  EXPECT_EQ(r.rfind("HTTP/1.1 404", 0), 0u) << r;
  EXPECT_NE(r.find("job job-000001 not found"), std::string::npos) << r;
  // a chunked body still gets 411 (its length, and so its time, is unknown)
  r = raw_exchange(
      port_, "POST /v1/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nTransfer-Encoding: chunked\r\n\r\n");
  EXPECT_EQ(r.rfind("HTTP/1.1 411", 0), 0u) << r;
  // a body announced larger than the limit, and never sent: 413 naming the limit, then closed
  r = raw_exchange(
      port_, "POST /v1/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 99999999999\r\n\r\n");
  EXPECT_EQ(r.rfind("HTTP/1.1 413", 0), 0u) << r;
  EXPECT_NE(r.find("limit of 1048576"), std::string::npos) << r;
  // not a number
  r = raw_exchange(port_,
                   "POST /v1/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 1e15\r\n\r\n");
  EXPECT_EQ(r.rfind("HTTP/1.1 400", 0), 0u) << r;
  EXPECT_NE(r.find("Content-Length must be a decimal number"), std::string::npos) << r;
  // Content-Length: 0 is an action without a body, as before
  r = raw_exchange(port_,
                   "POST /v1/jobs/job-000001:pause HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: "
                   "0\r\nContent-Type: application/json\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(r.rfind("HTTP/1.1 404", 0), 0u) << r;
}

TEST_F(ApiTest, BytesThatAreNotUtf8InAnErrorAreReplacedNotFatal) {
  start(false);
  // found by fuzz_http: the 404 message echoes the path, and dumping it as JSON threw from the
  // error handler, which ended the process
  std::string r = raw_exchange(port_,
                               "GET /v1/caf\xe9 HTTP/1.1\r\nHost: 127.0.0.1\r\n"
                               "Connection: close\r\n\r\n");
  EXPECT_EQ(r.rfind("HTTP/1.1 404", 0), 0u) << r;
  EXPECT_NE(r.find("caf\\\\xe9"), std::string::npos) << r;  // escaped as \xe9 (JSON: \\xe9)
  r = raw_exchange(port_,
                   "POST /v1/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: "
                   "text/\xff\xfe\r\nContent-Length: 0\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(r.rfind("HTTP/1.1 415", 0), 0u) << r;
  EXPECT_EQ(call("GET", "/healthz").status, 200);
}

TEST_F(ApiTest, AReplaysMapsAreBoundedInCells) {
  config::ServerConfig cfg;
  cfg.limits.max_replay_map_cells = 50'000;  // env_c_central at 1 cm: about 25,000 cells a run
  start(false, cfg);
  const Reply big = call("POST", "/v1/replays",
                         R"({"controller": "braitenberg", "arenas": ["env_c_central"],
                             "seeds": [1, 2, 3], "steps": 10, "trajectories": false})");
  expect_error(big, 400, "INVALID_ARGUMENT", "seeds");
  EXPECT_NE(big.body["error"]["message"].get<std::string>().find("max_replay_map_cells"),
            std::string::npos)
      << big.text;
  const Reply one = call("POST", "/v1/replays",
                         R"({"controller": "braitenberg", "arenas": ["env_c_central"],
                             "seeds": [1], "steps": 10, "trajectories": false})");
  EXPECT_EQ(one.status, 201) << one.text;
}

TEST_F(ApiTest, ReplaysCanBeCancelledAndDeleted) {
  start(false);
  // long enough to be caught running: 40 runs of 3000 steps
  const std::string slow = R"({"controller": "braitenberg", "arenas": ["env_c_central"],
      "seeds": [1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18,19,20,21,22,23,24,25,26,27,28,29,30,
                31,32,33,34,35,36,37,38,39,40], "steps": 3000, "trajectories": false})";
  const std::string a = call("POST", "/v1/replays", slow).body["id"];
  const std::string b = call("POST", "/v1/replays", slow).body["id"];  // queued behind a
  ASSERT_TRUE(
      eventually([&] { return call("GET", "/v1/replays/" + a).body["state"] == "RUNNING"; }));
  expect_error(call("DELETE", "/v1/replays/" + a), 409, "FAILED_PRECONDITION");
  // the queued one: cancelled at once, then deleted
  const Reply cb = call("POST", "/v1/replays/" + b + ":cancel", "{}");
  ASSERT_EQ(cb.status, 200) << cb.text;
  EXPECT_EQ(cb.body["state"], "CANCELLED");
  EXPECT_EQ(call("DELETE", "/v1/replays/" + b).status, 200);
  expect_error(call("GET", "/v1/replays/" + b), 404, "NOT_FOUND");
  // the running one stops between its runs and stays CANCELLED
  EXPECT_EQ(call("POST", "/v1/replays/" + a + ":cancel", "{}").body["state"], "CANCELLED");
  expect_error(call("POST", "/v1/replays/" + a + ":cancel", "{}"), 409, "FAILED_PRECONDITION");
  // the runner is free again: a small replay after it succeeds, and a is still CANCELLED
  const std::string c = call("POST", "/v1/replays",
                             R"({"controller": "braitenberg", "arenas": ["empty"], "seeds": [1],
                                 "steps": 10, "trajectories": false})")
                            .body["id"];
  ASSERT_TRUE(
      eventually([&] { return call("GET", "/v1/replays/" + c).body["state"] == "SUCCEEDED"; }));
  EXPECT_EQ(call("GET", "/v1/replays/" + a).body["state"], "CANCELLED");
  EXPECT_EQ(call("DELETE", "/v1/replays/" + a).status, 200);
  expect_error(call("DELETE", "/v1/replays/" + a), 404, "NOT_FOUND");
  expect_error(call("POST", "/v1/replays/replay-999999:cancel", "{}"), 404, "NOT_FOUND");
}

// A lost replay id can be found again: the replays are listed, paged, filtered by state and in
// either order (and the jobs in either order too).
TEST_F(ApiTest, ReplaysAreListedPagedFilteredAndNewestFirst) {
  start(false);
  const std::string small = R"({"controller": "random", "arenas": ["empty"], "seeds": [1],
                                "steps": 10, "trajectories": false})";
  std::vector<std::string> ids;
  for (int k = 0; k < 3; ++k) ids.push_back(call("POST", "/v1/replays", small).body["id"]);
  ASSERT_TRUE(eventually(
      [&] { return call("GET", "/v1/replays/" + ids[2]).body["state"] == "SUCCEEDED"; }));
  ASSERT_EQ(call("POST", "/v1/replays/" + ids[1] + ":cancel", "{}").status, 409);  // it ended
  Reply all = call("GET", "/v1/replays?page_size=2");
  ASSERT_EQ(all.status, 200) << all.text;
  EXPECT_EQ(all.body["total_size"], 3);
  ASSERT_EQ(all.body["replays"].size(), 2u);
  EXPECT_EQ(all.body["replays"][0]["id"], ids[0]);
  EXPECT_FALSE(all.body["replays"][0].contains("result"));  // (GET one for it)
  const std::string token = all.body["next_page_token"];
  Reply rest = call("GET", "/v1/replays?page_size=2&page_token=" + token);
  ASSERT_EQ(rest.body["replays"].size(), 1u) << rest.text;
  EXPECT_EQ(rest.body["replays"][0]["id"], ids[2]);
  EXPECT_FALSE(rest.body.contains("next_page_token"));
  Reply newest = call("GET", "/v1/replays?order_by=seq%20desc&page_size=2");
  ASSERT_EQ(newest.body["replays"].size(), 2u) << newest.text;
  EXPECT_EQ(newest.body["replays"][0]["id"], ids[2]);
  EXPECT_EQ(newest.body["replays"][1]["id"], ids[1]);
  rest = call("GET", "/v1/replays?order_by=seq%20desc&page_size=2&page_token=" +
                         newest.body["next_page_token"].get<std::string>());
  ASSERT_EQ(rest.body["replays"].size(), 1u) << rest.text;
  EXPECT_EQ(rest.body["replays"][0]["id"], ids[0]);
  // a token of one order is not one of the other
  expect_error(
      call("GET", "/v1/replays?page_token=" + newest.body["next_page_token"].get<std::string>()),
      400, "INVALID_ARGUMENT");
  EXPECT_EQ(call("GET", "/v1/replays?filter=state=SUCCEEDED").body["total_size"], 3);
  EXPECT_EQ(call("GET", "/v1/replays?filter=state=RUNNING").body["replays"].size(), 0u);
  const Reply bad = call("GET", "/v1/replays?order_by=speed");
  expect_error(bad, 400, "INVALID_ARGUMENT");
  EXPECT_EQ(bad.body["error"]["details"][0]["field"], "order_by");
  // jobs too
  const std::string j1 = call("POST", "/v1/jobs", quick_spec(1)).body["id"];
  const std::string j2 = call("POST", "/v1/jobs", quick_spec(1)).body["id"];
  const Reply jobs = call("GET", "/v1/jobs?order_by=create_time%20desc");
  ASSERT_EQ(jobs.body["jobs"].size(), 2u) << jobs.text;
  EXPECT_EQ(jobs.body["jobs"][0]["id"], j2);
  EXPECT_EQ(jobs.body["jobs"][1]["id"], j1);
}

TEST_F(ApiTest, OtherPagesCannotActAndRebindingIsRefused) {
  start(false);
  const std::string spec = quick_spec(2);
  auto post = [&](const httplib::Headers& h, const std::string& type) {
    auto c = client();
    auto r = c.Post("/v1/jobs", h, spec, type.c_str());
    Reply out;
    if (r) out = {r->status, json::parse(r->body, nullptr, false), r->body, r->headers};
    return out;
  };
  // a cross-site form post: text/plain with a foreign Origin (it got 201 before)
  expect_error(post({{"Origin", "http://evil.example"}}, "text/plain"), 403, "PERMISSION_DENIED");
  // the same origin but not JSON (what a form can send without a preflight)
  expect_error(post({}, "text/plain"), 415, "INVALID_ARGUMENT");
  expect_error(post({}, "application/x-www-form-urlencoded"), 415, "INVALID_ARGUMENT");
  // a rebound DNS name pointing at us: its Host is not a loopback name (reads too)
  expect_error(post({{"Host", "evil.example:8080"}}, "application/json"), 421, "INVALID_ARGUMENT");
  auto c = client();
  auto got = c.Get("/v1/jobs", {{"Host", "evil.example"}});
  ASSERT_TRUE(got);
  EXPECT_EQ(got->status, 421);
  // a DELETE from another origin
  auto del = c.Delete("/v1/jobs/job-000001", {{"Origin", "http://evil.example"}});
  ASSERT_TRUE(del);
  EXPECT_EQ(del->status, 403);
  // this server's own pages (same Origin as Host), tools without Origin, JSON: served
  const std::string self = "http://127.0.0.1:" + std::to_string(port_);
  EXPECT_EQ(post({{"Origin", self}}, "application/json").status, 201);
  EXPECT_EQ(post({}, "application/json; charset=utf-8").status, 201);
  auto local = c.Get("/v1/jobs", {{"Host", "localhost:" + std::to_string(port_)}});
  ASSERT_TRUE(local);
  EXPECT_EQ(local->status, 200);
}

TEST_F(ApiTest, WithATokenMutatingCallsAndOptionallyReadsNeedIt) {
  config::ServerConfig cfg;
  cfg.auth.token = "s3cret-token-0123456789";
  start(false, cfg);
  const std::string spec = quick_spec(2);
  auto c = client();
  auto submit = [&](const httplib::Headers& h) {
    auto r = c.Post("/v1/jobs", h, spec, "application/json");
    Reply out;
    if (r) out = {r->status, json::parse(r->body, nullptr, false), r->body, r->headers};
    return out;
  };
  Reply r = submit({});
  expect_error(r, 401, "UNAUTHENTICATED");
  EXPECT_EQ(r.headers.find("WWW-Authenticate")->second, "Bearer realm=\"swarmmapd\"");
  r = submit({{"Authorization", "Bearer s3cret-token-012345678"}});  // one character short
  expect_error(r, 401, "UNAUTHENTICATED");
  EXPECT_NE(r.headers.find("WWW-Authenticate")->second.find("invalid_token"), std::string::npos);
  // (a token in the query is for reads: a link must not be able to act)
  auto q = c.Post("/v1/jobs?access_token=s3cret-token-0123456789", spec, "application/json");
  ASSERT_TRUE(q);
  EXPECT_EQ(q->status, 401);
  r = submit({{"Authorization", "Bearer s3cret-token-0123456789"}});
  ASSERT_EQ(r.status, 201) << r.text;
  auto del = c.Delete("/v1/jobs/" + r.body["id"].get<std::string>());
  ASSERT_TRUE(del);
  EXPECT_EQ(del->status, 401);
  // the scheme is case-insensitive (RFC 7235, 2.1)
  EXPECT_EQ(submit({{"Authorization", "bearer s3cret-token-0123456789"}}).status, 201);
  EXPECT_EQ(submit({{"Authorization", "BEARER  s3cret-token-0123456789"}}).status, 201);
  EXPECT_EQ(submit({{"Authorization", "Bearers3cret-token-0123456789"}}).status, 401);
  // reads stay open unless auth.reads
  EXPECT_EQ(call("GET", "/v1/jobs").status, 200);
  const Reply who = call("GET", "/v1/auth");
  EXPECT_EQ(who.body["token_required"]["writes"], true) << who.text;
  EXPECT_EQ(who.body["token_required"]["reads"], false) << who.text;
  EXPECT_EQ(who.body["authenticated"], false) << who.text;
  EXPECT_EQ(call("GET", "/v1/auth?access_token=s3cret-token-0123456789").body["authenticated"],
            true);
}

TEST_F(ApiTest, WithTokenReadsTheApiNeedsItButHealthAndTheDashboardDoNot) {
  config::ServerConfig cfg;
  cfg.auth.token = "s3cret-token-0123456789";
  cfg.auth.reads = true;
  start(false, cfg);
  expect_error(call("GET", "/v1/jobs"), 401, "UNAUTHENTICATED");
  expect_error(call("GET", "/metrics"), 401, "UNAUTHENTICATED");
  EXPECT_EQ(call("GET", "/v1/jobs?access_token=s3cret-token-0123456789").status, 200);
  auto c = client();
  auto h = c.Get("/v1/arenas", {{"Authorization", "Bearer s3cret-token-0123456789"}});
  ASSERT_TRUE(h);
  EXPECT_EQ(h->status, 200);
  EXPECT_EQ(call("GET", "/healthz").status, 200);
  EXPECT_EQ(call("GET", "/v1/auth").body["token_required"]["reads"], true);
  // (no web root here: the dashboard's paths answer 404, not 401)
  EXPECT_EQ(call("GET", "/index.html").status, 404);
}

TEST(Auth, TokensAreComparedWhole) {
  EXPECT_TRUE(token_matches("abcdefghijklmnop", "abcdefghijklmnop"));
  EXPECT_FALSE(token_matches("abcdefghijklmnoq", "abcdefghijklmnop"));
  EXPECT_FALSE(token_matches("abcdefghijklmno", "abcdefghijklmnop"));
  EXPECT_FALSE(token_matches("abcdefghijklmnopq", "abcdefghijklmnop"));
  EXPECT_FALSE(token_matches("", ""));  // no token configured is never a match
  const std::string dir = ::testing::TempDir() + "/swarmmap_token_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  std::string token, error;
  std::ofstream(dir + "/good") << "  0123456789abcdefXYZ \nsecond line ignored\n";
  EXPECT_TRUE(read_token_file(dir + "/good", token, error)) << error;
  EXPECT_EQ(token, "0123456789abcdefXYZ");
  std::ofstream(dir + "/short") << "tooshort\n";
  EXPECT_FALSE(read_token_file(dir + "/short", token, error));
  EXPECT_NE(error.find("16 to 4096 characters, it has 8"), std::string::npos) << error;
  std::ofstream(dir + "/space") << "0123456789 abcdefgh\n";
  EXPECT_FALSE(read_token_file(dir + "/space", token, error));
  EXPECT_FALSE(read_token_file(dir + "/missing", token, error));
  EXPECT_NE(error.find("not a readable file"), std::string::npos) << error;
}

TEST_F(ApiTest, HealthArenasAndPresets) {
  start(false);
  EXPECT_EQ(call("GET", "/healthz").body["status"], "ok");
  const Reply arenas = call("GET", "/v1/arenas");
  ASSERT_EQ(arenas.status, 200);
  bool found = false;
  for (const auto& a : arenas.body["arenas"]) found = found || a["name"] == "env_c_central";
  EXPECT_TRUE(found);
  const Reply one = call("GET", "/v1/arenas/env_c_central");
  EXPECT_EQ(one.status, 200);
  EXPECT_EQ(one.body["name"], "env_c_central");
  expect_error(call("GET", "/v1/arenas/atlantis"), 404, "NOT_FOUND");
  expect_error(call("GET", "/v1/arenas/..%2F..%2Fetc%2Fpasswd"), 404, "NOT_FOUND");
  const Reply presets = call("GET", "/v1/presets");
  ASSERT_EQ(presets.status, 200);
  std::vector<std::string> names;
  for (const auto& p : presets.body["presets"]) {
    names.push_back(p["name"]);
    EXPECT_TRUE(p["spec"].is_object());  // resolved, ready to POST
  }
  EXPECT_EQ(names, (std::vector<std::string>{"coverage", "explore", "explore_ga", "explore_map",
                                             "explore_nsga2", "quick", "report", "swarm100"}));
  expect_error(call("GET", "/v1/nothing"), 404, "NOT_FOUND");
}

TEST_F(ApiTest, AJobRunsToTheSameHistoryAsTheEngine) {
  start();
  const std::string spec = quick_spec(4);
  const Reply created = call("POST", "/v1/jobs", spec);
  ASSERT_EQ(created.status, 201) << created.text;
  const std::string id = created.body["id"];
  EXPECT_EQ(created.body["generations"], 4);
  EXPECT_EQ(created.body["spec"]["evolution"]["population"], 12);
  EXPECT_EQ(created.body["spec"]["arena"]["name"], "environment_1");  // resolved inline
  const json done = wait_for_state(id, "SUCCEEDED");
  EXPECT_EQ(done["generation"], 4);
  EXPECT_TRUE(done.contains("end_time"));

  const auto ref = reference_run(spec);
  const Reply gens = call("GET", "/v1/jobs/" + id + "/generations");
  ASSERT_EQ(gens.status, 200);
  ASSERT_EQ(gens.body["generations"].size(), ref.size());
  double best = -1;
  int best_gen = 0;
  for (size_t g = 0; g < ref.size(); ++g) {
    const json& s = gens.body["generations"][g];
    EXPECT_EQ(s["generation"], static_cast<int>(g));
    EXPECT_EQ(s["best"].get<double>(), ref[g].best);  // bit for bit
    EXPECT_EQ(s["mean"].get<double>(), ref[g].mean);
    EXPECT_EQ(s["worst"].get<double>(), ref[g].worst);
    EXPECT_EQ(s["std"].get<double>(), ref[g].std);
    EXPECT_EQ(s["best_index"], ref[g].best_index);
    if (ref[g].best > best) best = ref[g].best, best_gen = static_cast<int>(g);
  }
  EXPECT_EQ(done["best_fitness"].get<double>(), best);

  const Reply genome = call("GET", "/v1/jobs/" + id + "/genomes/best");
  ASSERT_EQ(genome.status, 200);
  EXPECT_NE(genome.headers.find("Content-Disposition"), genome.headers.end());
  EXPECT_EQ(genome.body["generation"], best_gen);
  EXPECT_EQ(genome.body["genes"].get<std::vector<double>>(), ref[best_gen].best_genome);
  const Reply g1 = call("GET", "/v1/jobs/" + id + "/genomes/1");
  EXPECT_EQ(g1.body["genes"].get<std::vector<double>>(), ref[1].best_genome);
  expect_error(call("GET", "/v1/jobs/" + id + "/genomes/4"), 404, "NOT_FOUND");
  expect_error(call("GET", "/v1/jobs/" + id + "/genomes/x1"), 400, "INVALID_ARGUMENT",
               "generation");

  const Reply map = call("GET", "/v1/jobs/" + id + "/map?generation=2");
  ASSERT_EQ(map.status, 200);
  const OccupancyGrid grid = make_grid(config::load_arena("environment_1").value, 0.01);
  EXPECT_EQ(map.body["width"], grid.width);
  EXPECT_EQ(map.body["height"], grid.height);
  EXPECT_EQ(map.body["cells"].size(), grid.size());
  EXPECT_EQ(map.body["generation"], 2);
  int known = 0;
  for (int c : map.body["cells"]) {
    EXPECT_GE(c, -1);
    EXPECT_LE(c, 100);
    known += c >= 0;
  }
  EXPECT_GT(known, 100);  // the swarm mapped something
  EXPECT_EQ(call("GET", "/v1/jobs/" + id + "/map").body["generation"], 3);  // the latest
  expect_error(call("GET", "/v1/jobs/" + id + "/map?generation=9"), 404, "NOT_FOUND");
  expect_error(call("GET", "/v1/jobs/" + id + "/map?generation=-1"), 400, "INVALID_ARGUMENT",
               "generation");
  // the latest generation by default, as the map; generation=best the job's best, everywhere
  EXPECT_EQ(call("GET", "/v1/jobs/" + id + "/metrics").body["generation"], 3);
  EXPECT_EQ(call("GET", "/v1/jobs/" + id + "/map?generation=best").body["generation"], best_gen);
  const Reply metrics = call("GET", "/v1/jobs/" + id + "/metrics?generation=best");
  ASSERT_EQ(metrics.status, 200);
  EXPECT_EQ(metrics.body["generation"], best_gen);
  EXPECT_EQ(metrics.body["fitness"].get<double>(), best);
  EXPECT_EQ(metrics.body["trials"].size(), 2u);
  EXPECT_GT(metrics.body["mean"]["coverage"].get<double>(), 0.0);
  expect_error(call("GET", "/v1/jobs/job-999999"), 404, "NOT_FOUND");
  expect_error(call("GET", "/v1/jobs/job-999999/generations"), 404, "NOT_FOUND");
}

TEST_F(ApiTest, MapsAreTheRecordedTrialAndSurviveARestart) {
  // every generation's map is the record the job made of its best genome's first trial: equal,
  // cell for cell, to that trial run afresh here; after a restart it is still served, unchanged
  start(true, {}, true);
  const std::string spec = quick_spec(3);
  const std::string id = call("POST", "/v1/jobs", spec).body["id"];
  wait_for_state(id, "SUCCEEDED");
  const ExperimentModel model(config::parse_job(spec).value);
  std::vector<std::string> maps, pngs;
  for (int g = 0; g < 3; ++g) {
    const std::string q = "?generation=" + std::to_string(g);
    const Reply genome = call("GET", "/v1/jobs/" + id + "/genomes/" + std::to_string(g));
    ASSERT_EQ(genome.status, 200);
    const TrialRecord fresh = record_trial(model, genome.body["genes"].get<Genome>(), g,
                                           genome.body["index"].get<int>(), 0);
    const auto stored = store::decode_trial_record(*store_->trial_record(id, g));
    ASSERT_TRUE(stored);
    EXPECT_EQ(stored->grid.log_odds, fresh.grid.log_odds) << g;
    EXPECT_EQ(stored->grid.visited, fresh.grid.visited) << g;
    EXPECT_EQ(stored->seed, trial_seed(model.experiment().seed, g, genome.body["index"], 0));
    ASSERT_EQ(stored->final_poses.size(), fresh.final_poses.size());
    for (size_t r = 0; r < fresh.final_poses.size(); ++r) {
      EXPECT_EQ(stored->final_poses[r].x_m, fresh.final_poses[r].x_m);
      EXPECT_EQ(stored->final_poses[r].y_m, fresh.final_poses[r].y_m);
    }
    EXPECT_EQ(stored->result.map.coverage, fresh.result.map.coverage);
    const Reply map = call("GET", "/v1/jobs/" + id + "/map" + q);
    ASSERT_EQ(map.status, 200);
    const std::vector<int8_t> cells = ros_map(fresh.grid);
    EXPECT_EQ(map.body["cells"].get<std::vector<int>>(),
              std::vector<int>(cells.begin(), cells.end()));
    maps.push_back(map.text);
    auto png = client().Get(("/v1/jobs/" + id + "/map.png" + q).c_str());
    ASSERT_TRUE(png);
    ASSERT_EQ(png->status, 200);
    pngs.push_back(png->body);
    // the metrics document says the recording reproduced the evaluated fitness
    EXPECT_EQ(json::parse(store_->generation(id, g)->metrics_json)["reproduced"], true);
  }
  restart(true);
  for (int g = 0; g < 3; ++g) {
    const std::string q = "?generation=" + std::to_string(g);
    EXPECT_EQ(call("GET", "/v1/jobs/" + id + "/map" + q).text, maps[g]) << g;
    auto png = client().Get(("/v1/jobs/" + id + "/map.png" + q).c_str());
    ASSERT_TRUE(png);
    EXPECT_EQ(png->body, pngs[g]) << g;
  }
}

TEST_F(ApiTest, BadSpecsAndBodiesGetFieldErrors) {
  start(false);
  expect_error(call("POST", "/v1/jobs", R"({"schema_version": 1, "arena": "empty",
      "evolution": {"population": -3, "mutaton_rate": 0.1}})"),
               400, "INVALID_ARGUMENT", "evolution.population");
  const Reply both = call("POST", "/v1/jobs", R"({"schema_version": 1, "arena": "empty",
      "evolution": {"population": -3, "mutaton_rate": 0.1}})");
  EXPECT_GE(both.body["error"]["details"].size(), 2u);  // every problem, not the first
  expect_error(call("POST", "/v1/jobs", R"({"schema_version": 1, "arena": "empty",
      "swarm": {"robots": "four"}})"),
               400, "INVALID_ARGUMENT", "swarm.robots");
  expect_error(call("POST", "/v1/jobs", R"({"schema_version": 1, "arena": "empty",
      "swarm": {"robots": 1e300}})"),
               400, "INVALID_ARGUMENT", "swarm.robots");
  expect_error(call("POST", "/v1/jobs", R"({"schema_version": 1, "arena": "empty",
      "evaluation": {"steps": 123456789012345678901234567890}})"),
               400, "INVALID_ARGUMENT", "evaluation.steps");
  const Reply unknown = call("POST", "/v1/jobs", R"({"schema_version": 1, "arena": "atlantis"})");
  expect_error(unknown, 400, "INVALID_ARGUMENT", "arena");
  // it lists the built-in arenas, and does not suggest a file path the server would refuse
  EXPECT_NE(unknown.text.find("env_c_central"), std::string::npos) << unknown.text;
  EXPECT_EQ(unknown.text.find(".json file"), std::string::npos) << unknown.text;
  expect_error(call("POST", "/v1/jobs", R"({"schema_version": 1, "arena": "/etc/passwd"})"), 400,
               "INVALID_ARGUMENT", "arena");
  expect_error(call("POST", "/v1/jobs", R"({"schema_version": 1, "arena": "../configs/x.json"})"),
               400, "INVALID_ARGUMENT", "arena");
  expect_error(call("POST", "/v1/jobs", "{\"schema_version\": 1, \"arena\""), 400,
               "INVALID_ARGUMENT");
  expect_error(call("POST", "/v1/jobs", "[1, 2]"), 400, "INVALID_ARGUMENT");
  expect_error(call("POST", "/v1/jobs", ""), 400, "INVALID_ARGUMENT");
  expect_error(call("POST", "/v1/jobs", std::string(200, '[') + std::string(200, ']')), 400,
               "INVALID_ARGUMENT");
  expect_error(call("POST", "/v1/jobs", "{\"schema_version\": 1, \"name\": \"\xff\xfe\"}"), 400,
               "INVALID_ARGUMENT");
  expect_error(call("POST", "/v1/jobs", "{\"name\": \"\xc0\xaf\"}"), 400,
               "INVALID_ARGUMENT");  // an overlong '/'
  const Reply big = call("POST", "/v1/jobs",
                         "{\"name\": \"" + std::string(cfg_.limits.max_body_bytes, 'x') + "\"}");
  expect_error(big, 413, "INVALID_ARGUMENT");
  expect_error(call("POST", "/v1/jobs", R"({"request_id": 5, "schema_version": 1,
      "arena": "empty"})"),
               400, "INVALID_ARGUMENT", "request_id");
  EXPECT_EQ(store_->count_jobs(std::nullopt), 0);  // nothing was created
}

TEST_F(ApiTest, RequestIdMakesRetriesIdempotent) {
  start(false);
  json body = json::parse(quick_spec(2));
  body["request_id"] = "retry-1";
  const Reply a = call("POST", "/v1/jobs", body.dump());
  const Reply b = call("POST", "/v1/jobs", body.dump());
  ASSERT_EQ(a.status, 201);
  ASSERT_EQ(b.status, 201);
  EXPECT_EQ(a.body["id"], b.body["id"]);
  EXPECT_EQ(b.body["request_id"], "retry-1");
  EXPECT_EQ(store_->count_jobs(std::nullopt), 1);
  body["seed"] = 8;  // another job under the same request id
  expect_error(call("POST", "/v1/jobs", body.dump()), 409, "ABORTED");
  body.erase("request_id");
  EXPECT_NE(call("POST", "/v1/jobs", body.dump()).body["id"], a.body["id"]);
}

TEST_F(ApiTest, ListsPageAndFilter) {
  start(false);
  std::vector<std::string> ids;
  for (int i = 0; i < 3; ++i) ids.push_back(call("POST", "/v1/jobs", quick_spec(2)).body["id"]);
  const Reply p1 = call("GET", "/v1/jobs?page_size=2");
  ASSERT_EQ(p1.status, 200);
  ASSERT_EQ(p1.body["jobs"].size(), 2u);
  EXPECT_EQ(p1.body["jobs"][0]["id"], ids[0]);
  EXPECT_EQ(p1.body["jobs"][0]["queue_position"], 1);
  EXPECT_EQ(p1.body["jobs"][1]["queue_position"], 2);
  EXPECT_FALSE(p1.body["jobs"][0].contains("spec"));  // lists stay small
  EXPECT_EQ(p1.body["total_size"], 3);
  const std::string token = p1.body["next_page_token"];
  const Reply p2 = call("GET", "/v1/jobs?page_size=2&page_token=" + token);
  ASSERT_EQ(p2.body["jobs"].size(), 1u);
  EXPECT_EQ(p2.body["jobs"][0]["id"], ids[2]);
  EXPECT_FALSE(p2.body.contains("next_page_token"));
  EXPECT_EQ(call("GET", "/v1/jobs?filter=state=QUEUED").body["jobs"].size(), 3u);
  EXPECT_EQ(call("GET", "/v1/jobs?filter=state%3DRUNNING").body["jobs"].size(), 0u);
  EXPECT_EQ(call("GET", "/v1/jobs?filter=state%20%3D%20%22queued%22").body["jobs"].size(), 3u);
  expect_error(call("GET", "/v1/jobs?filter=state=DANCING"), 400, "INVALID_ARGUMENT", "filter");
  expect_error(call("GET", "/v1/jobs?filter=name=x"), 400, "INVALID_ARGUMENT", "filter");
  expect_error(call("GET", "/v1/jobs?page_size=-1"), 400, "INVALID_ARGUMENT", "page_size");
  expect_error(call("GET", "/v1/jobs?page_size=ten"), 400, "INVALID_ARGUMENT", "page_size");
  expect_error(call("GET", "/v1/jobs?page_token=zz"), 400, "INVALID_ARGUMENT", "page_token");
  expect_error(call("GET", "/v1/jobs?filter=state=QUEUED&page_token=" + token), 400,
               "INVALID_ARGUMENT", "page_token");  // made for another filter
  EXPECT_EQ(call("GET", "/v1/jobs?page_size=100000").body["jobs"].size(), 3u);  // capped
}

TEST_F(ApiTest, ActionsFollowTheLegalTransitions) {
  start(false);
  const std::string id = call("POST", "/v1/jobs", quick_spec(2)).body["id"];
  const std::string job = "/v1/jobs/" + id;
  EXPECT_EQ(call("POST", job + ":pause").body["state"], "PAUSED");
  expect_error(call("POST", job + ":pause"), 409, "FAILED_PRECONDITION");
  EXPECT_EQ(call("POST", job + ":resume").body["state"], "QUEUED");
  expect_error(call("POST", job + ":resume"), 409, "FAILED_PRECONDITION");
  EXPECT_EQ(call("POST", job + ":cancel").body["state"], "CANCELLED");
  for (const char* verb : {":cancel", ":pause", ":resume"})
    expect_error(call("POST", job + verb), 409, "FAILED_PRECONDITION");
  expect_error(call("POST", job + ":explode"), 404, "NOT_FOUND");
  expect_error(call("POST", "/v1/jobs/job-999999:cancel"), 404, "NOT_FOUND");
  EXPECT_EQ(call("DELETE", job).status, 200);
  expect_error(call("GET", job), 404, "NOT_FOUND");
  expect_error(call("DELETE", job), 404, "NOT_FOUND");
}

// The server's count of open event streams (from /metrics).
int open_streams(httplib::Client& c) {
  auto r = c.Get("/metrics");
  if (!r) return -1;
  const std::string key = "\nswarmmap_event_streams ";
  const size_t at = r->body.find(key);
  return at == std::string::npos ? -1 : std::stoi(r->body.substr(at + key.size()));
}

TEST_F(ApiTest, EventStreamsBeatWhileQuietAndAreCountedPerClient) {
  config::ServerConfig cfg;
  cfg.limits.max_event_streams_per_client = 3;
  start(true, cfg);
  const std::string id = call("POST", "/v1/jobs", quick_spec(400, 300)).body["id"];
  wait_for_state(id, "RUNNING");
  // a client far ahead (Last-Event-ID) gets no generation, but a heartbeat all the same: the
  // stream writes, so a client that left is noticed
  {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(30, 0);
    std::string text;
    c.Get(("/v1/jobs/" + id + "/events").c_str(), {{"Last-Event-ID", "1000000"}},
          [&](const char* d, size_t n) {
            text.append(d, n);
            return text.find(": keep-alive") == std::string::npos;
          });
    EXPECT_NE(text.find(": keep-alive"), std::string::npos) << text;
    EXPECT_EQ(text.find("event: generation"), std::string::npos) << text;
  }
  // ... and its slot is given back (the write to the departed client fails)
  httplib::Client metrics("127.0.0.1", port_);
  EXPECT_TRUE(eventually([&] { return open_streams(metrics) == 0; }, 60));
  // three streams from this client are served; the fourth gets 429 and its connection closed
  std::atomic<bool> quit{false};
  std::atomic<int> opened{0};
  std::vector<std::thread> holders;
  for (int k = 0; k < 3; ++k)
    holders.emplace_back([&] {
      httplib::Client c("127.0.0.1", port_);
      c.set_read_timeout(30, 0);
      bool counted = false;
      c.Get("/v1/events", [&](const char*, size_t) {
        if (!counted) ++opened, counted = true;
        return !quit.load();
      });
    });
  ASSERT_TRUE(eventually([&] { return opened.load() == 3; }));
  const Reply refused = call("GET", "/v1/events");
  expect_error(refused, 429, "RESOURCE_EXHAUSTED");
  EXPECT_NE(refused.body["error"]["message"].get<std::string>().find("per_client"),
            std::string::npos);
  bool closes = false;
  for (const auto& [k, v] : refused.headers) closes = closes || (k == "Connection" && v == "close");
  EXPECT_TRUE(closes);
  quit = true;
  for (auto& t : holders) t.join();
  EXPECT_TRUE(eventually([&] { return open_streams(metrics) == 0; }, 60));
  call("POST", "/v1/jobs/" + id + ":cancel", "{}");
}

TEST_F(ApiTest, ADepartedClientsStreamIsFreedBeforeItsNextHeartbeat) {
  config::ServerConfig cfg;
  cfg.limits.max_event_streams_per_client = 1;
  // a heartbeat far longer than the wait below: a slot freed only at the next heartbeat fails
  cfg.limits.event_heartbeat_s = 3600;
  start(true, cfg);
  const std::string id = call("POST", "/v1/jobs", quick_spec(400, 300)).body["id"];
  wait_for_state(id, "RUNNING");
  // a status of a stream of the job from this client: read its head, then leave
  auto open_and_leave = [&] {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(30, 0);
    auto r = c.Get(("/v1/jobs/" + id + "/events").c_str(), {{"Last-Event-ID", "1000000"}},
                   [](const char*, size_t) { return false; });
    return r ? r->status : (r.error() == httplib::Error::Canceled ? 200 : 0);
  };
  ASSERT_EQ(open_and_leave(), 200);
  // (the stream writes nothing while generations come that it skips: before, it learnt that its
  // client had left only at its next heartbeat)
  httplib::Client metrics("127.0.0.1", port_);
  EXPECT_TRUE(eventually([&] { return open_streams(metrics) == 0; }, 120));
  EXPECT_EQ(open_and_leave(), 200);
  call("POST", "/v1/jobs/" + id + ":cancel", "{}");
}

TEST_F(ApiTest, AFullQueueRefusesWith429) {
  config::ServerConfig cfg;
  cfg.limits.max_queued_jobs = 2;
  start(false, cfg);
  EXPECT_EQ(call("POST", "/v1/jobs", quick_spec(2)).status, 201);
  EXPECT_EQ(call("POST", "/v1/jobs", quick_spec(2)).status, 201);
  expect_error(call("POST", "/v1/jobs", quick_spec(2)), 429, "RESOURCE_EXHAUSTED");
}

// Paused jobs count against the cap: submitting and pausing at once made 300 paused jobs.
TEST_F(ApiTest, PausedJobsCountAgainstTheCap) {
  config::ServerConfig cfg;
  cfg.limits.max_queued_jobs = 2;
  start(false, cfg);
  std::vector<std::string> ids;
  for (int k = 0; k < 2; ++k) {
    const Reply r = call("POST", "/v1/jobs", quick_spec(40, 600));
    ASSERT_EQ(r.status, 201) << r.text;
    ids.push_back(r.body["id"]);
    ASSERT_EQ(call("POST", "/v1/jobs/" + ids.back() + ":pause", "{}").status, 200);
  }
  const Reply refused = call("POST", "/v1/jobs", quick_spec(2));
  expect_error(refused, 429, "RESOURCE_EXHAUSTED");
  EXPECT_NE(refused.text.find("paused"), std::string::npos) << refused.text;
  // a resume needs no room (the job counts already); a cancel makes some
  EXPECT_EQ(call("POST", "/v1/jobs/" + ids[0] + ":resume", "{}").status, 200);
  EXPECT_EQ(call("POST", "/v1/jobs/" + ids[1] + ":cancel", "{}").status, 200);
  EXPECT_EQ(call("POST", "/v1/jobs", quick_spec(2)).status, 201);
  call("POST", "/v1/jobs/" + ids[0] + ":cancel", "{}");
}

TEST_F(ApiTest, PausingARunningJobAndResumingItChangesNothing) {
  start();
  // (60 generations take about a second here: far longer than the poll that sees it run)
  const std::string spec = quick_spec(60, 600);
  const std::string id = call("POST", "/v1/jobs", spec).body["id"];
  const std::string job = "/v1/jobs/" + id;
  wait_for_state(id, "RUNNING");
  expect_error(call("DELETE", job), 409, "FAILED_PRECONDITION");
  const Reply paused = call("POST", job + ":pause");
  ASSERT_EQ(paused.status, 200) << paused.text;
  ASSERT_EQ(paused.body["state"], "PAUSED") << paused.text;
  // the genomes already running finish (and may complete a generation); the one runner is
  // free, and another job can start, only once the paused job has stopped
  const std::string other = call("POST", "/v1/jobs", quick_spec(3)).body["id"];
  ASSERT_TRUE(
      eventually([&] { return call("GET", "/v1/jobs/" + other).body["state"] != "QUEUED"; }));
  const json p = call("GET", job).body;
  ASSERT_EQ(p["state"], "PAUSED");
  ASSERT_LT(p["generation"].get<int>(), 60);
  // it stays paused while the runner it gave back runs the other job to its end
  wait_for_state(other, "SUCCEEDED");
  const json still = call("GET", job).body;
  EXPECT_EQ(still["state"], "PAUSED");
  EXPECT_EQ(still["generation"], p["generation"]);
  EXPECT_EQ(call("POST", job + ":resume").body["state"], "QUEUED");
  wait_for_state(id, "SUCCEEDED");
  const auto ref = reference_run(spec);
  const Reply gens = call("GET", "/v1/jobs/" + id + "/generations?page_size=100");
  ASSERT_EQ(gens.body["generations"].size(), ref.size());
  for (size_t g = 0; g < ref.size(); ++g) {
    EXPECT_EQ(gens.body["generations"][g]["best"].get<double>(), ref[g].best) << g;
    EXPECT_EQ(gens.body["generations"][g]["mean"].get<double>(), ref[g].mean) << g;
  }
}

// Reads an event stream to its end (or `limit` bytes); returns the raw text.
std::string read_events(int port, const std::string& path, const httplib::Headers& headers = {}) {
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(60, 0);
  std::string text;
  auto r = c.Get(path.c_str(), headers, [&](const char* data, size_t n) {
    text.append(data, n);
    return text.find("event: end") == std::string::npos;
  });
  return text;
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST_F(ApiTest, EventsFollowAJobGenerationByGeneration) {
  start();
  const std::string id = call("POST", "/v1/jobs", quick_spec(6)).body["id"];
  const std::string live = read_events(port_, "/v1/jobs/" + id + "/events");
  EXPECT_EQ(count(live, "event: generation"), 6) << live;
  for (int g = 0; g < 6; ++g)
    EXPECT_NE(live.find("id: " + std::to_string(g) + "\n"), std::string::npos);
  EXPECT_NE(live.find("\"state\":\"SUCCEEDED\""), std::string::npos);
  EXPECT_NE(live.find("event: end"), std::string::npos);
  // a reconnecting client gets only what it missed
  const std::string rest =
      read_events(port_, "/v1/jobs/" + id + "/events", {{"Last-Event-ID", "3"}});
  EXPECT_EQ(count(rest, "event: generation"), 2) << rest;
  EXPECT_NE(rest.find("id: 4\n"), std::string::npos);
  expect_error(call("GET", "/v1/jobs/job-999999/events"), 404, "NOT_FOUND");
}

// Polls a replay until it has ended; a timeout fails the test.
json wait_replay(const std::function<json(const std::string&)>& get, const std::string& id) {
  json r;
  eventually([&] {
    r = get(id);
    return r.value("state", "") == "SUCCEEDED" || r.value("state", "") == "FAILED";
  });
  return r;
}

TEST_F(ApiTest, ReplaysGiveAGeneralisationMatrix) {
  start();
  const std::string id = call("POST", "/v1/jobs", quick_spec(2)).body["id"];
  wait_for_state(id, "SUCCEEDED");
  auto get = [this](const std::string& rid) { return call("GET", "/v1/replays/" + rid).body; };
  const std::string req = R"({"job": ")" + id +
                          R"(", "arenas": ["env_c_central", "empty"], "seeds": [1, 2],
                          "steps": 100, "robots": 3})";
  const Reply created = call("POST", "/v1/replays", req);
  ASSERT_EQ(created.status, 201) << created.text;
  EXPECT_TRUE(created.body["request"]["genome"].is_object());  // resolved and stored
  const json done = wait_replay(get, created.body["id"]);
  ASSERT_EQ(done["state"], "SUCCEEDED") << done.dump().substr(0, 500);
  const json& result = done["result"];
  ASSERT_EQ(result["runs"].size(), 4u);
  ASSERT_EQ(result["matrix"].size(), 2u);
  EXPECT_EQ(result["matrix"][0]["arena"], "env_c_central");
  EXPECT_EQ(result["matrix"][1]["arena"], "empty");
  for (const auto& run : result["runs"]) {
    EXPECT_EQ(run["trajectory"]["steps"], 100);
    EXPECT_EQ(run["trajectory"]["poses"][0].size(), 3u);
    EXPECT_EQ(run["map"]["cells"].size(),
              run["map"]["width"].get<size_t>() * run["map"]["height"].get<size_t>());
    EXPECT_GT(run["coverage"].get<double>(), 0.0);
  }
  // the streamed document holds what the replay computed: the runner's own map of run 3
  auto q = config::replay_request_from_json(created.body["request"]);
  ASSERT_TRUE(q.ok());
  const jobs::ReplayOutput direct = jobs::run_replay(q.value);
  const auto map3 = store::decode_ros_map(direct.runs[3].map);
  ASSERT_TRUE(map3);
  EXPECT_EQ(result["runs"][3]["map"]["cells"].get<std::vector<int>>(),
            std::vector<int>(map3->cells.begin(), map3->cells.end()));
  EXPECT_EQ(result["runs"][3]["map"]["width"], map3->width);
  EXPECT_EQ(result["runs"][3]["trajectory"],
            json::parse(*store::inflate_text(direct.runs[3].trajectory)));
  // one run's poses for playing it back, with its map's geometry
  const Reply played =
      call("GET", "/v1/replays/" + done["id"].get<std::string>() + "/runs/3/trajectory");
  ASSERT_EQ(played.status, 200) << played.text.substr(0, 300);
  EXPECT_EQ(played.body["trajectory"], result["runs"][3]["trajectory"]);
  EXPECT_EQ(played.body["map"]["width"], result["runs"][3]["map"]["width"]);
  EXPECT_EQ(played.body["map"]["origin_m"], result["runs"][3]["map"]["origin_m"]);
  EXPECT_EQ(played.body["step_s"], 0.1);
  EXPECT_EQ(played.body["seed"], 2);
  expect_error(call("GET", "/v1/replays/" + done["id"].get<std::string>() + "/runs/4/trajectory"),
               404, "NOT_FOUND");
  // the same request again: the same numbers (runs are seeded, not timed)
  const json again = wait_replay(get, call("POST", "/v1/replays", req).body["id"]);
  EXPECT_EQ(again["result"], result);
  const json basic =
      call("GET", "/v1/replays/" + done["id"].get<std::string>() + "?view=BASIC").body;
  EXPECT_FALSE(basic["result"]["runs"][0].contains("map"));
  EXPECT_FALSE(basic.contains("request"));
  // a baseline on the same seeds
  const Reply base = call("POST", "/v1/replays",
                          R"({"controller": "braitenberg", "arenas": ["env_c_central"],
                              "seeds": [1], "steps": 50, "trajectories": false})");
  ASSERT_EQ(base.status, 201) << base.text;
  const json b = wait_replay(get, base.body["id"]);
  EXPECT_EQ(b["state"], "SUCCEEDED");
  EXPECT_FALSE(b["result"]["runs"][0].contains("trajectory"));
  expect_error(call("GET", "/v1/replays/" + b["id"].get<std::string>() + "/runs/0/trajectory"), 404,
               "NOT_FOUND");

  expect_error(call("POST", "/v1/replays", R"({"job": ")" + id + R"("})"), 400, "INVALID_ARGUMENT",
               "arenas");
  expect_error(call("POST", "/v1/replays", R"({"job": "job-999999", "arenas": ["empty"]})"), 404,
               "NOT_FOUND");
  expect_error(
      call("POST", "/v1/replays", R"({"job": ")" + id + R"(", "arenas": ["/etc/passwd"]})"), 400,
      "INVALID_ARGUMENT", "arenas[0]");
  // a preset is a built-in name, never a path: no file is opened (a FIFO or /dev/stdin would
  // block the thread; any file's existence or content would leak through the error)
  for (const char* p : {"/etc/passwd", "/dev/stdin", "configs/jobs/report.json", "../report",
                        "report.json", "nosuch"}) {
    const Reply r = call("POST", "/v1/replays",
                         json{{"controller", "braitenberg"},
                              {"preset", p},
                              {"arenas", {"empty"}},
                              {"seeds", {1}},
                              {"steps", 10}}
                             .dump());
    expect_error(r, 400, "INVALID_ARGUMENT", "preset");
    EXPECT_NE(r.body["error"]["message"].get<std::string>().find("unknown job preset"),
              std::string::npos)
        << r.text;
    EXPECT_EQ(r.body["error"]["message"].get<std::string>().find("root"), std::string::npos);
  }
  const Reply named = call("POST", "/v1/replays",
                           R"({"controller": "braitenberg", "preset": "quick", "arenas": ["empty"],
                               "seeds": [1], "steps": 10})");
  EXPECT_EQ(named.status, 201) << named.text;
  expect_error(call("POST", "/v1/replays",
                    R"({"job": ")" + id + R"(", "arenas": ["empty"], "seeds": [-1]})"),
               400, "INVALID_ARGUMENT", "seeds[0]");
  expect_error(call("POST", "/v1/replays",
                    R"({"job": ")" + id + R"(", "arenas": ["empty"], "generation": 99})"),
               404, "NOT_FOUND");
  expect_error(call("POST", "/v1/replays", R"({"arenas": ["empty"]})"), 400, "INVALID_ARGUMENT",
               "genome");
  expect_error(call("POST", "/v1/replays", R"({"controller": "dance", "arenas": ["empty"]})"), 400,
               "INVALID_ARGUMENT", "controller");
  // more runs than max_replay_runs (500): 2 arenas x 251 seeds
  json many = {{"job", id}, {"arenas", {"empty", "empty"}}, {"seeds", json::array()}};
  for (int s = 0; s < 251; ++s) many["seeds"].push_back(s);
  expect_error(call("POST", "/v1/replays", many.dump()), 400, "INVALID_ARGUMENT", "seeds");
  expect_error(call("POST", "/v1/replays",
                    R"({"job": ")" + id +
                        R"(", "arenas": ["empty"], "robots": 100,
                                               "steps": 10000})"),
               400, "INVALID_ARGUMENT", "trajectories");
  expect_error(call("GET", "/v1/replays/replay-999999"), 404, "NOT_FOUND");
  expect_error(call("GET", "/v1/replays/" + done["id"].get<std::string>() + "?view=ALL"), 400,
               "INVALID_ARGUMENT", "view");
}

TEST_F(ApiTest, MetricsInPrometheusFormat) {
  start(false);
  call("POST", "/v1/jobs", quick_spec(2));
  call("GET", "/v1/jobs/job-999999");
  // a request is counted just after its response is sent: poll until the counts are in
  auto c = client();
  std::string m;
  EXPECT_TRUE(eventually([&] {
    auto r = c.Get("/metrics");
    if (!r) return false;
    EXPECT_EQ(r->status, 200);
    EXPECT_EQ(r->get_header_value("Content-Type"), "text/plain; version=0.0.4");
    m = r->body;
    return m.find("swarmmap_http_requests_total{code=\"404\"} 1\n") != std::string::npos &&
           m.find("swarmmap_http_requests_total{code=\"201\"} 1\n") != std::string::npos;
  }));
  EXPECT_NE(m.find("swarmmap_jobs{state=\"QUEUED\"} 1\n"), std::string::npos) << m;
  EXPECT_NE(m.find("swarmmap_http_requests_total{code=\"404\"} 1\n"), std::string::npos) << m;
  EXPECT_NE(m.find("swarmmap_http_requests_total{code=\"201\"} 1\n"), std::string::npos) << m;
  EXPECT_NE(m.find("# TYPE swarmmap_http_request_duration_seconds histogram"), std::string::npos);
  EXPECT_NE(m.find("swarmmap_http_request_duration_seconds_bucket{le=\"+Inf\"}"),
            std::string::npos);
  EXPECT_NE(m.find("swarmmap_generations_total 0\n"), std::string::npos);
}

TEST_F(ApiTest, ImagesArePngsWithEtagsAndBadOptionsAreRefused) {
  start(true, {}, true);
  const std::string id = call("POST", "/v1/jobs", quick_spec(2)).body["id"];
  wait_for_state(id, "SUCCEEDED");
  auto c = client();
  auto png = c.Get(("/v1/jobs/" + id + "/map.png?generation=1&size=256").c_str());
  ASSERT_TRUE(png);
  ASSERT_EQ(png->status, 200) << png->body;
  EXPECT_EQ(png->get_header_value("Content-Type"), "image/png");
  EXPECT_EQ(png->body.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png->get_header_value("Cache-Control"), "public, max-age=31536000, immutable");
  const std::string etag = png->get_header_value("ETag");
  ASSERT_FALSE(etag.empty());
  auto again = c.Get(("/v1/jobs/" + id + "/map.png?generation=1&size=256").c_str(),
                     {{"If-None-Match", etag}});
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 304);
  EXPECT_TRUE(again->body.empty());
  // the latest generation may change: revalidate
  auto latest = c.Get(("/v1/jobs/" + id + "/map.png").c_str());
  EXPECT_EQ(latest->get_header_value("Cache-Control"), "no-cache");
  auto no_overlay = c.Get(("/v1/jobs/" + id + "/map.png?generation=1&size=256&overlay=0").c_str());
  EXPECT_NE(no_overlay->get_header_value("ETag"), etag);  // another picture
  expect_error(call("GET", "/v1/jobs/" + id + "/map.png?size=9"), 400, "INVALID_ARGUMENT", "size");
  expect_error(call("GET", "/v1/jobs/" + id + "/map.png?size=99999"), 400, "INVALID_ARGUMENT",
               "size");
  expect_error(call("GET", "/v1/jobs/" + id + "/map.png?size=big"), 400, "INVALID_ARGUMENT",
               "size");
  expect_error(call("GET", "/v1/jobs/" + id + "/map.png?overlay=maybe"), 400, "INVALID_ARGUMENT",
               "overlay");
  expect_error(call("GET", "/v1/jobs/" + id + "/map.png?generation=5"), 404, "NOT_FOUND");
  expect_error(call("GET", "/v1/jobs/" + id + "/map.png?generation=-2"), 400, "INVALID_ARGUMENT",
               "generation");
  auto fit = c.Get(("/v1/jobs/" + id + "/fitness.png").c_str());
  EXPECT_EQ(fit->status, 200);
  EXPECT_EQ(fit->get_header_value("Content-Type"), "image/png");
  auto arena = c.Get("/v1/arenas/env_c_central.png?width=320&height=240&robots=3");
  EXPECT_EQ(arena->status, 200);
  EXPECT_EQ(arena->get_header_value("Content-Type"), "image/png");
  expect_error(call("GET", "/v1/arenas/atlantis.png"), 404, "NOT_FOUND");
  expect_error(call("GET", "/v1/arenas/empty.png?robots=500"), 400, "INVALID_ARGUMENT", "robots");
  expect_error(call("GET", "/v1/jobs/job-999999/map.png"), 404, "NOT_FOUND");
  // a replay's maps, once it has succeeded
  const json r =
      call("POST", "/v1/replays", R"({"controller": "random", "arenas": ["empty"], "steps": 50})")
          .body;
  ASSERT_TRUE(eventually([&] {
    return call("GET", "/v1/replays/" + r["id"].get<std::string>()).body["state"] == "SUCCEEDED";
  }));
  auto rmap = c.Get(("/v1/replays/" + r["id"].get<std::string>() + "/map.png?run=0").c_str());
  EXPECT_EQ(rmap->status, 200);
  expect_error(call("GET", "/v1/replays/" + r["id"].get<std::string>() + "/map.png?run=1"), 404,
               "NOT_FOUND");
}

TEST_F(ApiTest, WithoutARendererImagesAnswer503) {
  start(false);
  call("POST", "/v1/jobs", quick_spec(2));
  expect_error(call("GET", "/v1/arenas/empty.png"), 503, "UNAVAILABLE");
}

TEST_F(ApiTest, ValidateIsADryRun) {
  start(false);
  const Reply bad = call("POST", "/v1/jobs:validate", R"({"schema_version": 1, "arena": "empty",
      "evolution": {"population": -3}})");
  ASSERT_EQ(bad.status, 200);
  EXPECT_EQ(bad.body["valid"], false);
  bool named = false;
  for (const auto& p : bad.body["problems"]) named = named || p["field"] == "evolution.population";
  EXPECT_TRUE(named) << bad.text;
  const Reply good = call("POST", "/v1/jobs:validate", quick_spec(2));
  EXPECT_EQ(good.body["valid"], true);
  EXPECT_EQ(good.body["spec"]["evolution"]["generations"], 2);
  EXPECT_EQ(store_->count_jobs(std::nullopt), 0);  // nothing created
  expect_error(call("POST", "/v1/jobs:validate", "[1]"), 400, "INVALID_ARGUMENT");
}

// A quiet list stream sends the list once, then keep-alive comments; not the list again (it sent
// the whole list every 5 s).
TEST_F(ApiTest, TheJobListStreamIsQuietWhenNothingChanges) {
  start();
  const std::string id = call("POST", "/v1/jobs", quick_spec(2)).body["id"];
  wait_for_state(id, "SUCCEEDED");
  httplib::Client c("127.0.0.1", port_);
  c.set_read_timeout(30, 0);
  std::string text;
  // (two quiet periods: the old loop sent the list again after each keep-alive)
  auto beats = [&] {
    size_t n = 0;
    for (size_t at = text.find(": keep-alive"); at != std::string::npos;
         at = text.find(": keep-alive", at + 1))
      ++n;
    return n;
  };
  c.Get("/v1/events", [&](const char* d, size_t n) {
    text.append(d, n);
    return beats() < 2;
  });
  ASSERT_EQ(beats(), 2u) << text;
  size_t lists = 0;
  for (size_t at = text.find("event: jobs"); at != std::string::npos;
       at = text.find("event: jobs", at + 1))
    ++lists;
  EXPECT_EQ(lists, 1u) << text;
}

TEST_F(ApiTest, TheJobListStreamsChanges) {
  config::ServerConfig cfg;
  cfg.web_root = std::string(SWARM_SOURCE_DIR) + "/web";
  start(false, cfg);
  const std::string id = call("POST", "/v1/jobs", quick_spec(2)).body["id"];
  httplib::Client c("127.0.0.1", port_);
  c.set_read_timeout(30, 0);
  std::string text;
  c.Get("/v1/events", [&](const char* d, size_t n) {
    text.append(d, n);
    return text.find("\n\n", text.find("event: jobs")) == std::string::npos;
  });
  EXPECT_NE(text.find("event: jobs"), std::string::npos) << text;
  EXPECT_NE(text.find("\"id\":\"" + id + "\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"queue_position\":1"), std::string::npos) << text;
  // the dashboard is served, its npm tree, package files and anything outside it are not
  EXPECT_EQ(call("GET", "/index.html").status, 200);
  EXPECT_EQ(call("GET", "/js/api.js").status, 200);
  EXPECT_EQ(call("GET", "/node_modules/uplot/package.json").status, 404);
  EXPECT_EQ(call("GET", "/package.json").status, 404);
  EXPECT_EQ(call("GET", "/package-lock.json").status, 404);
  // the deny list holds after normalisation
  for (const char* p : {"/./package.json", "//node_modules/uplot/package.json",
                        "/css/../package.json", "/js/%2e%2e/package.json"}) {
    const Reply r = call("GET", p);
    EXPECT_EQ(r.status, 404) << p;
    EXPECT_EQ(r.body["error"]["status"], "NOT_FOUND") << p;
  }
  EXPECT_EQ(call("GET", "/").text.find("<!DOCTYPE html>") != std::string::npos ||
                call("GET", "/").text.find("<html") != std::string::npos,
            true);
  const Reply up = call("GET", "/../CMakeLists.txt");
  EXPECT_TRUE(up.status == 404 || up.status == 400) << up.status;
  const Reply up2 = call("GET", "/%2e%2e/CMakeLists.txt");
  EXPECT_TRUE(up2.status == 404 || up2.status == 400) << up2.status;
}

}  // namespace
}  // namespace swarm::api

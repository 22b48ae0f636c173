// Tests for the event streams of server/api: a job's, the job list's, their heartbeats and limits.
#include <gtest/gtest.h>

#include "api_fixture.h"

namespace swarm::api::test_support {
namespace {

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

TEST_F(ApiTest, EventStreamsBeatWhileQuietAndAreCountedPerClient) {
  config::ServerConfig cfg;
  cfg.limits.max_event_streams_per_client = 3;
  // (a heartbeat far shorter than the job: with the default 5 s, a fast machine finished the
  // job, and ended the stream, before the first one)
  cfg.limits.event_heartbeat_s = 0.2;
  start(true, cfg);
  const std::string id = call("POST", "/v1/jobs", quick_spec(400, 300)).body["id"];
  wait_for_state(id, "RUNNING");
  // a client far ahead (Last-Event-ID) gets no generation, but a heartbeat all the same while
  // the job's generations come: the stream writes, so a client that left is noticed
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

// A quiet list stream sends the list once, then keep-alive comments; not the list again (it sent
// the whole list every 5 s).
TEST_F(ApiTest, TheJobListStreamIsQuietWhenNothingChanges) {
  start();
  const std::string id = call("POST", "/v1/jobs", quick_spec(2)).body["id"];
  wait_for_state(id, "SUCCEEDED");
  // the runner frees its slot just after it stores the end state: until then the list says
  // running_jobs 1, and its change to 0 is a change the stream rightly sends
  EXPECT_TRUE(
      eventually([&] { return call("GET", "/v1/jobs").body.value("running_jobs", -1) == 0; }));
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
}  // namespace swarm::api::test_support

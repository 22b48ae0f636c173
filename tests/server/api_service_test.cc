// Tests for the service side of server/api: health, catalogue, metrics, tokens, origins, and bodies
// refused early.
#include <gtest/gtest.h>

#include "api_fixture.h"

namespace swarm::api::test_support {
namespace {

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
  EXPECT_EQ(names,
            (std::vector<std::string>{"coverage", "explore", "explore_connected", "explore_ga",
                                      "explore_map", "explore_nsga2", "explore_qd",
                                      "explore_tether", "quick", "report", "swarm100"}));
  expect_error(call("GET", "/v1/nothing"), 404, "NOT_FOUND");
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

}  // namespace
}  // namespace swarm::api::test_support

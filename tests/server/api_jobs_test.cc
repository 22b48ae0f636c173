// Tests for the jobs resource of server/api: submission, progress, actions, lists, the queue cap
// and full storage.
#include <gtest/gtest.h>

#include "api_fixture.h"

namespace swarm::api::test_support {
namespace {

TEST_F(ApiTest, AJobRunsToTheSameHistoryAsTheEngine) {
  start();
  const std::string spec = quick_spec(4);
  const Reply created = call("POST", "/v1/jobs", spec);
  ASSERT_EQ(created.status, 201) << created.text;
  const std::string id = created.body["id"];
  EXPECT_EQ(created.body["generations"], 4);
  EXPECT_EQ(created.body["spec"]["evolution"]["population"], 12);
  EXPECT_EQ(created.body["spec"]["arena"]["name"], "environment_1");  // resolved inline
  // the stored spec's identity: the hash its genome files carry, and its schema version
  EXPECT_EQ(created.body["spec_hash"], config::spec_hash(config::parse_job(spec).value));
  EXPECT_EQ(created.body["spec_version"], config::kJobSchemaVersion);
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

// A valid job that would hold gigabytes (an Elman net of 64 hidden units with population
// 10,000: its checkpoint alone was 500 MB a commit, server memory 2.6 GB) is refused naming the
// fields that make it so; the limit is the server's (limits.max_job_genes).
TEST_F(ApiTest, AJobBeyondTheGeneLimitIsRefusedNamingItsFields) {
  start(false);
  json big = json::parse(quick_spec(2));
  big["controller"] = {{"type", "elman"}, {"hidden", 64}, {"rab_inputs", true}};
  big["evolution"]["population"] = 10000;
  const Reply r = call("POST", "/v1/jobs", big.dump());
  expect_error(r, 400, "INVALID_ARGUMENT", "evolution.population");
  expect_error(r, 400, "INVALID_ARGUMENT", "controller");
  EXPECT_NE(r.text.find("limits.max_job_genes = 4000000"), std::string::npos) << r.text;
  EXPECT_EQ(store_->count_jobs(std::nullopt), 0);
  const Reply v = call("POST", "/v1/jobs:validate", big.dump());
  EXPECT_EQ(v.body["valid"], false) << v.text;
  // the same job with a population that fits is taken
  big["evolution"]["population"] = 100;
  EXPECT_EQ(call("POST", "/v1/jobs", big.dump()).status, 201);
}

// A submission may name a preset, as the CLI does, with overrides merged over it; the job's
// spec says which preset it came from.
TEST_F(ApiTest, AJobMayBeAPresetWithOverrides) {
  start(false);
  const Reply r =
      call("POST", "/v1/jobs", R"({"preset": "quick", "evolution": {"generations": 2}})");
  ASSERT_EQ(r.status, 201) << r.text;
  EXPECT_EQ(r.body["spec"]["from_preset"], "quick");
  EXPECT_EQ(r.body["spec"]["evolution"]["generations"], 2);
  EXPECT_EQ(r.body["generations"], 2);
  expect_error(call("POST", "/v1/jobs", R"({"preset": "quik"})"), 400, "INVALID_ARGUMENT",
               "preset");
  const Reply v = call("POST", "/v1/jobs:validate", R"({"preset": "report"})");
  EXPECT_EQ(v.body["valid"], true) << v.text;
  EXPECT_EQ(v.body["spec"]["from_preset"], "report");
}

// A job that waits says why: how many jobs run at a time here, how many run, how many are ahead
// (a submitted job sat 44 s in QUEUED with no word); the list says the server's limit.
TEST_F(ApiTest, AQueuedJobSaysWhyItWaits) {
  start(false);  // (the runner is not started: every job stays queued)
  const Reply a = call("POST", "/v1/jobs", quick_spec(1));
  const Reply b = call("POST", "/v1/jobs", quick_spec(1));
  ASSERT_EQ(b.status, 201) << b.text;
  EXPECT_EQ(b.body["queue_position"], 2);
  const std::string note = b.body.value("queue_note", "");
  EXPECT_NE(note.find("runs 1 job at a time (max_running_jobs)"), std::string::npos) << note;
  EXPECT_NE(note.find("1 queued ahead of this one"), std::string::npos) << note;
  EXPECT_EQ(a.body.value("queue_note", "").find("ahead"), std::string::npos);
  const Reply list = call("GET", "/v1/jobs");
  EXPECT_EQ(list.body["max_running_jobs"], 1);
  EXPECT_EQ(list.body["running_jobs"], 0);
  const Reply cancelled = call("POST", "/v1/jobs/" + a.body["id"].get<std::string>() + ":cancel");
  EXPECT_FALSE(cancelled.body.contains("queue_note"));  // (only while QUEUED)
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

}  // namespace
}  // namespace swarm::api::test_support

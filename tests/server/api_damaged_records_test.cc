// Every route that reads stored records, each with a record damaged under it (a wrong checksum,
// as a flipped byte leaves): it answers DATA_LOSS naming the record, or serves what is intact
// and names what it left out, and the server goes on answering. Before, an event stream of a job
// with a damaged generation ended the process, and a replay with a damaged run answered 200
// with a cut-off body and then ended it; a page stopped at a damaged record.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <regex>
#include <set>

#include "api_fixture.h"

namespace swarm::api::test_support {
namespace {

// A wrong checksum on the rows `where` selects of `table` (only crc changes: no trigger reseals
// it), through a connection of its own as another process would.
void damage(const std::filesystem::path& db_path, const std::string& table,
            const std::string& where) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(db_path.c_str(), &db), SQLITE_OK);
  sqlite3_busy_timeout(db, 10000);
  const std::string sql = "UPDATE " + table + " SET crc = crc + 1 WHERE " + where;
  ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK)
      << sqlite3_errmsg(db);
  EXPECT_EQ(sqlite3_changes(db), 1) << sql;
  sqlite3_close(db);
}

// What a route must do with the damage under it.
enum class Expect {
  kOk,           // 200: it reads no damaged record
  kDataLoss,     // 500 DATA_LOSS naming `record`, with nothing sent before
  kListNames,    // 200, `record` in damaged_records
  kStreamError,  // 200 event stream with an error event naming `record`, then its end
  kStreamNames,  // 200 event stream whose first event names `record` in damaged_records
  kStreamOk,     // 200 event stream to its end, with no error event
};

struct Case {
  std::string path;
  Expect expect;
  std::string record;  // the damaged record it meets ("" for kOk)
};

TEST_F(ApiTest, EveryRouteThatReadsRecordsSurvivesADamagedOne) {
  start(true, {}, /*images=*/true);
  // three jobs (the middle one's record damaged) and two replays (one's run damaged, the
  // other's record)
  const std::string a = call("POST", "/v1/jobs", quick_spec(3)).body["id"];
  const std::string b = call("POST", "/v1/jobs", quick_spec(1)).body["id"];
  const std::string c = call("POST", "/v1/jobs", quick_spec(1)).body["id"];
  // and a map_elites job, whose generation 1's archive changes are damaged
  json qd = json::parse(quick_spec(3));
  qd["evolution"] = {{"algorithm", "map_elites"},
                     {"population", 8},
                     {"generations", 3},
                     {"archive", {{"descriptors", {"path_length_m"}}, {"bins", {8}}}}};
  const std::string q = call("POST", "/v1/jobs", qd.dump()).body["id"];
  for (const std::string& id : {a, b, c, q}) wait_for_state(id, "SUCCEEDED");
  const json archive0 = call("GET", "/v1/jobs/" + q + "/archive?generation=0").body;
  ASSERT_FALSE(archive0["cells"].empty()) << archive0.dump();
  const std::string cell0 = std::to_string(archive0["cells"][0]["index"].get<int>());
  auto get = [this](const std::string& rid) { return call("GET", "/v1/replays/" + rid).body; };
  const std::string replay_req =
      R"({"job": ")" + a + R"(", "arenas": ["empty"], "seeds": [1, 2], "steps": 60})";
  const std::string r1 = call("POST", "/v1/replays", replay_req).body["id"];
  ASSERT_EQ(wait_replay(get, r1)["state"], "SUCCEEDED");
  const std::string r2 = call("POST", "/v1/replays", replay_req).body["id"];
  ASSERT_EQ(wait_replay(get, r2)["state"], "SUCCEEDED");

  // job a: its best generation's row and generation 0's recorded trial (the best is what
  // genomes/best reads; a generation other than the best keeps the default views intact)
  const int best = store_->best_generation(a)->generation;
  const int other = best == 0 ? 1 : 0;
  const std::string g_best = std::to_string(best), g_other = std::to_string(other);
  const auto db = store_->database_path();
  damage(db, "jobs", "id = '" + b + "'");
  damage(db, "generations", "job_id = '" + a + "' AND generation = " + g_best);
  damage(db, "generation_results", "job_id = '" + a + "' AND generation = " + g_other);
  damage(db, "replay_runs", "replay_id = '" + r1 + "' AND run = 1");
  damage(db, "replays", "id = '" + r2 + "'");
  damage(db, "archive_changes", "job_id = '" + q + "' AND generation = 1");
  damage(db, "generation_recordings", "job_id = '" + a + "' AND generation = " + g_other);
  damage(db, "replay_recordings", "replay_id = '" + r1 + "' AND run = 0");
  const std::string recording_other = a + " generation " + g_other + " recording";
  const std::string recording_run0 = r1 + " run 0 recording";
  const std::string archive1 = q + " generation 1 archive";
  const std::string gen_best = a + " generation " + g_best;
  const std::string trial_other = a + " generation " + g_other + " recorded trial";
  const std::string run1 = r1 + " run 1";

  const std::vector<Case> cases = {
      {"/healthz", Expect::kOk, ""},
      {"/v1/auth", Expect::kOk, ""},
      {"/metrics", Expect::kOk, ""},
      {"/v1/arenas", Expect::kOk, ""},
      {"/v1/arenas/empty", Expect::kOk, ""},
      {"/v1/arenas/empty.png", Expect::kOk, ""},
      {"/v1/presets", Expect::kOk, ""},
      {"/v1/genomes", Expect::kOk, ""},
      {"/v1/genomes/report", Expect::kOk, ""},
      {"/v1/openapi.json", Expect::kOk, ""},
      {"/v1/schemas", Expect::kOk, ""},
      {"/v1/schemas/job.json", Expect::kOk, ""},
      {"/v1/jobs", Expect::kListNames, b},
      {"/v1/jobs/" + b, Expect::kDataLoss, b},
      {"/v1/jobs/" + b + "/events", Expect::kDataLoss, b},
      {"/v1/jobs/" + b + "/generations", Expect::kDataLoss, b},
      {"/v1/jobs/" + a, Expect::kOk, ""},
      {"/v1/jobs/" + a + "/generations", Expect::kListNames, gen_best},
      {"/v1/jobs/" + a + "/events", Expect::kStreamError, gen_best},
      {"/v1/events", Expect::kStreamNames, b},
      {"/v1/jobs/" + a + "/genomes/best", Expect::kDataLoss, gen_best},
      {"/v1/jobs/" + a + "/genomes/" + g_best, Expect::kDataLoss, gen_best},
      {"/v1/jobs/" + a + "/genomes/" + g_other, Expect::kOk, ""},
      // (a job without evolution.validation: its champion is its best generation)
      {"/v1/jobs/" + a + "/genomes/champion", Expect::kDataLoss, gen_best},
      {"/v1/jobs/" + a + "/validations", Expect::kOk, ""},
      {"/v1/jobs/" + a + "/metrics?generation=" + g_best, Expect::kDataLoss, gen_best},
      {"/v1/jobs/" + a + "/metrics?generation=" + g_other, Expect::kOk, ""},
      {"/v1/jobs/" + a + "/map?generation=" + g_other, Expect::kDataLoss, trial_other},
      {"/v1/jobs/" + a + "/map?generation=2", best == 2 ? Expect::kDataLoss : Expect::kOk,
       best == 2 ? gen_best : ""},
      {"/v1/jobs/" + a + "/map.png?generation=" + g_other, Expect::kDataLoss, trial_other},
      {"/v1/jobs/" + a + "/map.png?generation=" + g_best, Expect::kDataLoss, gen_best},
      {"/v1/jobs/" + a + "/fitness.png", Expect::kDataLoss, gen_best},
      {"/v1/jobs/" + c + "/fitness.png", Expect::kOk, ""},
      // (the archive of a generation is its changes applied in order: from generation 1 on)
      {"/v1/jobs/" + q + "/archive", Expect::kDataLoss, archive1},
      {"/v1/jobs/" + q + "/archive?generation=0", Expect::kOk, ""},
      {"/v1/jobs/" + q + "/archive.png", Expect::kDataLoss, archive1},
      {"/v1/jobs/" + q + "/archive.png?generation=0", Expect::kOk, ""},
      {"/v1/jobs/" + q + "/archive/cells/" + cell0 + "/genome", Expect::kDataLoss, archive1},
      {"/v1/jobs/" + q + "/archive/cells/" + cell0 + "/genome?generation=0", Expect::kOk, ""},
      {"/v1/replays", Expect::kListNames, r2},
      {"/v1/replays/" + r1, Expect::kDataLoss, run1},
      {"/v1/replays/" + r1 + "?view=BASIC", Expect::kOk, ""},
      {"/v1/replays/" + r1 + "/events", Expect::kStreamOk, ""},
      {"/v1/replays/" + r1 + "/map.png?run=1", Expect::kDataLoss, run1},
      {"/v1/replays/" + r1 + "/map.png?run=0", Expect::kOk, ""},
      {"/v1/replays/" + r1 + "/runs/1/trajectory", Expect::kDataLoss, run1},
      {"/v1/jobs/" + a + "/generations/" + g_other + "/recording.mcap", Expect::kDataLoss,
       recording_other},
      {"/v1/jobs/" + a + "/generations/" + g_best + "/recording.mcap", Expect::kOk, ""},
      {"/v1/replays/" + r1 + "/runs/0/recording.mcap", Expect::kDataLoss, recording_run0},
      {"/v1/replays/" + r1 + "/runs/1/recording.mcap", Expect::kOk, ""},
      {"/v1/replays/" + r2 + "/runs/0/recording.mcap", Expect::kDataLoss, r2},
      {"/v1/replays/" + r2, Expect::kDataLoss, r2},
      {"/v1/replays/" + r2 + "/events", Expect::kDataLoss, r2},
      {"/v1/replays/" + r2 + "/runs/0/trajectory", Expect::kDataLoss, r2},
  };
  for (const Case& k : cases) {
    SCOPED_TRACE(k.path);
    if (k.expect == Expect::kStreamError || k.expect == Expect::kStreamNames ||
        k.expect == Expect::kStreamOk) {
      int status = 0;
      const std::string text =
          read_events(port_, k.path, {},
                      k.expect == Expect::kStreamNames ? "event: jobs" : "event: end", &status);
      EXPECT_EQ(status, 200);
      if (k.expect == Expect::kStreamOk) {
        EXPECT_NE(text.find("event: end"), std::string::npos) << text;
        EXPECT_EQ(text.find("event: error"), std::string::npos) << text;
      } else if (k.expect == Expect::kStreamError) {
        EXPECT_NE(text.find("event: error\ndata: "), std::string::npos) << text;
        EXPECT_NE(text.find("DATA_LOSS"), std::string::npos) << text;
        EXPECT_NE(text.find(k.record), std::string::npos) << text;
        // and it went on past it: every other generation and the end
        EXPECT_EQ(count(text, "event: generation"), 2) << text;
        EXPECT_NE(text.find("event: end"), std::string::npos) << text;
      } else {
        const size_t at = text.find("event: jobs\ndata: ");
        ASSERT_NE(at, std::string::npos) << text;
        const json first = json::parse(text.substr(at + 18, text.find('\n', at + 18) - at - 18));
        EXPECT_EQ(first["damaged_records"], json::array({k.record})) << first.dump();
      }
    } else {
      const Reply r = call("GET", k.path);
      if (k.expect == Expect::kDataLoss) {
        expect_error(r, 500, "DATA_LOSS", "record");
        EXPECT_NE(r.text.find(k.record), std::string::npos) << r.text;
      } else if (k.path.find(".png") != std::string::npos ||
                 k.path.find(".mcap") != std::string::npos) {
        EXPECT_EQ(r.status, 200) << r.text.substr(0, 300);
      } else {
        ASSERT_EQ(r.status, 200) << r.text.substr(0, 300);
        ASSERT_TRUE(r.body.is_object() || k.path == "/metrics") << r.text.substr(0, 300);
        if (k.expect == Expect::kListNames) {
          EXPECT_EQ(r.body["damaged_records"], json::array({k.record})) << r.text.substr(0, 300);
        } else if (r.body.is_object() && k.path != "/healthz") {
          EXPECT_FALSE(r.body.contains("damaged_records")) << r.text.substr(0, 300);
        }
      }
    }
    // and the server still answers
    const Reply health = call("GET", "/healthz");
    ASSERT_EQ(health.status, 200) << "after " << k.path;
  }
  // every GET route the router has is in the table (a new route needs its case)
  for (const auto& [method, pattern] : api_->route_table()) {
    if (method != "GET") continue;
    const std::regex re(pattern);
    bool covered = false;
    for (const Case& k : cases)
      covered = covered || std::regex_match(k.path.substr(0, k.path.find('?')), re);
    EXPECT_TRUE(covered) << "no case for GET " << pattern;
  }
}

// Paging goes on past a damaged record in both orders and names it on the page that met it
// (job-000002 damaged: a page of 1 ended at job-000001 with no next_page_token).
TEST_F(ApiTest, PagesGoOnPastADamagedRecord) {
  start(false);  // (jobs stay queued)
  std::vector<std::string> ids;
  for (int k = 0; k < 4; ++k) ids.push_back(call("POST", "/v1/jobs", quick_spec(1)).body["id"]);
  damage(store_->database_path(), "jobs", "id = '" + ids[1] + "'");
  for (const std::string order : {"", "&order_by=create_time%20desc"}) {
    SCOPED_TRACE(order);
    std::vector<std::string> seen, damaged;
    std::string token;
    for (int pages = 0; pages < 10; ++pages) {
      const Reply r = call(
          "GET", "/v1/jobs?page_size=1" + order + (token.empty() ? "" : "&page_token=" + token));
      ASSERT_EQ(r.status, 200) << r.text;
      for (const json& j : r.body["jobs"]) seen.push_back(j["id"]);
      for (const json& d : r.body.value("damaged_records", json::array())) damaged.push_back(d);
      if (!r.body.contains("next_page_token")) break;
      token = r.body["next_page_token"];
    }
    std::vector<std::string> want = {ids[0], ids[2], ids[3]};
    if (!order.empty()) want = {ids[3], ids[2], ids[0]};
    EXPECT_EQ(seen, want);
    EXPECT_EQ(damaged, std::vector<std::string>{ids[1]});
  }
}

}  // namespace
}  // namespace swarm::api::test_support

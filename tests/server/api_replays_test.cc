// Tests for the replays resource of server/api: the generalisation matrix, bounds, cancel, delete
// and lists.
#include <gtest/gtest.h>

#include "api_fixture.h"

namespace swarm::api::test_support {
namespace {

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
  const service::ReplayOutput direct = service::run_replay(q.value);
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

TEST_F(ApiTest, AReplayBranchesEachRunFromItsStateAtAStep) {
  start();
  auto get = [this](const std::string& rid) { return call("GET", "/v1/replays/" + rid).body; };
  const std::string run =
      R"("genome": "explore_map", "arenas": ["heldout_office"], "seeds": [1, 2], "steps": 200,
         "robots": 4)";
  const json plain = wait_replay(get, call("POST", "/v1/replays", "{" + run + "}").body["id"]);
  ASSERT_EQ(plain["state"], "SUCCEEDED") << plain.dump().substr(0, 500);
  const Reply created = call("POST", "/v1/replays",
                             "{" + run + R"(, "branch": {"from_step": 80, "then": "frontier"}})");
  ASSERT_EQ(created.status, 201) << created.text;
  EXPECT_EQ(created.body["request"]["branch"],
            json::parse(R"({"from_step": 80, "then": "frontier"})"));
  EXPECT_EQ(
      created.body["summary"],
      "genome of explore_map (generation 120) on heldout_office x 2 seeds, branched at step 80 "
      "to frontier");
  const json done = wait_replay(get, created.body["id"]);
  ASSERT_EQ(done["state"], "SUCCEEDED") << done.dump().substr(0, 500);
  const json& runs = done["result"]["runs"];
  ASSERT_EQ(runs.size(), 4u);  // each run, then its branch
  // the runs are as without branches: the same runs, matrix and mean
  const json& before = plain["result"]["runs"];
  EXPECT_EQ(runs[0], before[0]);
  EXPECT_EQ(runs[2], before[1]);
  EXPECT_EQ(done["result"]["mean"], plain["result"]["mean"]);
  EXPECT_EQ(done["result"]["matrix"], plain["result"]["matrix"]);
  EXPECT_EQ(runs[1]["branch"], json::parse(R"({"of_run": 0, "from_step": 80, "index": 1,
                                               "controller": "frontier", "noise": "the run's"})"));
  EXPECT_EQ(runs[3]["branch"]["of_run"], 2);
  EXPECT_EQ(runs[3]["seed"], 2);
  // a branch plays as a run: the run's poses up to the step, then its own
  const json& mine = runs[1]["trajectory"]["poses"];
  const json& trunk = runs[0]["trajectory"]["poses"];
  ASSERT_EQ(mine.size(), 200u);
  for (int k = 0; k < 80; ++k) EXPECT_EQ(mine[k], trunk[k]) << k;
  EXPECT_NE(mine[199], trunk[199]);
  EXPECT_NE(runs[1]["map"]["cells"], runs[0]["map"]["cells"]);
  const Reply played =
      call("GET", "/v1/replays/" + done["id"].get<std::string>() + "/runs/1/trajectory");
  ASSERT_EQ(played.status, 200) << played.text.substr(0, 300);
  EXPECT_EQ(played.body["trajectory"], runs[1]["trajectory"]);
  // branches: the genome's own controllers, each branch's noise drawn anew, and again the same
  const std::string luck_req =
      R"({"genome": "explore_map", "arenas": ["heldout_office"], "seeds": [1], "steps": 200,
          "robots": 4, "branch": {"from_step": 80, "branches": 2}})";
  const json two = wait_replay(get, call("POST", "/v1/replays", luck_req).body["id"]);
  ASSERT_EQ(two["state"], "SUCCEEDED") << two.dump().substr(0, 500);
  ASSERT_EQ(two["result"]["runs"].size(), 3u);
  EXPECT_EQ(two["result"]["runs"][2]["branch"]["noise"], "redrawn");
  EXPECT_EQ(two["result"]["runs"][2]["branch"]["controller"], "genome");
  EXPECT_NE(two["result"]["runs"][1]["trajectory"]["poses"][199],
            two["result"]["runs"][2]["trajectory"]["poses"][199]);
  const json again = wait_replay(get, call("POST", "/v1/replays", luck_req).body["id"]);
  EXPECT_EQ(again["result"], two["result"]);

  // refused, naming the field
  const std::string head = "{" + run + R"(, "branch": )";
  expect_error(call("POST", "/v1/replays", head + R"({"from_step": 200, "then": "random"}})"), 400,
               "INVALID_ARGUMENT", "branch.from_step");
  expect_error(call("POST", "/v1/replays", head + R"({"from_step": 0, "then": "random"}})"), 400,
               "INVALID_ARGUMENT", "branch.from_step");
  expect_error(call("POST", "/v1/replays", head + R"({"from_step": 5, "then": "dance"}})"), 400,
               "INVALID_ARGUMENT", "branch.then");
  expect_error(call("POST", "/v1/replays", head + R"({"from_step": 5}})"), 400, "INVALID_ARGUMENT",
               "branch");
  expect_error(call("POST", "/v1/replays", head + R"({"from_step": 5, "branches": 101}})"), 400,
               "INVALID_ARGUMENT", "branch.branches");
  expect_error(
      call("POST", "/v1/replays", head + R"({"from_step": 5, "then": "random", "at": 1}})"), 400,
      "INVALID_ARGUMENT", "branch.at");
  expect_error(
      call(
          "POST", "/v1/replays",
          R"({"genome": "explore_map", "suite": "heldout", "branch": {"from_step": 5, "then": "random"}})"),
      400, "INVALID_ARGUMENT", "branch");
  // runs and their branches count against max_replay_runs (500)
  std::string seeds = "[1";
  for (int s = 2; s <= 200; ++s) seeds += "," + std::to_string(s);
  seeds += "]";
  expect_error(call("POST", "/v1/replays",
                    R"({"genome": "explore_map", "arenas": ["empty"], "steps": 50, "seeds": )" +
                        seeds + R"(, "branch": {"from_step": 5, "branches": 2}})"),
               400, "INVALID_ARGUMENT", "branch.branches");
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

}  // namespace
}  // namespace swarm::api::test_support

// Tests for the maps and images of server/api: recorded maps, PNGs with ETags, and no renderer.
#include <gtest/gtest.h>

#include "api_fixture.h"

namespace swarm::api::test_support {
namespace {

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

}  // namespace
}  // namespace swarm::api::test_support

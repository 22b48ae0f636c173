// Tests for what the store keeps of a job and how the API reads it back: a database written
// before the generation rows lost their genome files is served whole, and pictures and genome
// downloads read the job's stored spec once.
#include <gtest/gtest.h>

#include "api_fixture.h"

namespace swarm::api::test_support {
namespace {

const std::filesystem::path kFixture =
    std::filesystem::path(SWARM_SOURCE_DIR) / "tests/server/fixtures/schema5";

json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

bool is_png(const std::string& body) {
  return body.rfind("\x89PNG\r\n\x1a\n", 0) == 0;
}

TEST_F(ApiTest, ADatabaseOfSchema5IsServedWhole) {
  // (the fixture's files where start() opens its data directory)
  const auto dir = data_dir();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (const char* f : {"swarmmap.db", "LEDGER"}) std::filesystem::copy_file(kFixture / f, dir / f);
  start(true, {}, true, true);
  const Reply job = call("GET", "/v1/jobs/job-000001");
  ASSERT_EQ(job.status, 200) << job.text;
  EXPECT_EQ(job.body["state"], "SUCCEEDED");
  EXPECT_EQ(job.body["generation"], 3);
  EXPECT_EQ(job.body["spec"]["name"], "fixture");
  // schema 7 filled in its spec's identity from the stored text: the hash its genome files carry
  EXPECT_EQ(job.body["spec_version"], 1);
  EXPECT_EQ(job.body["spec_hash"], read_json(kFixture / "expected/genome_best.json")["spec_hash"]);
  const Reply gens = call("GET", "/v1/jobs/job-000001/generations");
  ASSERT_EQ(gens.status, 200);
  ASSERT_EQ(gens.body["generations"].size(), 3u);
  for (int g = 0; g < 3; ++g) {
    const std::string n = std::to_string(g), q = "?generation=" + n;
    // the genome file, made now from the row's genes and the job, is the one stored then
    const Reply genome = call("GET", "/v1/jobs/job-000001/genomes/" + n);
    ASSERT_EQ(genome.status, 200) << genome.text;
    EXPECT_EQ(genome.body, read_json(kFixture / ("expected/genome_" + n + ".json"))) << g;
    EXPECT_EQ(genome.body["fitness"], gens.body["generations"][g]["best"]);
    const Reply metrics = call("GET", "/v1/jobs/job-000001/metrics" + q);
    ASSERT_EQ(metrics.status, 200);
    EXPECT_EQ(metrics.body, read_json(kFixture / ("expected/metrics_" + n + ".json"))) << g;
    const Reply map = call("GET", "/v1/jobs/job-000001/map" + q);
    ASSERT_EQ(map.status, 200);
    EXPECT_EQ(map.body["cells"].size(),
              map.body["width"].get<size_t>() * map.body["height"].get<size_t>());
    const Reply png = call("GET", "/v1/jobs/job-000001/map.png" + q + "&size=128");
    EXPECT_EQ(png.status, 200) << png.text;
    EXPECT_TRUE(is_png(png.text)) << g;
  }
  const Reply best = call("GET", "/v1/jobs/job-000001/genomes/best");
  ASSERT_EQ(best.status, 200);
  EXPECT_EQ(best.body, read_json(kFixture / "expected/genome_best.json"));
  EXPECT_TRUE(is_png(call("GET", "/v1/jobs/job-000001/fitness.png").text));
  const Reply replay = call("GET", "/v1/replays/replay-000001");
  ASSERT_EQ(replay.status, 200);
  EXPECT_EQ(replay.body["state"], "SUCCEEDED");
  EXPECT_EQ(replay.body["result"]["runs"].size(), 2u);
  for (const char* run : {"0", "1"}) {
    EXPECT_TRUE(
        is_png(call("GET", std::string("/v1/replays/replay-000001/map.png?run=") + run).text));
    EXPECT_EQ(
        call("GET", std::string("/v1/replays/replay-000001/runs/") + run + "/trajectory").status,
        200);
  }
  // a replay of its stored best genome runs, and the job's later generations would be new rows
  const Reply again =
      call("POST", "/v1/replays", R"({"job": "job-000001", "arenas": ["empty"], "steps": 20})");
  ASSERT_EQ(again.status, 201) << again.text;
  EXPECT_TRUE(eventually([&] {
    return call("GET", "/v1/replays/" + again.body["id"].get<std::string>() + "?view=BASIC")
               .body["state"] == "SUCCEEDED";
  }));
}

TEST_F(ApiTest, PicturesAndGenomesReadTheStoredSpecOnce) {
  start(true, {}, true);
  const std::string id = call("POST", "/v1/jobs", quick_spec(3)).body["id"];
  wait_for_state(id, "SUCCEEDED");
  ASSERT_EQ(call("GET", "/v1/jobs/" + id + "/map.png?generation=0").status, 200);
  const uint64_t reads = config::stored_job_reads();
  for (int g = 0; g < 3; ++g) {
    const std::string n = std::to_string(g);
    for (const char* size : {"64", "96"})
      EXPECT_EQ(call("GET", "/v1/jobs/" + id + "/map.png?generation=" + n + "&size=" + size).status,
                200);
    EXPECT_EQ(call("GET", "/v1/jobs/" + id + "/genomes/" + n).status, 200);
  }
  EXPECT_EQ(call("GET", "/v1/jobs/" + id + "/genomes/best").status, 200);
  EXPECT_EQ(config::stored_job_reads(), reads);  // no request parsed the spec again
}

}  // namespace
}  // namespace swarm::api::test_support

// The run recorder: which topics a run gets, how often, and at which log times (read back by a
// walker of the uncompressed file; tests/mcap/read_recording.mjs reads real runs with Foxglove's
// libraries).
#include "mcap/run_recorder.h"

#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <string>

#include "config/arena_json.h"
#include "swarm/mapping.h"

namespace swarm::mcap {
namespace {

template <class T>
T at(const std::string& b, size_t off) {
  T v{};
  if (off + sizeof(T) <= b.size()) std::memcpy(&v, b.data() + off, sizeof(T));
  return v;
}

struct Read {
  std::map<uint16_t, std::string> topics;
  std::map<std::string, std::vector<uint64_t>> times;  // per topic, the messages' log times
};

// topics and message times of an uncompressed recording (records, and those inside chunks)
void walk(const std::string& b, size_t from, size_t to, Read& r) {
  while (from + 9 <= to) {
    const uint8_t op = static_cast<uint8_t>(b[from]);
    const uint64_t len = at<uint64_t>(b, from + 1);
    const size_t c = from + 9;
    if (op == 0x04) {  // channel: id, schema, topic
      const uint32_t n = at<uint32_t>(b, c + 4);
      r.topics[at<uint16_t>(b, c)] = b.substr(c + 8, n);
    } else if (op == 0x05) {
      r.times[r.topics.at(at<uint16_t>(b, c))].push_back(at<uint64_t>(b, c + 6));
    } else if (op == 0x06) {
      const uint32_t name = at<uint32_t>(b, c + 28);
      const size_t records = c + 32 + name + 8;
      walk(b, records, records + at<uint64_t>(b, c + 32 + name), r);
    } else if (op == 0x0F) {
      return;  // the data section's end
    }
    from = c + len;
  }
}

struct Recorded {
  std::string file;
  Read read;
};

Recorded record(int robots, int64_t steps, bool rab, Localisation loc, RecordingOptions o) {
  SimulationSpec spec;
  auto arena = config::load_arena("environment_1");
  EXPECT_TRUE(arena.ok());
  spec.arena = arena.value;
  spec.robots = robots;
  spec.rab.enabled = rab;
  spec.localisation.mode = loc;
  spec.seed = 5;
  auto sim = Simulation::create(spec, braitenberg_controllers(spec.epuck));
  EXPECT_TRUE(sim.ok());
  SharedMapper mapper(spec.arena, MappingParams{}, spec.epuck, spec.ir);
  sim.value->add_observer(&mapper);
  sim.value->set_shared_map(&mapper);
  Recorded run;
  o.compression = Compression::kNone;
  RunRecorder rec(
      [&](std::string_view b) {
        run.file.append(b);
        return true;
      },
      o, steps, {{"job", "job-000001"}});
  sim.value->add_observer(&rec);
  sim.value->run(steps);
  EXPECT_TRUE(rec.finish());
  walk(run.file, 8, run.file.size(), run.read);
  return run;
}

TEST(RunRecorder, RecordsEveryStepAndTheMapEverySecondAndAtTheEnd) {
  const Recorded r = record(3, 25, true, Localisation::kGroundTruth, {});
  const auto& t = r.read.times;
  ASSERT_EQ(t.at("/poses").size(), 25u);
  for (size_t k = 0; k < 25; ++k) EXPECT_EQ(t.at("/poses")[k], (k + 1) * 100'000'000u);
  EXPECT_EQ(t.at("/tf").size(), 25u);
  EXPECT_EQ(t.at("/tf_static"), std::vector<uint64_t>{0});
  for (int k = 0; k < 3; ++k) EXPECT_EQ(t.at("/robot_" + std::to_string(k) + "/ir").size(), 200u);
  EXPECT_EQ(t.at("/rab/links").size(), 25u);
  EXPECT_EQ(t.at("/rab/connected_fraction").size(), 25u);
  // steps 10, 20 (every second) and 25 (the last)
  EXPECT_EQ(t.at("/map"), (std::vector<uint64_t>{1'000'000'000u, 2'000'000'000u, 2'500'000'000u}));
  EXPECT_EQ(t.count("/truth/poses"), 0u) << "ground truth: /poses is the truth";
}

TEST(RunRecorder, ThinsAsAskedButKeepsTheLastStep) {
  RecordingOptions o;
  o.every_steps = 4;
  o.map_every_steps = 7;
  const Recorded r = record(2, 22, false, Localisation::kOdometry, o);
  const auto& t = r.read.times;
  std::vector<uint64_t> want;
  for (uint64_t k : {4, 8, 12, 16, 20, 22}) want.push_back(k * 100'000'000u);
  EXPECT_EQ(t.at("/poses"), want);
  EXPECT_EQ(t.at("/truth/poses"), want) << "localised: the truth beside every believed pose";
  EXPECT_EQ(t.at("/map"),
            (std::vector<uint64_t>{700'000'000u, 1'400'000'000u, 2'100'000'000u, 2'200'000'000u}));
  EXPECT_EQ(t.count("/rab/links"), 0u) << "R&B off: no links";
}

TEST(RunRecorder, BoundsThinARecordingAsBoundedOptionsSays) {
  RecordingOptions o;
  o.max_poses = 20;     // 2 robots x 22 steps = 44 poses: every 3rd step
  o.max_map_cells = 1;  // a map at most: one map's worth of seconds
  const Recorded r = record(2, 22, false, Localisation::kGroundTruth, o);
  std::vector<uint64_t> want;
  for (uint64_t k : {3, 6, 9, 12, 15, 18, 21, 22}) want.push_back(k * 100'000'000u);
  EXPECT_EQ(r.read.times.at("/poses"), want);
  EXPECT_EQ(r.read.times.at("/map"), std::vector<uint64_t>{2'200'000'000u}) << "the last only";
}

TEST(RunRecorder, BoundedOptionsKeepARecordingWithinItsBudget) {
  // 4 robots x 1000 steps: everything, the map every second
  RecordingOptions a = bounded_options(4, 1000, 0.1, 40'000, 100'000, 20'000'000);
  EXPECT_EQ(a.every_steps, 1);
  EXPECT_EQ(a.map_every_steps, 10);
  // 1000 robots x 10000 steps: 1e7 poses -> every 100th step
  RecordingOptions b = bounded_options(1000, 10'000, 0.1, 40'000, 100'000, 20'000'000);
  EXPECT_EQ(b.every_steps, 100);
  // a 4M-cell map over 1000 s: 1001 maps of 4e6 cells > 2e7 -> every 5 maps' worth of seconds
  RecordingOptions c = bounded_options(4, 10'000, 0.1, 4'000'000, 100'000, 20'000'000);
  EXPECT_EQ(c.map_every_steps, 10 * 201);
  EXPECT_LE((10'000 / c.map_every_steps + 1) * 4'000'000, 20'000'000 + 4'000'000);
}

TEST(RunRecorder, GenesTextReadsBackExactly) {
  const std::vector<double> g{0.1, -1.0 / 3, 1e-300, 12345.678901234567};
  const std::string t = genes_text(g);
  std::vector<double> back;
  for (size_t p = 0; p <= t.size();) {
    const size_t q = std::min(t.find(',', p), t.size());
    back.push_back(std::stod(t.substr(p, q - p)));
    p = q + 1;
  }
  EXPECT_EQ(back, g);
}

}  // namespace
}  // namespace swarm::mcap

// Tests for server/store/trial_record_codec.cc: a recorded trial survives encoding exactly
// (grid, final poses, metrics; paths to float precision), and malformed bytes are refused.
#include "store/trial_record_codec.h"

#include <gtest/gtest.h>

#include "config/job_json.h"

namespace swarm::store {
namespace {

TrialRecord quick_record() {
  Experiment e = config::load_job("quick").value;
  e.steps = 300;
  Rng rng(3);
  const auto genes = random_population(1, weight_count(e.network), rng);
  return record_trial(ExperimentModel(e), genes[0], 2, 5, 0);
}

TEST(TrialRecordCodec, RoundTripKeepsTheGridAndPosesExactly) {
  const TrialRecord t = quick_record();
  ASSERT_GT(t.grid.size(), 0u);
  ASSERT_FALSE(t.paths.empty());
  // start pose + one per step
  EXPECT_EQ(t.paths[0].size(), 301u);
  EXPECT_EQ(t.steps, 300);
  const std::string bytes = encode_trial_record(t);
  // deflated: far smaller than the grid's 3 bytes per cell alone
  EXPECT_LT(bytes.size(), t.grid.size() * 3 / 2);
  const auto back = decode_trial_record(bytes);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->generation, 2);
  EXPECT_EQ(back->genome_index, 5);
  EXPECT_EQ(back->seed, t.seed);
  EXPECT_EQ(back->grid.width, t.grid.width);
  EXPECT_EQ(back->grid.origin_x_m, t.grid.origin_x_m);
  EXPECT_EQ(back->grid.log_odds, t.grid.log_odds);
  EXPECT_EQ(back->grid.visited, t.grid.visited);
  EXPECT_EQ(back->result.fitness, t.result.fitness);
  EXPECT_EQ(back->result.map.coverage, t.result.map.coverage);
  EXPECT_EQ(back->result.path_length_m, t.result.path_length_m);
  EXPECT_EQ(back->result.health.projection_passes, t.result.health.projection_passes);
  ASSERT_EQ(back->final_poses.size(), t.final_poses.size());
  for (size_t r = 0; r < t.final_poses.size(); ++r) {
    EXPECT_EQ(back->final_poses[r].x_m, t.final_poses[r].x_m);
    EXPECT_EQ(back->final_poses[r].yaw_rad, t.final_poses[r].yaw_rad);
    // the path ends where the robot ended
    EXPECT_EQ(t.paths[r].back().x_m, t.final_poses[r].x_m);
  }
  ASSERT_EQ(back->paths.size(), t.paths.size());
  for (size_t r = 0; r < t.paths.size(); ++r) {
    ASSERT_EQ(back->paths[r].size(), t.paths[r].size());
    for (size_t k = 0; k < t.paths[r].size(); ++k)
      EXPECT_NEAR(back->paths[r][k].x_m, t.paths[r][k].x_m, 1e-6);
  }
}

TEST(TrialRecordCodec, MalformedBytesAreRefused) {
  const std::string bytes = encode_trial_record(quick_record());
  EXPECT_FALSE(decode_trial_record(""));
  EXPECT_FALSE(decode_trial_record("SWTR"));
  EXPECT_FALSE(decode_trial_record(bytes.substr(0, bytes.size() / 2)));  // truncated
  std::string magic = bytes;
  magic[0] = 'X';
  EXPECT_FALSE(decode_trial_record(magic));
  std::string format = bytes;
  format[4] = 9;
  EXPECT_FALSE(decode_trial_record(format));
  std::string huge = bytes;
  huge[15] = 0x7f;  // claims an enormous raw size: refused before allocating
  EXPECT_FALSE(decode_trial_record(huge));
  for (size_t k = 16; k < bytes.size(); k += 97) {
    std::string flipped = bytes;
    flipped[k] ^= 0x5a;
    decode_trial_record(flipped);  // must not crash; deflate's checksum catches most
  }
}

TEST(TrialRecord, LongTrialsOfBigSwarmsAreThinnedToTheBound) {
  Experiment e = config::load_job("quick").value;
  e.sim.robots = 100;
  e.sim.arena = config::load_arena("bench").value;
  e.steps = 2100;  // 210,100 poses at one per step: just over the bound
  Rng rng(3);
  const auto genes = random_population(1, weight_count(e.network), rng);
  const TrialRecord t = record_trial(ExperimentModel(e), genes[0], 0, 0, 0);
  EXPECT_EQ(t.path_stride_steps, 2);
  size_t poses = 0;
  for (const auto& p : t.paths) poses += p.size();
  EXPECT_LE(poses, static_cast<size_t>(kMaxRecordedPoses + 2 * e.sim.robots));
  EXPECT_EQ(t.paths[7].back().x_m, t.final_poses[7].x_m);
}

}  // namespace
}  // namespace swarm::store

// Tests for the domain randomisation of engine/evo/src/evaluation.cc and the gains it sets in
// engine/sim/src/simulation.cc.
#include <gtest/gtest.h>

#include <algorithm>

#include "swarm/controller.h"
#include "swarm/evaluation.h"
#include "test_util.h"

namespace swarm {
namespace {

using testing::open_room;
using testing::quiet_spec;

TEST(Randomisation, EachTrialDrawsItsOwnValuesWithinTheRanges) {
  SimulationSpec sim;
  Randomisation r;
  EXPECT_EQ(randomised(sim, r, 5).ir.noise_scale, sim.ir.noise_scale);  // disabled
  r.enabled = true;
  double lo = 10, hi = 0;
  for (uint64_t seed = 1; seed <= 200; ++seed) {
    const SimulationSpec s = randomised(sim, r, seed);
    ASSERT_GE(s.ir.gain, r.ir_gain[0]);
    ASSERT_LE(s.ir.gain, r.ir_gain[1]);
    ASSERT_GE(s.motors.wheel_gain, r.wheel_gain[0]);
    ASSERT_LE(s.motors.wheel_gain, r.wheel_gain[1]);
    ASSERT_GE(s.rab.loss_probability, r.rab_loss[0]);
    ASSERT_LE(s.rab.loss_probability, r.rab_loss[1]);
    ASSERT_LE(s.motors.wheel_noise_fraction, r.wheel_noise[1]);
    EXPECT_EQ(randomised(sim, r, seed).ir.gain, s.ir.gain);  // from the seed alone
    lo = std::min(lo, s.ir.gain);
    hi = std::max(hi, s.ir.gain);
  }
  EXPECT_LT(lo, 0.82);  // the whole range is drawn
  EXPECT_GT(hi, 1.18);
  Randomisation bad = r;
  bad.rab_loss[1] = 1.5;
  bad.ir_gain[0] = 2.0;  // min above max
  const Problems p = validate(bad);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].path, "ir_gain");
  EXPECT_EQ(p[1].path, "rab_loss");
}

TEST(Randomisation, TheIrGainScalesEveryReadingAndTheWheelGainEveryCommand) {
  // a robot 1 cm from the wall on its right (its ps2 faces it), no noise
  SimulationSpec spec = quiet_spec(open_room(0.5), {{0.5 - 0.01 - 0.037, 0.0, kPi / 2}});
  auto base = Simulation::create(spec, constant_controllers({1.0, 1.0}));
  spec.ir.gain = 1.5;
  spec.motors.wheel_gain = 0.5;
  auto gained = Simulation::create(spec, constant_controllers({1.0, 1.0}));
  ASSERT_TRUE(base.ok() && gained.ok());
  base.value->step();
  gained.value->step();
  ASSERT_GT(*std::max_element(base.value->frames()[0].ir_raw.begin(),
                              base.value->frames()[0].ir_raw.end()),
            300.0);  // the wall is seen
  for (int s = 0; s < kNumIr; ++s)
    EXPECT_DOUBLE_EQ(gained.value->frames()[0].ir_raw[s],
                     std::min(kIrMaxValue, 1.5 * base.value->frames()[0].ir_raw[s]));
  EXPECT_DOUBLE_EQ(gained.value->commands()[0].left_rad_s, 0.5);
  EXPECT_DOUBLE_EQ(base.value->commands()[0].left_rad_s, 1.0);
}

}  // namespace
}  // namespace swarm

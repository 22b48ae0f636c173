// Tests for engine/evo/src/evolution.cc: generation 0 is random from the job seed, and an initial
// genome takes index 0 of it without changing the others.
#include "swarm/evolution.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace swarm {
namespace {

Experiment small_job() {
  Experiment e;
  e.sim.arena = testing::open_room(0.5);
  e.sim.rab.enabled = true;
  e.ga.population = 6;
  e.ga.elite = 2;
  e.seed = 17;
  return e;
}

TEST(Evolution, InitialGenomeIsGenomeZeroOfGenerationZero) {
  const Experiment plain = small_job();
  Experiment seeded = plain;
  seeded.initial_genes.assign(weight_count(seeded.network), 0.25);
  for (const Problem& p : validate(seeded)) ADD_FAILURE() << to_string(p);
  const Evolution a(plain), b(seeded);
  ASSERT_EQ(b.population().size(), 6u);
  EXPECT_EQ(b.population()[0], seeded.initial_genes);
  EXPECT_NE(a.population()[0], seeded.initial_genes);
  for (int i = 1; i < 6; ++i) EXPECT_EQ(a.population()[i], b.population()[i]) << i;
}

TEST(Evolution, AnInitialGenomeOfTheWrongLengthOrRangeIsAProblem) {
  Experiment e = small_job();
  e.initial_genes.assign(3, 0.5);
  auto p = validate(e);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].path, "initial_genes");
  e.initial_genes.assign(weight_count(e.network), 0.5);
  e.initial_genes[2] = 1.5;
  p = validate(e);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].path, "initial_genes");
}

}  // namespace
}  // namespace swarm

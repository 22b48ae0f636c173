// Tests for engine/sim/include/swarm/base.h: SWARM_ASSERT stays on in this build type and
// stops a caller's mistake at the engine's entry points and index accessors with a message
// naming the file, where the code below it would read out of bounds or divide by zero.
#include "swarm/base.h"

#include <gtest/gtest.h>

#include "swarm/archive.h"
#include "swarm/evaluation.h"
#include "swarm/mapping.h"
#include "swarm/neural_network.h"
#include "swarm/rng.h"
#include "test_util.h"

namespace swarm {
namespace {

TEST(Assert, IsOnInEveryBuildTypeAndNamesWhere) {
  try {
    SWARM_ASSERT(1 + 1 == 3, "arithmetic");
    FAIL() << "SWARM_ASSERT did not fire";
  } catch (const AssertionFailure& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("assert_test.cc"), std::string::npos) << what;
    EXPECT_NE(what.find("arithmetic (1 + 1 == 3)"), std::string::npos) << what;
  }
  EXPECT_NO_THROW(SWARM_ASSERT(true, "never"));
}

TEST(Assert, GridAndMapperIndicesOutsideTheMapStop) {
  const OccupancyGrid g = make_grid(testing::open_room(0.5), 0.05);
  EXPECT_EQ(g.index(g.width - 1, g.height - 1), static_cast<int>(g.size()) - 1);
  EXPECT_THROW(g.index(g.width, 0), AssertionFailure);
  EXPECT_THROW(g.index(0, -1), AssertionFailure);
  EXPECT_THROW(g.is_known(g.size()), AssertionFailure);
  EXPECT_THROW(g.is_occupied(g.size()), AssertionFailure);
  const SharedMapper m(testing::open_room(0.5), MappingParams{}, EpuckParams{}, IrParams{});
  EXPECT_EQ(m.log_odds_at(0, 0), 0);
  EXPECT_THROW(m.log_odds_at(-1, 0), AssertionFailure);
  EXPECT_THROW(m.log_odds_row(m.geometry().height), AssertionFailure);
  EXPECT_THROW(m.explored_free_cells(std::vector<uint8_t>(3, 0)), AssertionFailure);
}

TEST(Assert, EntryPointsRefuseWhatTheyCannotUse) {
  Rng rng(1);
  EXPECT_THROW(rng.below(0), AssertionFailure);  // (else a division by zero)
  EXPECT_LT(rng.below(1), 1u);
  NetworkShape shape;
  shape.inputs = 8;
  EXPECT_THROW(NeuralNetwork(shape, std::vector<double>(3, 0.0)), AssertionFailure);
  EXPECT_THROW(weights_from_genes(shape, std::vector<double>(3, 0.5)), AssertionFailure);
  ArchiveSpec s;
  s.descriptors = {Descriptor::kCoverage};
  s.bins = {4};
  Archive a(s);
  EXPECT_THROW(a.put(4, Elite{}), AssertionFailure);
  EXPECT_THROW(a.bins_of(-1), AssertionFailure);
  EXPECT_THROW(a.cell_of({0.5, 0.5}), AssertionFailure);
  Experiment e;
  e.sim.arena = testing::open_room(0.5);
  const ExperimentModel model(e);
  EXPECT_THROW(model.arena(1), AssertionFailure);
  EXPECT_THROW(run_trial(model, {}, 1, {}, 0, 2), AssertionFailure);
}

}  // namespace
}  // namespace swarm

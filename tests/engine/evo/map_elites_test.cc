// Tests for engine/evo/src/archive.cc and map_elites.cc: the grid, the archive that keeps the
// better genome per cell and never loses a filled one, the noise-aware rule, the emitters' draws
// and the state a resume starts from.
#include "swarm/archive.h"

#include <gtest/gtest.h>

#include "swarm/evolution.h"
#include "test_util.h"

namespace swarm {
namespace {

ArchiveSpec grid_2d(int a = 4, int b = 5) {
  ArchiveSpec s;
  s.descriptors = {Descriptor::kConnectedFraction, Descriptor::kCoverage};
  s.bins = {a, b};
  return s;
}

Elite elite(double quality, double d0, double d1, double gene = 0.5) {
  Elite e;
  e.quality = quality;
  e.descriptors = {d0, d1};
  e.genes = {gene, gene};
  e.trials = 2;
  return e;
}

TEST(Archive, CellsAreTheBinsOfTheDescriptorsClampedIntoTheirRanges) {
  const Archive a(grid_2d());
  EXPECT_EQ(a.cell_count(), 20);
  EXPECT_EQ(a.cell_of({0.0, 0.0}), 0);
  EXPECT_EQ(a.cell_of({0.3, 0.5}), 1 * 5 + 2);  // the first descriptor varies slowest
  EXPECT_EQ(a.cell_of({1.0, 1.0}), 19);         // the top edge is in the last bin
  EXPECT_EQ(a.cell_of({-3.0, 7.0}), 4);         // clamped
  EXPECT_EQ(a.cell_of({std::nan(""), 0.0}), 0);
  for (int c = 0; c < a.cell_count(); ++c) {
    const std::vector<int> b = a.bins_of(c);
    EXPECT_EQ(b[0] * 5 + b[1], c);
  }
  ArchiveSpec ranged = grid_2d();
  ranged.ranges = {{0.5, 1.0}, {0.0, 0.5}};
  EXPECT_EQ(Archive(ranged).cell_of({0.74, 0.49}), 1 * 5 + 4);
}

TEST(Archive, KeepsTheBetterGenomePerCellAndNeverLosesAFilledCell) {
  Archive a(grid_2d());
  EXPECT_TRUE(a.offer(elite(0.3, 0.1, 0.1, 0.1)));
  EXPECT_FALSE(a.offer(elite(0.2, 0.12, 0.15, 0.2)));  // the same cell, worse
  EXPECT_FALSE(a.offer(elite(0.3, 0.12, 0.15, 0.3)));  // a tie keeps the incumbent
  EXPECT_DOUBLE_EQ(a.at(0)->genes[0], 0.1);
  EXPECT_TRUE(a.offer(elite(0.5, 0.12, 0.15, 0.4)));
  EXPECT_DOUBLE_EQ(a.at(0)->genes[0], 0.4);
  // random offers: the filled cells only grow, and each keeps the best quality offered to it
  Rng rng(7);
  std::map<int, double> best;
  for (int k = 0; k < 500; ++k) {
    const Elite e = elite(rng.uniform01(), rng.uniform01(), rng.uniform01());
    const size_t before = a.cells().size();
    const int cell = a.cell_of(e.descriptors);
    a.offer(e);
    best[cell] = std::max(best.count(cell) ? best[cell] : 0.5 * (cell == 0), e.quality);
    ASSERT_GE(a.cells().size(), before);
  }
  for (const auto& [cell, q] : best) EXPECT_DOUBLE_EQ(a.at(cell)->quality, q) << cell;
  double qd = 0.0;
  for (const auto& [cell, e] : a.cells()) qd += e.quality;
  EXPECT_DOUBLE_EQ(a.qd_score(), qd);
  EXPECT_DOUBLE_EQ(a.filled_share(), a.cells().size() / 20.0);
}

TEST(Archive, BytesAndChangesRebuildTheSameArchive) {
  Archive a(grid_2d());
  for (int k = 0; k < 10; ++k) a.offer(elite(0.1 * k, 0.1 * k, 0.05 * k, 0.01 * k));
  std::string bytes;
  a.write(bytes);
  Archive b(grid_2d());
  size_t at = 0;
  ASSERT_TRUE(b.read(bytes, at));
  EXPECT_EQ(at, bytes.size());
  std::string again;
  b.write(again);
  EXPECT_EQ(again, bytes);
  // a damaged or shorter state, or one of another shape, is refused
  at = 0;
  EXPECT_FALSE(Archive(grid_2d()).read(bytes.substr(0, bytes.size() - 3), at));
  at = 0;
  EXPECT_FALSE(Archive(grid_2d(2, 2)).read(bytes, at));
  // the changes of a generation, applied in order
  Archive c(grid_2d());
  std::vector<ArchiveChange> changes;
  for (const auto& [cell, e] : a.cells()) changes.push_back({cell, true, e});
  changes.push_back({changes.front().cell, false, {}});
  c.apply(changes);
  EXPECT_EQ(c.cells().size(), a.cells().size() - 1);
  EXPECT_EQ(c.at(changes.front().cell), nullptr);
  // as bytes: the same changes back, and none of a cell another archive does not have
  std::vector<ArchiveChange> decoded;
  const std::string encoded = encode_changes(changes);
  ASSERT_TRUE(decode_changes(encoded, c.cell_count(), decoded));
  ASSERT_EQ(decoded.size(), changes.size());
  EXPECT_EQ(decoded.back().cell, changes.back().cell);
  EXPECT_FALSE(decoded.back().filled);
  int highest = 0;
  for (const ArchiveChange& ch : changes) highest = std::max(highest, ch.cell);
  EXPECT_FALSE(decode_changes(encoded, highest, decoded));
  EXPECT_FALSE(decode_changes(encoded.substr(1), c.cell_count(), decoded));
}

TEST(Archive, SpecsAreChecked) {
  ArchiveSpec s = grid_2d();
  EXPECT_TRUE(validate(s).empty());
  s.bins = {200, 200};
  EXPECT_FALSE(validate(s).empty());
  s = grid_2d();
  s.descriptors.push_back(Descriptor::kCoverage);
  s.bins.push_back(3);
  EXPECT_FALSE(validate(s).empty());  // twice
  s = grid_2d();
  s.ranges = {{0.0, 1.0}, {1.0, 1.0}};
  ASSERT_EQ(validate(s).size(), 1u);
  EXPECT_EQ(validate(s)[0].path, "ranges[1]");
  s = grid_2d();
  s.bins = {3};
  EXPECT_FALSE(validate(s).empty());
}

// A batch as MAP-Elites is told of it: quality, two descriptors, 2 trials.
std::vector<Objectives> told(const std::vector<Elite>& es) {
  std::vector<Objectives> out;
  for (const Elite& e : es) out.push_back({e.quality, e.descriptors[0], e.descriptors[1], 2.0});
  return out;
}

TEST(MapElites, AChallengedIncumbentIsEvaluatedAgainBeforeItIsJudged) {
  ArchiveSpec s = grid_2d();
  auto me = make_map_elites(s, 6, 11, 2);
  const Elite lucky = elite(0.9, 0.1, 0.1, 0.2);
  me->next({lucky.genes}, told({lucky}), 0);
  ASSERT_NE(me->archive()->at(0), nullptr);
  // a challenger in the same cell beats the lucky incumbent's first figure: it waits, and the
  // incumbent is the first slot of the next batch
  const Elite challenger = elite(0.95, 0.12, 0.1, 0.7);
  const std::vector<Genome> batch = me->next({challenger.genes}, told({challenger}), 1);
  ASSERT_EQ(batch.size(), 6u);
  EXPECT_EQ(batch[0], lucky.genes);
  EXPECT_DOUBLE_EQ(me->archive()->at(0)->genes[0], 0.2);
  // re-evaluated on fresh seeds, the incumbent was lucky: its mean (0.9 + 0.3) / 2 = 0.6 loses
  std::vector<Elite> results(6, elite(0.0, 0.9, 0.9, 0.0));
  results[0] = elite(0.3, 0.1, 0.1);
  std::vector<Objectives> objs = told(results);
  for (size_t k = 1; k < objs.size(); ++k) objs[k] = {};  // (the rest failed: not offered)
  me->next(batch, objs, 2);
  const Elite* now = me->archive()->at(0);
  ASSERT_NE(now, nullptr);
  EXPECT_DOUBLE_EQ(now->genes[0], 0.7);  // the challenger took the cell
  const std::vector<int> changed = me->changed_cells();
  EXPECT_EQ(changed, std::vector<int>{0});
  // without the rule, the challenger takes the cell at once
  s.reevaluate = false;
  auto plain = make_map_elites(s, 6, 11, 2);
  plain->next({lucky.genes}, told({lucky}), 0);
  plain->next({challenger.genes}, told({challenger}), 1);
  EXPECT_DOUBLE_EQ(plain->archive()->at(0)->genes[0], 0.7);
}

TEST(MapElites, AReevaluatedIncumbentKeepsItsCellWhenItHoldsAndMovesWithItsMeans) {
  auto me = make_map_elites(grid_2d(), 4, 3, 2);
  const Elite a = elite(0.5, 0.1, 0.1, 0.2);
  me->next({a.genes}, told({a}), 0);
  const Elite b = elite(0.6, 0.1, 0.1, 0.8);
  std::vector<Genome> batch = me->next({b.genes}, told({b}), 1);
  ASSERT_EQ(batch[0], a.genes);
  // the incumbent holds (0.5 and 0.9: mean 0.7 > 0.6), and its descriptors' mean stays
  std::vector<Objectives> objs(batch.size());
  objs[0] = told({elite(0.9, 0.1, 0.12)})[0];
  me->next(batch, objs, 2);
  const Elite* held = me->archive()->at(0);
  ASSERT_NE(held, nullptr);
  EXPECT_DOUBLE_EQ(held->genes[0], 0.2);
  EXPECT_DOUBLE_EQ(held->quality, 0.7);
  EXPECT_EQ(held->evaluations, 2);
  EXPECT_EQ(held->trials, 4);
  EXPECT_DOUBLE_EQ(held->descriptors[1], 0.11);
  // challenged again; its second look puts its mean connected fraction at (0.1*2 + 0.99)/3 =
  // 0.397: bin 1, so it moves there and the challenger takes its old cell
  const Elite c = elite(0.8, 0.1, 0.1, 0.6);
  batch = me->next({c.genes}, told({c}), 3);
  ASSERT_EQ(batch[0], a.genes);
  objs.assign(batch.size(), {});
  objs[0] = told({elite(0.7, 0.99, 0.1)})[0];
  me->next(batch, objs, 4);
  EXPECT_DOUBLE_EQ(me->archive()->at(0)->genes[0], 0.6);
  const Elite* moved = me->archive()->at(1 * 5 + 0);
  ASSERT_NE(moved, nullptr);
  EXPECT_DOUBLE_EQ(moved->genes[0], 0.2);
  EXPECT_EQ(moved->evaluations, 3);
}

TEST(MapElites, TheEmittersDrawsComeFromTheGenerationAndTheStateResumesThem) {
  for (Emitter emitter : {Emitter::kGaussian, Emitter::kIsoLine}) {
    ArchiveSpec s = grid_2d();
    s.emitter = emitter;
    s.sigma = 0.05;
    auto a = make_map_elites(s, 8, 21, 3);
    std::vector<Elite> first;
    for (int k = 0; k < 8; ++k) first.push_back(elite(0.1 * k, 0.12 * k, 0.1 * k, 0.1 * k));
    std::vector<Genome> genes;
    for (Elite& e : first) {
      e.genes = {0.1, 0.2, 0.01 * genes.size()};
      genes.push_back(e.genes);
    }
    const std::vector<Genome> x = a->next(genes, told(first), 5);
    // a copy made from the state breeds the same batch from the same evaluation
    auto b = make_map_elites(s, 8, 21, 3);
    b->restore(a->state());
    EXPECT_EQ(b->state(), a->state());
    const std::vector<Genome> y = a->next(x, told(first), 6);
    const std::vector<Genome> z = b->next(x, told(first), 6);
    EXPECT_EQ(y, z) << emitter_name(emitter);
    for (const Genome& g : y)
      for (double v : g) ASSERT_TRUE(v >= 0.0 && v <= 1.0);
    // another generation draws other children
    auto c = make_map_elites(s, 8, 21, 3);
    c->restore(b->state());
    EXPECT_NE(c->next(x, told(first), 8), a->next(x, told(first), 7));
    // a state cut short is refused, not read as an archive
    auto d = make_map_elites(s, 8, 21, 3);
    const std::string state = a->state();
    EXPECT_THROW(d->restore(state.substr(0, state.size() - 1)), std::runtime_error);
  }
}

Experiment small_map_elites() {
  Experiment e;
  e.sim.arena = testing::open_room(0.6);
  e.sim.robots = 3;
  e.sim.rab.enabled = true;
  e.sim.rab.range_m = 0.6;
  e.generations = 4;
  e.ga.population = 8;
  e.trials = 2;
  e.steps = 150;
  e.fitness.kind = FitnessKind::kExploration;
  e.optimizer.algorithm = Algorithm::kMapElites;
  auto spec = std::make_shared<ArchiveSpec>(grid_2d(5, 5));
  spec->descriptors = {Descriptor::kDispersion, Descriptor::kCoverage};
  e.archive = spec;
  return e;
}

TEST(MapElites, AnEvolutionFillsTheArchiveAndResumesFromItsStateBitForBit) {
  const Experiment e = small_map_elites();
  ASSERT_TRUE(validate(e).empty()) << to_string(validate(e).front());
  SerialEvaluator serial;
  Evolution whole(e);
  Archive rebuilt(*e.archive);
  std::string state_after_1;
  std::vector<Genome> population_after_1;
  for (int g = 0; g < e.generations; ++g) {
    const GenerationStats s = whole.step(serial);
    ASSERT_TRUE(s.archive);
    rebuilt.apply(s.archive->changes);
    EXPECT_EQ(s.archive->filled, static_cast<int>(rebuilt.cells().size()));
    EXPECT_DOUBLE_EQ(s.archive->qd_score, rebuilt.qd_score());
    if (g == 1) {
      state_after_1 = whole.optimizer_state();
      population_after_1 = whole.population();
    }
  }
  EXPECT_GT(rebuilt.cells().size(), 2u);
  // the dispersion was measured (robots start apart)
  EXPECT_GT(rebuilt.cells().begin()->second.descriptors[0], 0.0);
  // resumed after generation 1 from the checkpoint's state: the same archive at the end
  Evolution resumed(e, 2, population_after_1, state_after_1);
  while (!resumed.done()) resumed.step(serial);
  EXPECT_EQ(resumed.optimizer_state(), whole.optimizer_state());
  // and the job refuses an archive without map_elites, and map_elites without one
  Experiment bad = e;
  bad.archive = nullptr;
  EXPECT_FALSE(validate(bad).empty());
  bad = e;
  bad.optimizer.algorithm = Algorithm::kGa;
  EXPECT_FALSE(validate(bad).empty());
}

TEST(MapElites, ResampleEvaluatesTheLeastEvaluatedElitesAgainEachBatch) {
  ArchiveSpec s = grid_2d();
  s.resample = 2;
  auto me = make_map_elites(s, 5, 7, 2);
  // three elites in three cells, then no new ones (every other slot fails)
  const std::vector<Elite> first = {elite(0.3, 0.1, 0.1, 0.1), elite(0.5, 0.6, 0.1, 0.2),
                                    elite(0.4, 0.9, 0.9, 0.3)};
  std::vector<Genome> batch =
      me->next({first[0].genes, first[1].genes, first[2].genes}, told(first), 0);
  // the least evaluated (all once), the better first: 0.5, then 0.4
  ASSERT_EQ(batch.size(), 5u);
  EXPECT_EQ(batch[0], first[1].genes);
  EXPECT_EQ(batch[1], first[2].genes);
  std::vector<Objectives> objs(batch.size());
  objs[0] = told({elite(0.1, 0.6, 0.1)})[0];
  objs[1] = told({elite(0.1, 0.9, 0.9)})[0];
  batch = me->next(batch, objs, 1);
  // each of those now has two evaluations and its mean; the one left at one goes first
  const Elite* b = me->archive()->at(me->archive()->cell_of({0.6, 0.1}));
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->evaluations, 2);
  EXPECT_DOUBLE_EQ(b->quality, 0.3);
  EXPECT_EQ(batch[0], first[0].genes);
  EXPECT_EQ(batch[1], first[1].genes);  // (then the better of those evaluated twice: 0.3, 0.25)
  // never more than the batch, and never the same elite twice in one
  s.resample = 9;
  auto all = make_map_elites(s, 2, 7, 2);
  batch = all->next({first[0].genes, first[1].genes, first[2].genes}, told(first), 0);
  ASSERT_EQ(batch.size(), 2u);
  EXPECT_NE(batch[0], batch[1]);
  // a job may give at most half its population
  Experiment e = small_map_elites();  // (a population of 8)
  s.resample = 5;
  e.archive = std::make_shared<ArchiveSpec>(s);
  bool named = false;
  for (const Problem& p : validate(e)) named |= p.path == "archive.resample";
  EXPECT_TRUE(named);
  s.resample = 4;
  e.archive = std::make_shared<ArchiveSpec>(s);
  for (const Problem& p : validate(e)) EXPECT_NE(p.path, "archive.resample");
  s.resample = -1;
  ASSERT_EQ(validate(s).size(), 1u);
  EXPECT_EQ(validate(s)[0].path, "resample");
}

}  // namespace
}  // namespace swarm

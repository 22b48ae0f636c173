// Tests for engine/sim/src/mapper.cc and occupancy_grid.cc: mapping known scenes.
#include "swarm/mapping.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "swarm/controller.h"
#include "swarm/rng.h"
#include "test_util.h"

namespace swarm {
namespace {

using testing::open_room;
using testing::quiet_spec;

TEST(GridTraversal, VisitsExactlyTheCellsTheSegmentCrossesInOrder) {
  OccupancyGrid g = make_grid(open_room(0.5), 0.01);
  Rng rng(3);
  for (int t = 0; t < 2000; ++t) {
    const Vec2 a{rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4)};
    const double ang = rng.uniform(-kPi, kPi), len = rng.uniform(0.0, 0.1);
    const Vec2 b = a + Vec2{std::cos(ang), std::sin(ang)} * len;
    std::vector<std::pair<int, int>> cells;
    for_each_cell_on_segment(g, a, b, [&](int i, int j) { cells.push_back({i, j}); });
    ASSERT_FALSE(cells.empty());
    EXPECT_EQ(cells.front(), std::make_pair(g.cell_x(a.x), g.cell_y(a.y)));
    EXPECT_EQ(cells.back(), std::make_pair(g.cell_x(b.x), g.cell_y(b.y)));
    for (size_t k = 1; k < cells.size(); ++k)  // 4-connected steps
      EXPECT_EQ(std::abs(cells[k].first - cells[k - 1].first) +
                    std::abs(cells[k].second - cells[k - 1].second),
                1);
    // every cell whose square the segment crosses (sampled finely) is in the list
    std::set<std::pair<int, int>> got(cells.begin(), cells.end());
    for (int s = 0; s <= 1000; ++s) {
      const Vec2 p = a + (b - a) * (s / 1000.0);
      const auto c = std::make_pair(g.cell_x(p.x), g.cell_y(p.y));
      EXPECT_TRUE(got.count(c)) << "segment " << t;
    }
  }
}

TEST(GridTraversal, TheFastWalkMatchesTheExactOneOnRandomRays) {
  // the mapper's branch-free walk against the exact traversal: same cells in the same order on
  // all but near-tie rays, and there only the order of two cells the segment passes between
  // within rounding may differ; never a cell off the segment
  OccupancyGrid g = make_grid(open_room(0.5), 0.01);
  Rng rng(11);
  int differing = 0;
  const int rays = 20000;
  for (int t = 0; t < rays; ++t) {
    // both ends well inside the grid, as the mapper ensures before it takes the fast walk
    const Vec2 a{rng.uniform(-0.35, 0.35), rng.uniform(-0.35, 0.35)};
    const double ang = rng.uniform(-kPi, kPi), len = rng.uniform(0.0, 0.1);
    Vec2 b = a + Vec2{std::cos(ang), std::sin(ang)} * len;
    if (t % 50 == 0) b = Vec2{a.x, b.y};  // axis-parallel rays too
    if (t % 50 == 1) b = Vec2{b.x, a.y};
    std::vector<std::pair<int, int>> exact;
    for_each_cell_on_segment(g, a, b, [&](int i, int j) { exact.push_back({i, j}); });
    const double ax = (a.x - g.origin_x_m) / g.resolution_m,
                 ay = (a.y - g.origin_y_m) / g.resolution_m;
    const double bx = (b.x - g.origin_x_m) / g.resolution_m,
                 by = (b.y - g.origin_y_m) / g.resolution_m;
    const int i0 = static_cast<int>(ax), j0 = static_cast<int>(ay);
    std::vector<std::pair<int, int>> fast;
    auto cell_at = [&](int64_t off) {
      const int64_t k = static_cast<int64_t>(j0) * g.width + i0 + off;
      return std::make_pair(static_cast<int>(k % g.width), static_cast<int>(k / g.width));
    };
    const int64_t last =
        fast_cell_walk(ax, ay, bx, by, g.width, [&](int64_t off) { fast.push_back(cell_at(off)); });
    fast.push_back(cell_at(last));
    ASSERT_EQ(fast.size(), exact.size()) << "ray " << t;
    EXPECT_EQ(fast.front(), exact.front());
    EXPECT_EQ(fast.back(), exact.back()) << "ray " << t;
    if (fast == exact) continue;
    ++differing;
    // every cell of the fast walk lies within rounding of the segment
    for (const auto& c : fast) {
      const double cx = c.first + 0.5, cy = c.second + 0.5;  // cell centre, cell units
      const double dx = bx - ax, dy = by - ay, l = std::hypot(dx, dy);
      const double dist = std::abs((cx - ax) * dy - (cy - ay) * dx) / l;
      EXPECT_LE(dist, std::sqrt(0.5) + 1e-6) << "ray " << t;
    }
  }
  EXPECT_LE(differing, rays / 1000) << "near-ties should be rare";
}

SharedMapper map_one_step(const SimulationSpec& spec) {
  auto sim = Simulation::create(spec, constant_controllers({0.0, 0.0}));
  EXPECT_TRUE(sim.ok());
  SharedMapper mapper(spec.arena, MappingParams{}, spec.epuck, spec.ir);
  sim.value->add_observer(&mapper);
  sim.value->step();
  return mapper;
}

TEST(Mapper, MarksTheWallAheadOccupiedAndTheWayFree) {
  // robot facing the right wall (x = 1) from 4 cm (ps0/ps7 rays reach it)
  const double x = 1.0 - 0.037 - 0.01;
  const auto spec = quiet_spec(open_room(), {{x, 0.0, 0.0}});
  SharedMapper m = map_one_step(spec);
  const OccupancyGrid& g = m.grid();
  const auto& mounts = epuck_ir_mounts();
  // ps7's ray: from its mount to the wall
  const Vec2 o{x + mounts[7].position_m.x, mounts[7].position_m.y};
  const Vec2 d = mounts[7].direction;
  const double t = (1.0 - o.x) / d.x;
  const Vec2 hit = o + d * t;
  // the hit lies on the cell boundary x = 1.0: one of the two cells there holds the mark
  const Vec2 before = hit - d * 1e-6, after = hit + d * 1e-6;
  EXPECT_TRUE(g.is_occupied(g.index(g.cell_x(before.x), g.cell_y(before.y))) ||
              g.is_occupied(g.index(g.cell_x(after.x), g.cell_y(after.y))));
  // the middle of the ray is free
  const Vec2 mid = o + d * (0.5 * t);
  const size_t km = g.index(g.cell_x(mid.x), g.cell_y(mid.y));
  EXPECT_TRUE(g.is_free(km));
  // a rear sensor's ray (no return) clears its whole length
  const Vec2 o3{x + mounts[3].position_m.x, mounts[3].position_m.y};
  const Vec2 end3 = o3 + mounts[3].direction * 0.069;
  EXPECT_TRUE(g.is_free(g.index(g.cell_x(end3.x), g.cell_y(end3.y))));
  // the footprint is visited
  EXPECT_TRUE(g.visited[g.index(g.cell_x(x), g.cell_y(0.0))]);
  // nothing was marked occupied away from the wall
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i)
      if (g.is_occupied(g.index(i, j))) {
        EXPECT_GT(g.cell_center(i, j).x, 0.97);
      }
  // the working grid read cell by cell and row by row is the map copied out
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i) {
      ASSERT_EQ(m.log_odds_at(i, j), g.log_odds[g.index(i, j)]) << i << "," << j;
      ASSERT_EQ(m.log_odds_row(j)[i], g.log_odds[g.index(i, j)]) << i << "," << j;
    }
}

TEST(Mapper, TeamMatesAreNotWrittenAsObstacles) {
  // two robots facing each other 9 cm apart (centre to centre): their front sensors see each
  // other; the map must stay free of obstacles
  const auto spec = quiet_spec(open_room(), {{0.0, 0.0, 0.0}, {0.09, 0.0, kPi}});
  auto sim = Simulation::create(spec, constant_controllers({0.0, 0.0}));
  ASSERT_TRUE(sim.ok());
  SharedMapper m(spec.arena, MappingParams{}, spec.epuck, spec.ir);
  sim.value->add_observer(&m);
  sim.value->run(5);
  // they did see each other
  EXPECT_GT(sim.value->frames()[0].ir_raw[0], 150.0);
  int occupied = 0;
  for (size_t k = 0; k < m.grid().size(); ++k) occupied += m.grid().is_occupied(k);
  EXPECT_EQ(occupied, 0);
}

TEST(Mapper, RepeatedEvidenceRaisesConfidenceUpToTheClamp) {
  const double x = 1.0 - 0.037 - 0.01;
  const auto spec = quiet_spec(open_room(), {{x, 0.0, 0.0}});
  auto sim = Simulation::create(spec, constant_controllers({0.0, 0.0}));
  ASSERT_TRUE(sim.ok());
  MappingParams p;
  SharedMapper m(spec.arena, p, spec.epuck, spec.ir);
  sim.value->add_observer(&m);
  int top = 0;
  for (int k = 0; k < 20; ++k) {
    sim.value->step();
    int now = 0;
    for (int l : m.grid().log_odds) now = std::max(now, l);
    EXPECT_GE(now, top);
    top = now;
  }
  EXPECT_EQ(top, static_cast<int>(p.max_log_odds * kLogOddsScale));
}

TEST(Mapper, FootprintsAreExactlyTheCellsUnderTheBody) {
  const ArenaSpec a = open_room(0.5);
  SharedMapper m(a, MappingParams{}, EpuckParams{}, IrParams{});
  Rng rng(12);
  std::vector<Pose2> poses;
  for (int k = 0; k < 50; ++k) poses.push_back({rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), 0});
  m.mark_footprints(poses);
  const OccupancyGrid& g = m.grid();
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i) {
      bool under = false;
      for (const Pose2& q : poses)
        under = under || length(g.cell_center(i, j) - q.position()) <= 0.037;
      EXPECT_EQ(g.visited[g.index(i, j)] != 0, under) << i << "," << j;
    }
}

TEST(OccupancyGrid, ExportsFollowTheirConventions) {
  OccupancyGrid g = make_grid(open_room(0.05), 0.01);
  ASSERT_EQ(g.width, 14);  // 0.1 m of floor and two 0.02 m walls at 1 cm
  g.log_odds[0] = 2000;    // occupied (log-odds 2)
  g.log_odds[1] = -2000;   // free
  g.visited[2] = 1;        // visited
  const auto ros = ros_map(g);
  const auto ter = ternary_map(g);
  const auto prob = probability_map(g);
  EXPECT_EQ(ros[0], static_cast<int8_t>(std::lround(100.0 * (1.0 - 1.0 / (1.0 + std::exp(2.0))))));
  EXPECT_EQ(ros[1], 12);
  EXPECT_EQ(ros[2], 0);
  EXPECT_EQ(ros[3], -1);
  EXPECT_EQ(ter[0], 1);
  EXPECT_EQ(ter[1], 2);
  EXPECT_EQ(ter[2], 2);
  EXPECT_EQ(ter[3], 0);
  EXPECT_FLOAT_EQ(prob[3], 0.5f);
}

TEST(OccupancyGrid, CoversTheArenaAndItsWalls) {
  ArenaSpec a = open_room(0.6);
  a.y_min_m = 0.0;
  a.y_max_m = 2.0;
  const OccupancyGrid g = make_grid(a, 0.01);
  EXPECT_EQ(g.width, 124);
  EXPECT_EQ(g.height, 204);
  EXPECT_DOUBLE_EQ(g.origin_x_m, -0.62);
  const auto truth = ground_truth_occupancy(g, a);
  EXPECT_EQ(truth[g.index(0, 100)], 1);   // in the left wall
  EXPECT_EQ(truth[g.index(60, 100)], 0);  // the middle of the floor
}

// The mapper's rules applied without any of its shortcuts (no saturated tile skipped, every
// footprint row solved, every team-mate tested, a robot that did not move marked again), with
// the same arithmetic: the shortcuts claim to change nothing, so the maps must agree bit for bit.
class ReferenceMapper final : public StepObserver {
 public:
  ReferenceMapper(const ArenaSpec& arena, const MappingParams& p, const EpuckParams& epuck,
                  const IrParams& ir)
      : p_(p),
        radius_(epuck.body_radius_m),
        range_(ir.range_m),
        g_(make_grid(arena, p.resolution_m)) {
    auto units = [](float v) { return static_cast<int>(std::lround(v * kLogOddsScale)); };
    hit_ = std::max(1, units(p.hit_log_odds));
    free_ = std::min(-1, units(p.free_log_odds));
    min_ = units(p.min_log_odds);
    max_ = units(p.max_log_odds);
    const IrResponse far = ir_response(range_);
    no_return_ = far.value * (1.0 + 3.0 * far.relative_noise_sd * ir.noise_scale);
    pw_ = g_.width + 2 * kPad;
    ph_ = g_.height + 2 * kPad;
    cells_.assign(static_cast<size_t>(pw_) * ph_, 0);
  }

  void on_step(const Simulation& sim) override {
    const auto& poses = sim.sensed_poses();
    const auto& mounts = epuck_ir_mounts();
    const int n = static_cast<int>(poses.size());
    const double mate_r = radius_ + p_.teammate_margin_m;
    for (int r = 0; r < n; ++r) {
      const double c = sim.sensed_headings()[r].x, s = sim.sensed_headings()[r].y;
      for (int k = 0; k < kNumIr; ++k) {
        const Vec2 o = poses[r].position() + rotate(mounts[k].position_m, c, s);
        const Vec2 d = rotate(mounts[k].direction, c, s);
        const double raw = sim.frames()[r].ir_raw[k];
        if (raw <= no_return_) {
          trace(o, o + d * range_, false);
          continue;
        }
        const double dist = std::min(ir_distance_from_raw(raw), range_);
        const Vec2 p = o + d * dist;
        bool mate = false;
        for (int m = 0; m < n; ++m)
          mate = mate || (m != r && length(p - poses[m].position()) <= mate_r);
        if (!mate)
          trace(o, p, true);
        else if (dist > g_.resolution_m)
          trace(o, o + d * (dist - g_.resolution_m), false);
      }
    }
    const double inv = 1.0 / g_.resolution_m, rc = radius_ * inv, r2 = rc * rc;
    for (const Pose2& q : sim.poses()) {
      const double cx = (q.x_m - g_.origin_x_m) * inv - 0.5;
      const double cy = (q.y_m - g_.origin_y_m) * inv - 0.5;
      for (int j = std::max(0, static_cast<int>(std::ceil(cy - rc)));
           j <= std::min(g_.height - 1, static_cast<int>(std::floor(cy + rc))); ++j) {
        const double half2 = r2 - (j - cy) * (j - cy);
        if (half2 < 0.0) continue;
        const double half = std::sqrt(half2);
        for (int i = std::max(0, static_cast<int>(std::ceil(cx - half)));
             i <= std::min(g_.width - 1, static_cast<int>(std::floor(cx + half))); ++i) {
          if (g_.visited[g_.index(i, j)]) continue;
          g_.visited[g_.index(i, j)] = 1;
          add(at(i + kPad, j + kPad), free_);
        }
      }
    }
  }

  OccupancyGrid grid() const {
    OccupancyGrid g = g_;
    for (int j = 0; j < g.height; ++j)
      for (int i = 0; i < g.width; ++i)
        g.log_odds[g.index(i, j)] = cells_[static_cast<size_t>(j + kPad) * pw_ + i + kPad];
    return g;
  }
  int saturated_cells() const {
    int n = 0;
    for (int16_t v : cells_) n += v == min_;
    return n;
  }

 private:
  static constexpr int kPad = 8;  // the mapper's working margin (the same rays walk fast)
  int16_t& at(int i, int j) { return cells_[static_cast<size_t>(j) * pw_ + i]; }
  void add(int16_t& cell, int delta) const {
    int l = std::min(std::max(cell + delta, min_), max_);
    if (l == 0) l = delta > 0 ? 1 : -1;
    cell = static_cast<int16_t>(l);
  }
  void trace(Vec2 from, Vec2 to, bool hit) {
    const double inv = 1.0 / g_.resolution_m;
    const double fx = (from.x - g_.origin_x_m) * inv + kPad;
    const double fy = (from.y - g_.origin_y_m) * inv + kPad;
    const double tx = (to.x - g_.origin_x_m) * inv + kPad;
    const double ty = (to.y - g_.origin_y_m) * inv + kPad;
    const double hx = pw_ - 1.0, hy = ph_ - 1.0;
    if (fx >= 1.0 && fy >= 1.0 && tx >= 1.0 && ty >= 1.0 && fx < hx && tx < hx && fy < hy &&
        ty < hy) {
      int16_t* first = &at(static_cast<int>(fx), static_cast<int>(fy));
      const int64_t last =
          fast_cell_walk(fx, fy, tx, ty, pw_, [&](int64_t k) { add(first[k], free_); });
      add(first[last], hit ? hit_ : free_);
      return;
    }
    const int hi = g_.cell_x(to.x), hj = g_.cell_y(to.y);
    for_each_cell_on_segment(g_, from, to, [&](int i, int j) {
      add(at(i + kPad, j + kPad), hit && i == hi && j == hj ? hit_ : free_);
    });
  }

  MappingParams p_;
  double radius_, range_, no_return_ = 0.0;
  int hit_ = 0, free_ = 0, min_ = 0, max_ = 0, pw_ = 0, ph_ = 0;
  OccupancyGrid g_;
  std::vector<int16_t> cells_;
};

TEST(Mapper, ItsShortcutsChangeNoCellAgainstTheRulesAppliedInFull) {
  // Braitenberg swarms long enough to saturate most of the floor (the tile shortcut), small and
  // big (the team-mate grid from 24 robots on), and at resolutions where rays hitting the walls
  // leave the working margin (the general walk)
  struct Case {
    int robots;
    double resolution_m;
    int steps;
  };
  for (const Case& c :
       {Case{4, 0.01, 4000}, Case{30, 0.01, 1500}, Case{12, 0.004, 1500}, Case{8, 0.02, 2000}}) {
    SCOPED_TRACE(::testing::Message() << c.robots << " robots at " << c.resolution_m << " m");
    SimulationSpec spec;
    spec.arena = open_room(0.5);
    spec.arena.obstacles = {{"a", {-0.2, 0.15}, {0.15, 0.15}, 0.3},
                            {"b", {0.25, -0.2}, {0.1, 0.3}, 0.0}};
    spec.robots = c.robots;
    spec.seed = 7;
    auto sim = Simulation::create(spec, braitenberg_controllers(spec.epuck));
    ASSERT_TRUE(sim.ok());
    MappingParams p;
    p.resolution_m = c.resolution_m;
    SharedMapper fast(spec.arena, p, spec.epuck, spec.ir);
    ReferenceMapper full(spec.arena, p, spec.epuck, spec.ir);
    sim.value->add_observer(&fast);
    sim.value->add_observer(&full);
    sim.value->run(c.steps);
    const OccupancyGrid a = fast.grid(), b = full.grid();
    ASSERT_EQ(a.size(), b.size());
    int differing = 0;
    for (size_t k = 0; k < a.size(); ++k)
      differing += a.log_odds[k] != b.log_odds[k] || a.visited[k] != b.visited[k];
    EXPECT_EQ(differing, 0);
    // the shortcuts were taken: most of the floor is at the free clamp
    EXPECT_GT(full.saturated_cells(), static_cast<int>(0.3 * a.size()));
  }
}

// explored_free_cells() counts again only the blocks written since its last call: at every step
// of noisy runs (false returns flip explored floor to occupied and back), at two resolutions and
// with calls 1 and 10 steps apart, it equals a count of the whole map.
TEST(Mapper, TheExploredCountKeptPerBlockIsACountOfTheWholeMap) {
  for (double res : {0.005, 0.01, 0.02})
    for (int every : {1, 10})
      for (bool spin : {false, true}) {
        SCOPED_TRACE(std::to_string(res) + " every " + std::to_string(every) +
                     (spin ? " spin" : ""));
        SimulationSpec spec;
        spec.arena = open_room(0.45);
        spec.arena.obstacles = {{"a", {-0.2, 0.15}, {0.15, 0.15}, 0.3}};
        spec.robots = 4;
        spec.seed = 5;
        spec.ir.noise_scale = 3.0;  // more false returns on open floor
        // spinning in place by walls and the box, robots change the map only through their rays
        if (spin)
          spec.start_poses = {{-0.38, 0, 0}, {0.38, 0.1, 0}, {-0.2, -0.01, 0}, {0.1, 0.38, 0}};
        ControllerFactory drive = braitenberg_controllers(spec.epuck);
        if (spin)
          drive = [](int, uint64_t) {
            return std::make_unique<ConstantController>(WheelCommand{-2, 2});
          };
        auto sim = Simulation::create(spec, drive);
        ASSERT_TRUE(sim.ok());
        MappingParams p;
        p.resolution_m = res;
        // spinning, a low free clamp: one return lifts a saturated free cell to occupied
        if (spin) p.min_log_odds = -0.5f;
        SharedMapper mapper(spec.arena, p, spec.epuck, spec.ir);
        sim.value->add_observer(&mapper);
        const std::vector<uint8_t> truth = ground_truth_occupancy(mapper.grid(), spec.arena);
        int64_t last = 0;
        for (int step = 0; step <= 800; ++step) {
          if (step > 0) sim.value->step();
          if (step % every != 0) continue;
          const OccupancyGrid& g = mapper.grid();
          int64_t want = 0;
          for (size_t k = 0; k < truth.size(); ++k)
            want += truth[k] == 0 && (g.log_odds[k] < 0 || (g.log_odds[k] == 0 && g.visited[k]));
          last = mapper.explored_free_cells(truth);
          ASSERT_EQ(last, want) << "step " << step;
        }
        // the run explored: over 0.1 m2 driving, over 0.02 m2 spinning
        EXPECT_GT(last, (spin ? 200 : 1000) * 0.0001 / (res * res));
      }
}

TEST(Mapper, TheCoarseViewCountsTheUnknownCellsOfEveryBlock) {
  // the blocks' counts, kept up as cells change, against a count of the finished map's cells
  // (a cell outside the map counts as known), at every step of a run and at two resolutions
  for (double res : {0.01, 0.02}) {
    SCOPED_TRACE(res);
    SimulationSpec spec;
    spec.arena = open_room(0.45);
    spec.arena.obstacles = {{"a", {-0.2, 0.15}, {0.15, 0.15}, 0.3}};
    spec.robots = 4;
    spec.seed = 3;
    auto sim = Simulation::create(spec, braitenberg_controllers(spec.epuck));
    ASSERT_TRUE(sim.ok());
    MappingParams p;
    p.resolution_m = res;
    SharedMapper mapper(spec.arena, p, spec.epuck, spec.ir);
    sim.value->add_observer(&mapper);
    const int n = SharedMapper::kBlockCells;
    auto brute = [&](int bx, int by) {
      const OccupancyGrid& g = mapper.grid();
      const Vec2 o = mapper.block_origin_m();
      int unknown = 0;
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          const Vec2 c = o + Vec2{(bx * n + x + 0.5) * res, (by * n + y + 0.5) * res};
          const int i = g.cell_x(c.x), j = g.cell_y(c.y);
          unknown += g.contains(i, j) && !g.is_known(g.index(i, j));
        }
      return unknown / double(n * n);
    };
    double first = 0.0, last = 0.0;
    for (int step = 0; step <= 600; ++step) {
      if (step > 0) sim.value->step();
      if (step % 100 != 0) continue;
      double total = 0.0;
      for (int by = 0; by < mapper.blocks_y(); ++by)
        for (int bx = 0; bx < mapper.blocks_x(); ++bx) {
          const Vec2 centre =
              mapper.block_origin_m() + Vec2{(bx + 0.5) * n * res, (by + 0.5) * n * res};
          const double want = brute(bx, by);
          ASSERT_DOUBLE_EQ(mapper.unknown_share_at(centre), want)
              << "block " << bx << ", " << by << " at step " << step;
          total += want;
        }
      (step == 0 ? first : last) = total;
    }
    EXPECT_LT(last, 0.8 * first);                         // the run explored: the counts moved
    EXPECT_EQ(mapper.unknown_share_at({5.0, 5.0}), 0.0);  // outside the grid
  }
}

// ros_map() from its table gives, for every log-odds value (visited or not), the percent of
// probability_map() rounded, and -1 where nothing is known.
TEST(OccupancyGrid, RosMapIsTheProbabilityMapInPercentForEveryLogOdds) {
  OccupancyGrid g;
  g.width = 65536;
  g.height = 2;
  g.log_odds.resize(g.size());
  g.visited.resize(g.size());
  for (int row = 0; row < 2; ++row)
    for (int l = -32768; l <= 32767; ++l) {
      const size_t k = static_cast<size_t>(row) * 65536 + static_cast<size_t>(l + 32768);
      g.log_odds[k] = static_cast<int16_t>(l);
      g.visited[k] = static_cast<uint8_t>(row);
    }
  const std::vector<float> p = probability_map(g);
  const std::vector<int8_t> r = ros_map(g);
  ASSERT_EQ(r.size(), g.size());
  int64_t differ = 0;
  for (size_t k = 0; k < g.size(); ++k) {
    const int8_t want = g.is_known(k) ? static_cast<int8_t>(std::lround(100.0 * p[k])) : int8_t{-1};
    differ += r[k] != want;
  }
  EXPECT_EQ(differ, 0);
  EXPECT_EQ(r[32768], -1);         // log-odds 0, not visited: unknown
  EXPECT_EQ(r[65536 + 32768], 0);  // visited and not occupied: free
  EXPECT_EQ(r[65535], 100);        // the most occupied
}

}  // namespace
}  // namespace swarm

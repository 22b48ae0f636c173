// The map: the occupancy grid, the shared mapper, and the map and field metrics.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <memory>
#include <vector>

#include "swarm/arena.h"
#include "swarm/base.h"
#include "swarm/controller.h"
#include "swarm/geometry.h"
#include "swarm/simulation.h"

namespace swarm {

// ---------------------------------------------------------------------------------------------
// The swarm's shared map: an occupancy grid in log-odds, in world coordinates with an explicit
// resolution and origin. Cell (i, j) covers x in [origin_x + i res, origin_x + (i+1) res) and
// likewise in y; cells are stored row-major with i (x) fastest, as nav_msgs/OccupancyGrid does.

// Log-odds are stored as integers in thousandths: exact, deterministic arithmetic and half the
// memory of floats (the grid of a 1.2 x 2 m arena at 1 cm then fits in 50 KB).
constexpr double kLogOddsScale = 1000.0;

struct OccupancyGrid {
  double origin_x_m = 0.0;  // world position of the corner of cell (0, 0)
  double origin_y_m = 0.0;
  double resolution_m = 0.01;
  int width = 0;                  // cells along x
  int height = 0;                 // cells along y
  std::vector<int16_t> log_odds;  // x 1/1000; 0 = unknown, > 0 occupied, < 0 free
  std::vector<uint8_t> visited;   // 1 where a robot's footprint has been

  int index(int i, int j) const {
    SWARM_ASSERT(contains(i, j), "a cell outside the grid");
    return j * width + i;
  }
  bool contains(int i, int j) const { return i >= 0 && j >= 0 && i < width && j < height; }
  // the cell containing a world point (may be outside the grid)
  int cell_x(double x) const {
    return static_cast<int>(std::floor((x - origin_x_m) / resolution_m));
  }
  int cell_y(double y) const {
    return static_cast<int>(std::floor((y - origin_y_m) / resolution_m));
  }
  Vec2 cell_center(int i, int j) const {
    return {origin_x_m + (i + 0.5) * resolution_m, origin_y_m + (j + 0.5) * resolution_m};
  }
  size_t size() const { return static_cast<size_t>(width) * height; }

  bool is_known(size_t k) const {
    SWARM_ASSERT(k < log_odds.size() && k < visited.size(), "a cell index outside the grid");
    return log_odds[k] != 0 || visited[k] != 0;
  }
  bool is_occupied(size_t k) const {
    SWARM_ASSERT(k < log_odds.size(), "a cell index outside the grid");
    return log_odds[k] > 0;
  }
  bool is_free(size_t k) const { return !is_occupied(k) && is_known(k); }
};

// A grid covering the arena and its walls, all cells unknown.
OccupancyGrid make_grid(const ArenaSpec& arena, double resolution_m);

// Exports.
// Occupancy probability 1 - 1 / (1 + e^l); 0.5 for unknown cells, 0 for visited free cells.
std::vector<float> probability_map(const OccupancyGrid& grid);
// The report's ternary form: 0 unexplored, 1 occupied, 2 explored free (visited or seen free).
std::vector<uint8_t> ternary_map(const OccupancyGrid& grid);
// The ROS convention (nav_msgs/OccupancyGrid): -1 unknown, else round(100 p) in 0..100.
std::vector<int8_t> ros_map(const OccupancyGrid& grid);

// Ground truth of the arena on the grid's cells: 1 where a cell's centre lies in a wall or an
// obstacle, else 0.
std::vector<uint8_t> ground_truth_occupancy(const OccupancyGrid& grid, const ArenaSpec& arena);

// ---------------------------------------------------------------------------------------------
// Builds the swarm's shared occupancy grid while a simulation runs (an observer).
//
// Each step, for every robot and every IR sensor, from the robot's continuous pose as the robot
// believes it (ground truth as in the report, or its odometry: swarm/localisation.h): the noisy
// reading is turned back into a distance through the sensor table; the cells the ray crosses
// before that distance become more free and the cell at it more occupied. A reading too weak to
// tell from the sensor's no-return level (its value at the range plus three noise deviations) is
// no return: the ray clears its whole range. A return whose point lies on a team-mate (whose
// believed pose the swarm knows) is not written as an obstacle. Each robot's footprint is
// marked visited and free.

struct MappingParams {
  double resolution_m = 0.01;
  float hit_log_odds = 0.85f;   // added to the hit cell
  float free_log_odds = -0.4f;  // added to each cell before the hit
  float min_log_odds = -4.0f;   // clamps, so that the map can still change its mind
  float max_log_odds = 4.0f;
  double teammate_margin_m = 0.005;  // a return within radius + margin of a team-mate is skipped

  // what validate() accepts (the job file's schema and docs state the same ranges)
  static constexpr Range kResolutionRange = closed(0.002, 0.5);
  static constexpr Range kHitLogOddsRange = left_open(0, 10);
  static constexpr Range kFreeLogOddsRange = right_open(-10, 0);
  static constexpr Range kMinLogOddsRange = right_open(-30, 0);
  static constexpr Range kMaxLogOddsRange = left_open(0, 30);
  static constexpr Range kTeammateMarginRange = closed(0, 0.1);
};

constexpr size_t kMaxMapCells = 4'000'000;

Problems validate(const MappingParams& params, const ArenaSpec& arena);

class UniformGrid;

class SharedMapper final : public StepObserver {
 public:
  SharedMapper(const ArenaSpec& arena, const MappingParams& params, const EpuckParams& epuck,
               const IrParams& ir);
  ~SharedMapper() override;
  SharedMapper(SharedMapper&&) noexcept;
  SharedMapper& operator=(SharedMapper&&) noexcept;
  // a copy of the map and its bookkeeping (a trial's snapshot)
  SharedMapper(const SharedMapper&);
  SharedMapper& operator=(const SharedMapper&);
  void on_step(const Simulation& sim) override;
  // The same from values: the poses and headings the frames were sensed at, the frames, and the
  // poses after the step (for the footprints).
  void update(const std::vector<Pose2>& sensed_poses, const std::vector<Vec2>& sensed_headings,
              const std::vector<SensorFrame>& frames, const std::vector<Pose2>& poses_after);
  // Marks footprints of the start poses (call once before the first step, optional).
  void mark_footprints(const std::vector<Pose2>& poses);
  // The map so far (copied out of the mapper's working grid when it changed).
  const OccupancyGrid& grid() const;
  // Cells explored free (known and not occupied, as score_map counts them) among the cells
  // free in `truth` (the grid's ground truth), counted on the working grid without copying it.
  // Only the 16 x 16 blocks written since the last call are counted again (the first call, or
  // one with another truth, counts them all): its cost follows the robots, not the floor area.
  int64_t explored_free_cells(const std::vector<uint8_t>& truth) const;

  // The coarse view controllers read (map inputs, the frontier planner): the map in blocks of
  // kBlockCells x kBlockCells cells of the working grid, each with how many of its cells are
  // known (observed or visited). Cells outside the map count as known: there is nothing to
  // explore there. Kept up to date as cells change, so a read costs one load.
  static constexpr int kBlockCells = 16;
  // The working grid's log-odds of map cell (i, j) (0: unknown, > 0 occupied, < 0 free), as the
  // map stands now; the cell must be in the map (grid().contains(i, j)).
  int log_odds_at(int i, int j) const {
    SWARM_ASSERT(grid_.contains(i, j), "log_odds_at: a cell outside the map");
    return log_odds_[static_cast<size_t>(j + kPad) * pw_ + i + kPad];
  }
  // Row j of the working grid's log-odds: cells (0, j) .. (width - 1, j) of the map, for loops
  // over a row that check the row once (log_odds_at checks every cell).
  const int16_t* log_odds_row(int j) const {
    SWARM_ASSERT(j >= 0 && j < grid_.height, "log_odds_row: a row outside the map");
    return log_odds_.data() + static_cast<size_t>(j + kPad) * pw_ + kPad;
  }
  // The map's geometry (its cells are not copied out: use log_odds_at).
  const OccupancyGrid& geometry() const { return grid_; }
  double block_size_m() const { return kBlockCells * grid_.resolution_m; }
  // the first block of the map itself (inside the ring)
  Vec2 block_origin_m() const {
    return {block_origin_x_m_ + ring_ * block_size_m(), block_origin_y_m_ + ring_ * block_size_m()};
  }
  int blocks_x() const { return blocks_x_; }
  int blocks_y() const { return blocks_y_; }
  // The blocks' known counts as an array, with a ring of at least kBlockRing_m of all-known
  // blocks around the map: a point within that distance of the map reads without a bounds test
  // that could fail (MapInputs reads it so).
  static constexpr double kBlockRing_m = 2.0;
  struct BlockView {
    const uint16_t* known;  // row-major, width x height
    int width, height;
    double origin_x_m, origin_y_m;  // the corner of block (0, 0), the ring's included
    double inv_block_m;
    // the block containing p (a finite point; clamped into the array)
    int index(Vec2 p) const {
      // (clamped before the conversion, so that any finite point is safe)
      const double x = std::min(std::max((p.x - origin_x_m) * inv_block_m, 0.0), width - 1.0);
      const double y = std::min(std::max((p.y - origin_y_m) * inv_block_m, 0.0), height - 1.0);
      return static_cast<int>(y) * width + static_cast<int>(x);
    }
  };
  BlockView blocks() const {
    return {block_known_.data(), blocks_w_,         blocks_h_,
            block_origin_x_m_,   block_origin_y_m_, inv_block_m_};
  }
  // Share of still-unknown cells in the block containing world point p, in [0, 1]; 0 outside
  // the working grid.
  double unknown_share_at(Vec2 p) const {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return 0.0;
    // (a point beyond the ring is clamped onto it: all known, as outside the grid should be)
    const BlockView b = blocks();
    return 1.0 - b.known[b.index(p)] * (1.0 / (kBlockCells * kBlockCells));
  }

 private:
  // The working log-odds carry a margin of kPad cells on every side, so that every ray that
  // hits the outer walls (whose cells are the grid's outermost) takes the fast walk; what
  // lands in the margin is outside the map and never copied out.
  static constexpr int kPad = 8;
  int16_t& cell(int i, int j) {
    SWARM_ASSERT(i >= -kPad && j >= -kPad && i + kPad < pw_ && j + kPad < ph_,
                 "a cell outside the working grid and its margin");
    return log_odds_[static_cast<size_t>(j + kPad) * pw_ + i + kPad];
  }
  void add(int i, int j, int delta);
  void update(int16_t& cell, int delta) const {
    int l = std::min(std::max(cell + delta, min_), max_);
    // exactly 0 means "never observed": keep an observed cell distinguishable
    if (l == 0) l = delta > 0 ? 1 : -1;
    cell = static_cast<int16_t>(l);
  }
  // update(cell, free_) without branches (the cell walk's inner loop): a free update never
  // reaches the upper clamp, and lands on 0 only from above
  void update_free(int16_t& cell) const {
    int l = std::max(cell + free_, min_);
    l -= l == 0;
    cell = static_cast<int16_t>(l);
  }
  // Ray k of the robot whose rays the lanes hold (update()), ending in a return or not.
  void trace(int k, bool hit);
  struct Lanes;  // the rays of one robot, set up in lanes (mapper.cc)
  ValuePtr<Lanes> lanes_;
  // The explored free cells, counted per 16 x 16 block of the map: a block is counted again only
  // when a write may have changed one of its cells (dirty), so explored_free_cells() costs the
  // blocks the robots reached since the last call, not the whole grid. Cells i0..i1 x j0..j1 of
  // the map (clamped to it).
  void mark_dirty(int i0, int j0, int i1, int j1);
  int64_t count_explored(int block, const uint8_t* truth) const;
  static constexpr int kCountShift = 4;
  int count_w_ = 0;                           // blocks per row
  mutable std::vector<uint8_t> count_dirty_;  // (bookkeeping: explored_free_cells() clears it)
  mutable std::vector<int> dirty_blocks_;
  mutable std::vector<int> block_explored_;
  mutable int64_t explored_total_ = 0;
  mutable const uint8_t* counted_truth_ = nullptr;  // the truth the counts are of
  void mark_span(int j, int i0, int i1);
  bool span_visited(int j, int i0, int i1) const;  // cells i0..i1 of row j all visited
  // Saturated tiles (kTile x kTile cells all at the free clamp): a free ray through nothing
  // but such tiles changes no cell, so it is not walked. A tile is flagged when a check finds
  // it saturated and unflagged by any hit in it; free updates keep it saturated.
  static constexpr int kTileShift = 2;  // 4 x 4 cells (of the padded working grid)
  int tile_of(int i, int j) const { return (j >> kTileShift) * tiles_x_ + (i >> kTileShift); }
  bool all_saturated(int i0, int j0, int i1, int j1) const;
  void touch(int i0, int j0, int i1, int j1);
  void check_touched_tiles();
  int count_known(int t) const;  // known cells of tile t, outside-map cells included

  MappingParams p_;
  int hit_, free_, min_, max_;     // the log-odds parameters in the grid's integer units
  double inv_res_;                 // cells per metre
  std::vector<Vec2> last_marked_;  // per robot: where its footprint was last marked
  // grid_.visited again, one bit per cell, rows padded to whole words: a footprint row is then
  // tested and set a word at a time, and only its new cells are touched one by one
  std::vector<uint64_t> visited_bits_;
  int words_per_row_;
  double radius_m_;
  double range_m_;
  double no_return_raw_;  // readings at or below this are no return
  IrTable table_;         // the sensors' table (empty: Webots')
  int tiles_x_ = 0, tiles_y_ = 0;
  std::vector<uint8_t> tile_saturated_;
  std::vector<uint8_t> tile_touched_;  // walked since the last check (and not saturated)
  std::vector<int> touched_;           // their indices
  // the coarse view: known cells per tile and per block (blocks are kBlockCells / 4 tiles on a
  // side); tiles whose cells are all known are not counted again
  static constexpr int kTilesPerBlock = kBlockCells >> kTileShift;
  std::vector<uint8_t> tile_known_;
  std::vector<uint16_t> block_known_;
  int blocks_x_ = 0, blocks_y_ = 0;             // the map's blocks
  int ring_ = 0, blocks_w_ = 0, blocks_h_ = 0;  // the ring's width in blocks; the array's size
  size_t block_slot(int bx, int by) const {
    SWARM_ASSERT(bx >= -ring_ && by >= -ring_ && bx + ring_ < blocks_w_ && by + ring_ < blocks_h_,
                 "a block outside the coarse view");
    return static_cast<size_t>(by + ring_) * blocks_w_ + bx + ring_;
  }
  double block_origin_x_m_ = 0.0, block_origin_y_m_ = 0.0, inv_block_m_ = 0.0;
  static constexpr int kMatesGridMinRobots = 24;
  ValuePtr<UniformGrid> mates_grid_;  // the sensed positions, for the team-mate test
  std::vector<Vec2> mate_positions_;
  int pw_ = 0, ph_ = 0;                         // padded width and height
  double fast_max_x_ = 0.0, fast_max_y_ = 0.0;  // ray ends below these (cells) walk fast
  std::vector<int16_t> log_odds_;               // padded, row-major
  mutable bool dirty_ = false;                  // log_odds_ changed since grid_ was copied out
  mutable OccupancyGrid grid_;
};

// Calls f(i, j) for every grid cell the segment a-b crosses, in order from a to b (Amanatides &
// Woo); the cell containing b comes last. Cells outside the grid are skipped.
template <class F>
void for_each_cell_on_segment(const OccupancyGrid& g, Vec2 a, Vec2 b, F&& f);

// The mapper's fast walk of the same cells, in cell units (a = (ax, ay) from the grid's corner)
// on a row-major grid `width` cells wide, both ends at least one cell from its edge: f(offset)
// for each cell before the last, as an offset from the first cell; returns the last cell's
// offset. Branch-free (fixed-point crossing parameters, masks instead of an axis branch); at a
// near-tie its rounding may take the other of two cells that the exact walk would order
// differently, never a cell off the segment by more than rounding.
template <class F>
int64_t fast_cell_walk(double ax, double ay, double bx, double by, int width, F&& f);

// fast_cell_walk() in two halves: its set-up (which the mapper does for a robot's eight rays at
// once, in lanes) and the walk from it.
struct FastWalkStart {
  int i, j, ie, je;            // the first and last cells
  int64_t t_x, t_y, d_x, d_y;  // crossing parameters, fixed point
  int si, sj;                  // steps, +-1
  int cells;                   // steps to take
  // the fixed-point scale and the cap of parameters beyond the end (t > 1 all act alike)
  static constexpr double kOne = 1099511627776.0;  // 2^40
  static constexpr double kCap = 4.0;
};
FastWalkStart fast_walk_start(double fx, double fy, double tx, double ty);
template <class F>
int64_t fast_walk(const FastWalkStart& w, int width, F&& f);

// ---------------------------------------------------------------------------------------------
// The segment walks, defined (templates: the callers inline them).

template <class F>
void for_each_cell_on_segment(const OccupancyGrid& g, Vec2 a, Vec2 b, F&& f) {
  int i = g.cell_x(a.x), j = g.cell_y(a.y);
  const int i_end = g.cell_x(b.x), j_end = g.cell_y(b.y);
  const Vec2 d = b - a;
  const int step_i = d.x > 0 ? 1 : -1;
  const int step_j = d.y > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  // parameter t in [0, 1] along the segment at which the next x / y cell boundary is crossed
  const double next_x = g.origin_x_m + (i + (step_i > 0 ? 1 : 0)) * g.resolution_m;
  const double next_y = g.origin_y_m + (j + (step_j > 0 ? 1 : 0)) * g.resolution_m;
  double t_max_x = d.x != 0.0 ? (next_x - a.x) / d.x : inf;
  double t_max_y = d.y != 0.0 ? (next_y - a.y) / d.y : inf;
  const double t_delta_x = d.x != 0.0 ? g.resolution_m / std::abs(d.x) : inf;
  const double t_delta_y = d.y != 0.0 ? g.resolution_m / std::abs(d.y) : inf;
  // a segment crosses at most |di| + |dj| boundaries; the bound also guards against rounding
  const int max_cells = std::abs(i_end - i) + std::abs(j_end - j) + 1;
  // steps left on each axis: rounding can then never walk past the end cell
  int left_x = std::abs(i_end - i), left_y = std::abs(j_end - j);
  for (int n = 0; n < max_cells; ++n) {
    if (g.contains(i, j)) f(i, j);
    if (left_x == 0 && left_y == 0) return;
    if (left_x > 0 && (left_y == 0 || t_max_x < t_max_y)) {
      i += step_i;
      t_max_x += t_delta_x;
      --left_x;
    } else {
      j += step_j;
      t_max_y += t_delta_y;
      --left_y;
    }
  }
}

inline FastWalkStart fast_walk_start(double fx, double fy, double tx, double ty) {
  FastWalkStart w;
  w.i = static_cast<int>(fx), w.j = static_cast<int>(fy);
  w.ie = static_cast<int>(tx), w.je = static_cast<int>(ty);
  const double dx = tx - fx, dy = ty - fy;
  // the directions are as random as the headings: arithmetic, not branches
  const int px = dx > 0, py = dy > 0;
  w.si = 2 * px - 1, w.sj = 2 * py - 1;
  constexpr double kOne = FastWalkStart::kOne, kCap = FastWalkStart::kCap;
  auto fixed = [&](double t) { return static_cast<int64_t>(std::min(t, kCap) * kOne); };
  const double ax = std::abs(dx), ay = std::abs(dy);
  const double rx = fx - w.i, ry = fy - w.j;  // position within the first cell, [0, 1)
  // distance to the first boundary ahead: 1 - r going up, r going down
  const double bx = px ? 1.0 - rx : rx, by = py ? 1.0 - ry : ry;
  w.t_x = fixed(ax > 0 ? bx / ax : kCap);
  w.t_y = fixed(ay > 0 ? by / ay : kCap);
  w.d_x = fixed(ax > 0 ? 1.0 / ax : kCap), w.d_y = fixed(ay > 0 ? 1.0 / ay : kCap);
  w.cells = std::abs(w.ie - w.i) + std::abs(w.je - w.j);
  return w;
}

template <class F>
int64_t fast_walk(const FastWalkStart& w, int width, F&& f) {
  const int64_t step_x = w.si, step_y = static_cast<int64_t>(w.sj) * width;
  int64_t t_x = w.t_x, t_y = w.t_y;
  const int64_t d_x = w.d_x, d_y = w.d_y;
  int64_t at = 0;
  for (int k = w.cells; k > 0; --k) {
    f(at);
    const int64_t x_next = -static_cast<int64_t>(t_x < t_y);  // all ones when x steps next
    at += (step_x & x_next) | (step_y & ~x_next);
    t_x += d_x & x_next;
    t_y += d_y & ~x_next;
  }
  return at;
}

template <class F>
int64_t fast_cell_walk(double fx, double fy, double tx, double ty, int width, F&& f) {
  return fast_walk(fast_walk_start(fx, fy, tx, ty), width, f);
}

// ---------------------------------------------------------------------------------------------
// How good a shared map is, against the arena's ground truth, and how connected the swarm was.

struct MapMetrics {
  double coverage = 0.0;            // explored share of the free floor (truth-free cells)
  double occupied_precision = 0.0;  // mapped-occupied cells within one cell of a true obstacle
  double occupied_recall = 0.0;     // true obstacle surface cells with a mapped-occupied cell
                                    // within one cell (surface: next to free floor)
  int64_t mapped_occupied = 0;
  int64_t true_surface = 0;
};

// Scores a map. Precision is 1 for a map with no occupied cells (nothing claimed, nothing wrong);
// recall is 0 then.
MapMetrics score_map(const OccupancyGrid& grid, const std::vector<uint8_t>& truth);

// True when the R&B links of these frames join every robot (a link = either robot heard the
// other). One robot alone is connected. `scratch` (optional) is reused to avoid allocation.
bool comm_connected(const std::vector<SensorFrame>& frames, std::vector<int>* scratch = nullptr);

// Counts the steps whose comm graph is connected (an observer).
class ConnectivityTracker final : public StepObserver {
 public:
  void on_step(const Simulation& sim) override {
    ++steps_;
    last_ = comm_connected(sim.frames(), &scratch_);
    connected_ += last_;
  }
  double fraction() const { return steps_ ? static_cast<double>(connected_) / steps_ : 0.0; }
  int64_t steps() const { return steps_; }
  bool last_connected() const { return last_; }

 private:
  int64_t steps_ = 0;
  int64_t connected_ = 0;
  bool last_ = false;
  std::vector<int> scratch_;
};

// Coverage while connected: the share of the free floor the swarm explored while its comm graph
// was connected. The trial is cut into intervals of interval_steps steps (the last may be
// shorter); the coverage an interval added counts in proportion to the share of its steps that
// were connected:
//   E = sum_i (C_i - C_(i-1)) k_i / K_i
// with C_i the explored share at the end of interval i (C_0 = 0: the start footprints count in
// the first interval), k_i its connected steps and K_i its steps. E is the final coverage when
// the swarm was connected throughout, 0 when it never was. Sampling the map every second (10
// steps), not every step, keeps it at a few per cent of a trial. Register after the mapper and the
// tracker.
class ExplorationTracker final : public StepObserver {
 public:
  static constexpr int kDefaultIntervalSteps = 10;
  ExplorationTracker(const SharedMapper& mapper, const ConnectivityTracker& links,
                     const std::vector<uint8_t>& truth, int interval_steps = kDefaultIntervalSteps);
  // a copy reads these instead (a trial's snapshot: the copy's own mapper and links)
  void rebind(const SharedMapper& mapper, const ConnectivityTracker& links) {
    mapper_ = &mapper;
    links_ = &links;
  }
  void on_step(const Simulation& sim) override;
  // E so far (the interval under way included)
  double value() const;
  // C at the end of the last whole interval
  double last_coverage() const { return last_coverage_; }

 private:
  double coverage() const;
  const SharedMapper* mapper_;
  const ConnectivityTracker* links_;
  const std::vector<uint8_t>* truth_;
  int interval_steps_;
  int64_t free_cells_ = 0;
  double sum_ = 0.0;
  double last_coverage_ = 0.0;  // C at the end of the last whole interval (C_0 = 0)
  int steps_ = 0;               // in the interval under way
  int connected_ = 0;
};

// ---------------------------------------------------------------------------------------------
// The field's own exploration metrics, beside ours (coverage, coverage while connected), so that
// results can be read against published work:
// - AutoMoDe's LCN (Francesca et al. 2014): the area covered by the largest connected group of
//   robots, each a disc of disc_radius_m (0.25 m) around its centre, two robots linked when
//   closer than link_m. AutoMoDe links at 0.35 m; ours defaults to the R&B range, the link the
//   swarm really has. The area is exact along x and integrated over rows 5 mm apart along y
//   (error below 0.5%); discs are not clipped by walls, as in AutoMoDe's open arena. Reported
//   at the end of the run and averaged over the run (sampled every interval).
// - Explore-Bench's T50 and T90 (Xu et al. 2022): the time at which coverage first reaches 50%
//   and 90% of the free floor, to the interval (1 s); -1 when it never does.
// - Explore-Bench's overlap rate: sum over robots of the floor each one's footprint covered,
//   over the floor all footprints covered, minus 1 (0 when no two robots covered the same cell).

struct FieldMetrics {
  double lcn_final_m2 = 0.0;
  double lcn_mean_m2 = 0.0;
  double t50_s = -1.0;  // -1: not reached
  double t90_s = -1.0;
  double overlap_rate = 0.0;
};

constexpr double kLcnDiscRadius_m = 0.25;

// The area covered by the largest connected group (see above) of robots at these positions.
double largest_covering_network_m2(const std::vector<Pose2>& poses, double link_m,
                                   double disc_radius_m = kLcnDiscRadius_m);

class ExplorationTracker;

class FieldMetricsTracker final : public StepObserver {
 public:
  // `coverage` (optional) gives T50 and T90 (register this tracker after it: it reads the
  // coverage the tracker sampled this step); the overlap is tracked on the map's grid of
  // `arena` when `overlap` is set.
  FieldMetricsTracker(const ArenaSpec& arena, double resolution_m, double body_radius_m,
                      double link_m, const ExplorationTracker* coverage, bool overlap,
                      int interval_steps);
  // a copy reads this one instead (a trial's snapshot)
  void rebind(const ExplorationTracker* coverage) { coverage_ = coverage; }
  void on_step(const Simulation& sim) override;
  FieldMetrics result() const;

 private:
  void mark(int robot, const Pose2& p);

  double link_m_;
  const ExplorationTracker* coverage_;
  int interval_steps_;
  int steps_ = 0;
  double lcn_sum_ = 0.0;
  int lcn_samples_ = 0;
  FieldMetrics m_;
  // the overlap: per robot and in all, the cells under a footprint, one bit each
  bool overlap_;
  OccupancyGrid grid_;  // geometry only
  double radius_m_;
  int words_ = 0;
  std::vector<std::vector<uint64_t>> own_;
  std::vector<uint64_t> any_;
  int64_t own_cells_ = 0, any_cells_ = 0;
};

}  // namespace swarm

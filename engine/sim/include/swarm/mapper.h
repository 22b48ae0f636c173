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
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "swarm/occupancy_grid.h"
#include "swarm/problem.h"
#include "swarm/sensor_frame.h"
#include "swarm/simulation.h"

namespace swarm {

struct MappingParams {
  double resolution_m = 0.01;
  float hit_log_odds = 0.85f;   // added to the hit cell
  float free_log_odds = -0.4f;  // added to each cell before the hit
  float min_log_odds = -4.0f;   // clamps, so that the map can still change its mind
  float max_log_odds = 4.0f;
  double teammate_margin_m = 0.005;  // a return within radius + margin of a team-mate is skipped
};

constexpr double kMinMapResolution_m = 0.002;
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
  void trace(Vec2 from, Vec2 to, bool hit);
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
  std::unique_ptr<UniformGrid> mates_grid_;  // the sensed positions, for the team-mate test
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

}  // namespace swarm

#include "swarm/mapper_inl.h"

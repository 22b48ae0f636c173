#include "swarm/mapping.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "int_rounding.h"
#include "map_lanes.h"
#include "uniform_grid.h"

#include "swarm/base.h"

namespace swarm {

namespace {
const double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

// A robot's rays set up in lanes (map_lanes.h), with the kernels of the SIMD level in effect
// when the mapper was made.
struct SharedMapper::Lanes {
  MapLaneKernels kernels;
  MapRayFrame frame;
  MapRays rays;
};

Problems validate(const MappingParams& p, const ArenaSpec& a) {
  Problems out;
  using P = MappingParams;
  if (check_in(out, "resolution_m", p.resolution_m, P::kResolutionRange)) {
    const double w = (a.x_max_m - a.x_min_m + 2 * a.wall_thickness_m) / p.resolution_m;
    const double h = (a.y_max_m - a.y_min_m + 2 * a.wall_thickness_m) / p.resolution_m;
    if (w * h > static_cast<double>(kMaxMapCells))
      out.push_back({"resolution_m", "gives more than 4,000,000 cells for this arena"});
  }
  check_in(out, "hit_log_odds", p.hit_log_odds, P::kHitLogOddsRange);
  check_in(out, "free_log_odds", p.free_log_odds, P::kFreeLogOddsRange);
  check_in(out, "min_log_odds", p.min_log_odds, P::kMinLogOddsRange);
  check_in(out, "max_log_odds", p.max_log_odds, P::kMaxLogOddsRange);
  check_in(out, "teammate_margin_m", p.teammate_margin_m, P::kTeammateMarginRange);
  return out;
}

SharedMapper::SharedMapper(const ArenaSpec& arena, const MappingParams& params,
                           const EpuckParams& epuck, const IrParams& ir)
    : p_(params),
      radius_m_(epuck.body_radius_m),
      range_m_(ir.range_m),
      grid_(make_grid(arena, params.resolution_m)) {
  inv_res_ = 1.0 / grid_.resolution_m;
  words_per_row_ = (grid_.width + 63) / 64;
  visited_bits_.assign(static_cast<size_t>(words_per_row_) * grid_.height, 0);
  auto units = [](float v) { return static_cast<int>(std::lround(v * kLogOddsScale)); };
  hit_ = std::max(1, units(p_.hit_log_odds));
  free_ = std::min(-1, units(p_.free_log_odds));
  min_ = units(p_.min_log_odds);
  max_ = units(p_.max_log_odds);
  table_ = ir.table;
  const IrResponse far = ir_response(table_, range_m_);
  no_return_raw_ = far.value * (1.0 + 3.0 * far.relative_noise_sd * ir.noise_scale);
  pw_ = grid_.width + 2 * kPad;
  ph_ = grid_.height + 2 * kPad;
  fast_max_x_ = pw_ - 1.0;
  fast_max_y_ = ph_ - 1.0;
  log_odds_.assign(static_cast<size_t>(pw_) * ph_, 0);
  tiles_x_ = (pw_ + (1 << kTileShift) - 1) >> kTileShift;
  tiles_y_ = (ph_ + (1 << kTileShift) - 1) >> kTileShift;
  tile_saturated_.assign(static_cast<size_t>(tiles_x_) * tiles_y_ + 3, 0);
  tile_touched_.assign(tile_saturated_.size(), 0);
  // the coarse view starts with every cell outside the map known
  blocks_x_ = (tiles_x_ + kTilesPerBlock - 1) / kTilesPerBlock;
  blocks_y_ = (tiles_y_ + kTilesPerBlock - 1) / kTilesPerBlock;
  ring_ = static_cast<int>(std::ceil(kBlockRing_m / (kBlockCells * grid_.resolution_m))) + 1;
  blocks_w_ = blocks_x_ + 2 * ring_;
  blocks_h_ = blocks_y_ + 2 * ring_;
  // (a block at the far edges is partly beyond the last tiles: that part counts as known)
  block_known_.assign(static_cast<size_t>(blocks_w_) * blocks_h_, kBlockCells * kBlockCells);
  for (int t = 0; t < tiles_x_ * tiles_y_; ++t) {
    const int bx = (t % tiles_x_) / kTilesPerBlock, by = (t / tiles_x_) / kTilesPerBlock;
    block_known_[block_slot(bx, by)] -= 1 << (2 * kTileShift);
  }
  tile_known_.assign(static_cast<size_t>(tiles_x_) * tiles_y_, 0);
  for (int t = 0; t < tiles_x_ * tiles_y_; ++t) {
    tile_known_[t] = static_cast<uint8_t>(count_known(t));
    const int bx = (t % tiles_x_) / kTilesPerBlock, by = (t / tiles_x_) / kTilesPerBlock;
    block_known_[block_slot(bx, by)] += tile_known_[t];
  }
  block_origin_x_m_ = grid_.origin_x_m - kPad * grid_.resolution_m - ring_ * block_size_m();
  block_origin_y_m_ = grid_.origin_y_m - kPad * grid_.resolution_m - ring_ * block_size_m();
  inv_block_m_ = 1.0 / block_size_m();
  const Aabb2 bounds{{grid_.origin_x_m, grid_.origin_y_m},
                     {grid_.origin_x_m + grid_.width * grid_.resolution_m,
                      grid_.origin_y_m + grid_.height * grid_.resolution_m}};
  mates_grid_ = ValuePtr<UniformGrid>(
      std::make_unique<UniformGrid>(bounds, 2.0 * (radius_m_ + p_.teammate_margin_m)));
  count_w_ = (grid_.width + (1 << kCountShift) - 1) >> kCountShift;
  const int count_h = (grid_.height + (1 << kCountShift) - 1) >> kCountShift;
  count_dirty_.assign(static_cast<size_t>(count_w_) * count_h, 0);
  block_explored_.assign(count_dirty_.size(), 0);
  lanes_ = ValuePtr<Lanes>(std::make_unique<Lanes>());
  lanes_->kernels = map_lane_kernels(simd_level());
  MapRayFrame& f = lanes_->frame;
  f.range_m = range_m_;
  f.origin_x_m = grid_.origin_x_m, f.origin_y_m = grid_.origin_y_m;
  f.inv_res = inv_res_, f.pad = kPad;
  f.fast_max_x = fast_max_x_, f.fast_max_y = fast_max_y_;
}

SharedMapper::~SharedMapper() = default;
SharedMapper::SharedMapper(SharedMapper&&) noexcept = default;
SharedMapper& SharedMapper::operator=(SharedMapper&&) noexcept = default;
SharedMapper::SharedMapper(const SharedMapper&) = default;
SharedMapper& SharedMapper::operator=(const SharedMapper&) = default;

void SharedMapper::mark_dirty(int i0, int j0, int i1, int j1) {
  const int bi0 = std::max(i0, 0) >> kCountShift, bj0 = std::max(j0, 0) >> kCountShift;
  const int bi1 = std::min(i1, grid_.width - 1) >> kCountShift;
  const int bj1 = std::min(j1, grid_.height - 1) >> kCountShift;
  for (int bj = bj0; bj <= bj1; ++bj)
    for (int bi = bi0; bi <= bi1; ++bi) {
      const int b = bj * count_w_ + bi;
      if (count_dirty_[b]) continue;
      count_dirty_[b] = 1;
      dirty_blocks_.push_back(b);
    }
}

int64_t SharedMapper::count_explored(int b, const uint8_t* truth) const {
  const int n = 1 << kCountShift;
  const int i0 = (b % count_w_) * n, j0 = (b / count_w_) * n;
  const int i1 = std::min(i0 + n, grid_.width), j1 = std::min(j0 + n, grid_.height);
  int64_t count = 0;
#if defined(__SSE2__)
  if (i1 - i0 == n) {
    // a whole block row is 16 cells: two 8-lane compares of the log-odds against the truth and
    // visited bytes widened to 16 bits (SSE2 is part of x86-64, so every such CPU runs this)
    static_assert(kCountShift == 4, "a block row is two registers of eight 16-bit cells");
    const __m128i zero = _mm_setzero_si128();
    __m128i sum = zero;  // per byte lane, explored cells of up to 16 rows (no overflow)
    for (int j = j0; j < j1; ++j) {
      const int16_t* l = &log_odds_[static_cast<size_t>(j + kPad) * pw_ + kPad + i0];
      const size_t g = grid_.index(i0, j);
      const __m128i t = _mm_loadu_si128(reinterpret_cast<const __m128i*>(truth + g));
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(&grid_.visited[g]));
      auto half = [&](__m128i lv, __m128i tv, __m128i vv) {
        const __m128i free_truth = _mm_cmpeq_epi16(tv, zero);
        const __m128i seen = _mm_andnot_si128(_mm_cmpeq_epi16(vv, zero), _mm_cmpeq_epi16(lv, zero));
        return _mm_and_si128(free_truth, _mm_or_si128(_mm_cmplt_epi16(lv, zero), seen));
      };
      const __m128i lo = half(_mm_loadu_si128(reinterpret_cast<const __m128i*>(l)),
                              _mm_unpacklo_epi8(t, zero), _mm_unpacklo_epi8(v, zero));
      const __m128i hi = half(_mm_loadu_si128(reinterpret_cast<const __m128i*>(l + 8)),
                              _mm_unpackhi_epi8(t, zero), _mm_unpackhi_epi8(v, zero));
      sum = _mm_sub_epi8(sum, _mm_packs_epi16(lo, hi));  // each explored lane is -1
    }
    const __m128i sad = _mm_sad_epu8(sum, zero);
    return _mm_cvtsi128_si32(sad) + _mm_extract_epi16(sad, 4);
  }
#endif
  for (int j = j0; j < j1; ++j) {
    const int16_t* l = &log_odds_[static_cast<size_t>(j + kPad) * pw_ + kPad];
    const uint8_t* t = &truth[grid_.index(0, j)];
    const uint8_t* v = &grid_.visited[grid_.index(0, j)];
    for (int i = i0; i < i1; ++i) count += (t[i] == 0) & ((l[i] < 0) | ((l[i] == 0) & (v[i] != 0)));
  }
  return count;
}

inline bool SharedMapper::all_saturated(int i0, int j0, int i1, int j1) const {
  const int ti0 = i0 >> kTileShift, tj0 = j0 >> kTileShift;
  const int di = (i1 >> kTileShift) - ti0, dj = (j1 >> kTileShift) - tj0;
  if (std::max(di, dj) <= 2) {
    // the common case (a ray up to two tiles long spans at most 3 x 3 tiles): per tile row
    // one 4-byte load masked to the span, and no branch on the flags, whose pattern is as
    // random as the headings (the flag array carries 3 bytes of slack at its end)
    const uint8_t* t = &tile_saturated_[static_cast<size_t>(tj0) * tiles_x_ + ti0];
    const uint32_t mask = 0xFFFFFFu >> (8 * (2 - di));  // bytes 0..di
    const uint32_t want = 0x010101u & mask;
    auto row = [&](int r) {
      uint32_t v;
      std::memcpy(&v, t + static_cast<ptrdiff_t>(r) * tiles_x_, sizeof v);
      return (v & mask) == want;
    };
    return row(0) & row(std::min(dj, 1)) & row(dj);
  }
  for (int tj = tj0; tj <= j1 >> kTileShift; ++tj)
    for (int ti = ti0; ti <= i1 >> kTileShift; ++ti)
      if (!tile_saturated_[tj * tiles_x_ + ti]) return false;
  return true;
}

void SharedMapper::touch(int i0, int j0, int i1, int j1) {
  for (int tj = j0 >> kTileShift; tj <= j1 >> kTileShift; ++tj)
    for (int ti = i0 >> kTileShift; ti <= i1 >> kTileShift; ++ti) {
      const int t = tj * tiles_x_ + ti;
      if (tile_touched_[t] || tile_saturated_[t]) continue;
      tile_touched_[t] = 1;
      touched_.push_back(t);
    }
}

int SharedMapper::count_known(int t) const {
  const int n = 1 << kTileShift;
  const int i0 = (t % tiles_x_) * n, j0 = (t / tiles_x_) * n;
  const int mi0 = kPad, mj0 = kPad, mi1 = kPad + grid_.width, mj1 = kPad + grid_.height;
  const bool inside = i0 >= mi0 && j0 >= mj0 && i0 + n <= mi1 && j0 + n <= mj1;
  int known = 0;
  for (int j = j0; j < j0 + n; ++j) {
    if (inside) {
      // one word of four cells: count its nonzero 16-bit lanes
      uint64_t cells;
      std::memcpy(&cells, &log_odds_[static_cast<size_t>(j) * pw_ + i0], sizeof cells);
      const uint64_t lo = 0x00FF00FF00FF00FFull;
      const uint64_t m = (cells | (cells >> 8)) & lo;
      // (the four lane bits summed by a multiply: without -mpopcnt, popcount is a library call)
      const uint64_t lanes = ((m + lo) >> 8) & 0x0001000100010001ull;
      known += static_cast<int>((lanes * 0x0001000100010001ull) >> 48);
      continue;
    }
    for (int i = i0; i < i0 + n; ++i) {
      const bool in_map = i >= mi0 && j >= mj0 && i < mi1 && j < mj1;
      known += !in_map || log_odds_[static_cast<size_t>(j) * pw_ + i] != 0;
    }
  }
  return known;
}

void SharedMapper::check_touched_tiles() {
  // most touched tiles are far from saturated: the scan stops at their first live row
  const int n = 1 << kTileShift;
  static_assert(kTileShift == 2, "a tile row is one 64-bit word of four cells");
  const uint64_t clamp_row = 0x0001000100010001ull * static_cast<uint16_t>(min_);
  const int full = n * n;
  for (int t : touched_) {
    tile_touched_[t] = 0;
    if (tile_known_[t] != full) {
      const int known = count_known(t);
      const int bx = (t % tiles_x_) / kTilesPerBlock, by = (t / tiles_x_) / kTilesPerBlock;
      block_known_[block_slot(bx, by)] += known - tile_known_[t];
      tile_known_[t] = static_cast<uint8_t>(known);
    }
    const int i0 = (t % tiles_x_) * n, j0 = (t / tiles_x_) * n;
    const int i1 = std::min(i0 + n, pw_), j1 = std::min(j0 + n, ph_);
    bool saturated = true;
    for (int j = j0; j < j1 && saturated; ++j) {
      const int16_t* row = &log_odds_[static_cast<size_t>(j) * pw_];
      if (i1 - i0 == n) {
        uint64_t cells;
        std::memcpy(&cells, row + i0, sizeof cells);
        saturated = cells == clamp_row;
      } else {
        for (int i = i0; i < i1; ++i) saturated &= row[i] == min_;
      }
    }
    tile_saturated_[t] = saturated;
  }
  touched_.clear();
}

void SharedMapper::add(int i, int j, int delta) {
  update(cell(i, j), delta);
  mark_dirty(i, j, i, j);
}

const OccupancyGrid& SharedMapper::grid() const {
  if (dirty_) {
    for (int j = 0; j < grid_.height; ++j)
      std::copy_n(&log_odds_[static_cast<size_t>(j + kPad) * pw_ + kPad], grid_.width,
                  &grid_.log_odds[grid_.index(0, j)]);
    dirty_ = false;
  }
  return grid_;
}

int64_t SharedMapper::explored_free_cells(const std::vector<uint8_t>& truth) const {
  SWARM_ASSERT(truth.size() == grid_.size(), "the ground truth of another grid");
  if (counted_truth_ != truth.data()) {  // another truth (or the first call): count every block
    counted_truth_ = truth.data();
    explored_total_ = 0;
    for (size_t b = 0; b < block_explored_.size(); ++b) {
      block_explored_[b] = static_cast<int>(count_explored(static_cast<int>(b), truth.data()));
      explored_total_ += block_explored_[b];
    }
  } else {
    for (int b : dirty_blocks_) {
      const int now = static_cast<int>(count_explored(b, truth.data()));
      explored_total_ += now - block_explored_[b];
      block_explored_[b] = now;
    }
  }
  for (int b : dirty_blocks_) count_dirty_[b] = 0;
  dirty_blocks_.clear();
  return explored_total_;
}

void SharedMapper::trace(int k, bool hit) {
  dirty_ = true;
  const MapRays& m = lanes_->rays;
  // (the rays' cells and walk starts, from cells(): the scalar code's values in lanes)
  if (!(m.inside >> k & 1)) {
    // beyond the fast walk's margin of one cell (rare): the general traversal, which skips
    // cells outside the map
    const Vec2 from{m.ox[k], m.oy[k]}, to{m.ex[k], m.ey[k]};
    const int hi = grid_.cell_x(to.x), hj = grid_.cell_y(to.y);
    for_each_cell_on_segment(grid_, from, to, [&](int i, int j) {
      const bool h = hit && i == hi && j == hj;
      if (h) tile_saturated_[tile_of(i + kPad, j + kPad)] = 0;
      add(i, j, h ? hit_ : free_);
      touch(i + kPad, j + kPad, i + kPad, j + kPad);
    });
    return;
  }
  const int i = m.i[k], j = m.j[k];
  const int ie = m.ie[k], je = m.je[k];
  const int bi0 = std::min(i, ie), bi1 = std::max(i, ie);
  const int bj0 = std::min(j, je), bj1 = std::max(j, je);
  int16_t* first = &log_odds_[static_cast<size_t>(j) * pw_ + i];
  if (hit) tile_saturated_[tile_of(ie, je)] = 0;  // a hit can lift a saturated cell
  if (all_saturated(bi0, bj0, bi1, bj1)) {
    // every cell the walk would cross is at the free clamp: only the hit cell can change
    // (and a hit cannot saturate its tile)
    if (hit) {
      update(log_odds_[static_cast<size_t>(je) * pw_ + ie], hit_);
      mark_dirty(ie - kPad, je - kPad, ie - kPad, je - kPad);
    }
    return;
  }
  // (the walk may step to a diagonal neighbour of the box: one cell more each side)
  mark_dirty(bi0 - kPad - 1, bj0 - kPad - 1, bi1 - kPad + 1, bj1 - kPad + 1);
  // Amanatides & Woo with a pointer walk and no bounds checks (mapping.h): which axis the
  // walk steps along next is unpredictable, and a mispredicted branch per cell was most of its
  // cost, so it selects with masks
  FastWalkStart w;
  w.i = i, w.j = j, w.ie = ie, w.je = je;
  w.t_x = static_cast<int64_t>(m.t_x[k]), w.t_y = static_cast<int64_t>(m.t_y[k]);
  w.d_x = static_cast<int64_t>(m.d_x[k]), w.d_y = static_cast<int64_t>(m.d_y[k]);
  w.si = m.tx[k] - m.fx[k] > 0 ? 1 : -1;
  w.sj = m.ty[k] - m.fy[k] > 0 ? 1 : -1;
  w.cells = std::abs(ie - i) + std::abs(je - j);
  int changed = 0;  // whether a free update changed a cell (only that can saturate a tile)
  const int64_t last = fast_walk(w, pw_, [&](int64_t c) {
    const int16_t old = first[c];
    update_free(first[c]);
    changed |= old ^ first[c];
  });
  if (hit) {
    changed |= first[last] == 0;  // a first return makes its cell known
    update(first[last], hit_);
  } else {
    const int16_t old = first[last];
    update_free(first[last]);
    changed |= old ^ first[last];
  }
  if (changed) touch(bi0, bj0, bi1, bj1);
}

namespace {
// The bits of cells i0..i1 that fall in word w of a row.
uint64_t span_mask(int w, int i0, int i1) {
  const int lo = std::max(i0 - 64 * w, 0), hi = std::min(i1 - 64 * w, 63);
  return (~uint64_t{0} >> (63 - hi)) & (~uint64_t{0} << lo);
}
}  // namespace

inline bool SharedMapper::span_visited(int j, int i0, int i1) const {
  const uint64_t* row = &visited_bits_[static_cast<size_t>(j) * words_per_row_];
  if ((i0 >> 6) == (i1 >> 6)) {  // the common case: one word
    const uint64_t mask = (~uint64_t{0} >> (63 - (i1 & 63))) & (~uint64_t{0} << (i0 & 63));
    return (row[i0 >> 6] & mask) == mask;
  }
  for (int w = i0 >> 6; w <= i1 >> 6; ++w) {
    const uint64_t mask = span_mask(w, i0, i1);
    if ((row[w] & mask) != mask) return false;
  }
  return true;
}

void SharedMapper::mark_footprints(const std::vector<Pose2>& poses) {
  SWARM_ASSERT(poses.size() <= static_cast<size_t>(kMaxRobots), "more poses than robots");
  // the cells whose centres lie within the body: row by row, the span of i is solved directly
  // (in cell units, so there is no division in the loop)
  const double r = radius_m_ * inv_res_, r2 = r * r;
  if (last_marked_.size() != poses.size()) last_marked_.assign(poses.size(), Vec2{kNaN, kNaN});
  for (size_t n = 0; n < poses.size(); ++n) {
    const Pose2& q = poses[n];
    // a robot that has not moved (turning in place, pressed on a wall) covers the same cells
    if (q.position() == last_marked_[n]) continue;
    last_marked_[n] = q.position();
    const double cx = (q.x_m - grid_.origin_x_m) * inv_res_ - 0.5;  // centre, in cell-centre units
    const double cy = (q.y_m - grid_.origin_y_m) * inv_res_ - 0.5;
    const int j0 = std::max(0, ceil_int(cy - r));
    const int j1 = std::min(grid_.height - 1, floor_int(cy + r));
    // the body's bounding columns: a row whose cells there are all visited has nothing new
    // (most rows: a step moves the body about one cell), so its exact span is not solved
    const int bi0 = std::max(0, ceil_int(cx - r));
    const int bi1 = std::min(grid_.width - 1, floor_int(cx + r));
    for (int j = j0; j <= j1; ++j) {
      if (bi0 <= bi1 && span_visited(j, bi0, bi1)) continue;
      const double dy = j - cy;
      const double half2 = r2 - dy * dy;
      if (half2 < 0.0) continue;
      const double half = std::sqrt(half2);
      const int i0 = std::max(0, ceil_int(cx - half));
      const int i1 = std::min(grid_.width - 1, floor_int(cx + half));
      if (i0 <= i1) mark_span(j, i0, i1);
    }
  }
  check_touched_tiles();
}

void SharedMapper::mark_span(int j, int i0, int i1) {
  uint64_t* row = &visited_bits_[static_cast<size_t>(j) * words_per_row_];
  for (int w = i0 >> 6; w <= i1 >> 6; ++w) {
    const uint64_t mask = span_mask(w, i0, i1);
    uint64_t fresh = mask & ~row[w];
    row[w] |= mask;
    if (fresh != 0) {
      dirty_ = true;
      touch(std::max(i0, 64 * w) + kPad, j + kPad, std::min(i1, 64 * w + 63) + kPad, j + kPad);
      mark_dirty(std::max(i0, 64 * w), j, std::min(i1, 64 * w + 63), j);
    }
    while (fresh != 0) {
      const int i = 64 * w + __builtin_ctzll(fresh);
      fresh &= fresh - 1;
      grid_.visited[grid_.index(i, j)] = 1;
      update(cell(i, j), free_);
    }
  }
}

void SharedMapper::on_step(const Simulation& sim) {
  // the readings were sensed at the start of the step, from the poses before it moved: map
  // them from those poses (the frame's pose), not the new ones
  // (from the poses the robots believe in: the truth only under ground-truth localisation)
  update(sim.believed_sensed_poses(), sim.believed_sensed_headings(), sim.frames(),
         sim.believed_poses());
}

void SharedMapper::update(const std::vector<Pose2>& poses, const std::vector<Vec2>& headings,
                          const std::vector<SensorFrame>& frames,
                          const std::vector<Pose2>& poses_after) {
  SWARM_ASSERT(headings.size() == poses.size() && frames.size() == poses.size() &&
                   poses_after.size() == poses.size(),
               "the mapper's update needs one heading, frame and pose after per robot");
  const int n = static_cast<int>(poses.size());
  const double mate_r = radius_m_ + p_.teammate_margin_m;
  // "length <= mate_r" without a root per team-mate (exact: geometry.h)
  const double mate_q_max = max_square_within(mate_r);
  // in a big swarm, the team-mates near a return come from a grid (the same test, fewer pairs)
  const bool use_mates_grid = n >= kMatesGridMinRobots;
  if (use_mates_grid) {
    mate_positions_.resize(n);
    for (int m = 0; m < n; ++m) mate_positions_[m] = poses[m].position();
    mates_grid_->build(mate_positions_);
  }
  Lanes& lanes = *lanes_;
  MapRays& m = lanes.rays;
  for (int r = 0; r < n; ++r) {
    // every ray's origin, direction and end at full range, in lanes
    lanes.kernels.ends(m, lanes.frame, poses[r].x_m, poses[r].y_m, headings[r].x, headings[r].y);
    // where each ray ends, and whether in a return (the map is not read: all before any trace)
    uint32_t traced = 0, hits = 0;
    for (int k = 0; k < kNumIr; ++k) {
      const double raw = frames[r].ir_raw[k];
      if (raw <= no_return_raw_) {  // free to the range
        traced |= 1u << k;
        continue;
      }
      const double dist = std::min(ir_distance_from_raw(table_, raw), range_m_);
      const Vec2 o{m.ox[k], m.oy[k]}, d{m.dx[k], m.dy[k]};
      const Vec2 p = o + d * dist;
      bool teammate = false;
      auto near = [&](int t) {
        const Vec2 d = p - poses[t].position();
        if (t != r && dot(d, d) <= mate_q_max) teammate = true;
      };
      if (use_mates_grid) {
        mates_grid_->query(p, mate_r, near);
      } else {
        for (int t = 0; t < n && !teammate; ++t) near(t);
      }
      if (teammate) {
        // free up to the team-mate, nothing written at it
        if (dist > grid_.resolution_m) {
          const Vec2 e = o + d * (dist - grid_.resolution_m);
          m.ex[k] = e.x, m.ey[k] = e.y;
          traced |= 1u << k;
        }
        continue;
      }
      m.ex[k] = p.x, m.ey[k] = p.y;
      traced |= 1u << k, hits |= 1u << k;
    }
    // their cells and walk starts, in lanes; then the walks, in ray order
    lanes.kernels.cells(m, lanes.frame);
    for (int k = 0; k < kNumIr; ++k)
      if (traced >> k & 1) trace(k, hits >> k & 1);
  }
  mark_footprints(poses_after);  // (then checks the touched tiles)
}

}  // namespace swarm

#include "swarm/mapping.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

#include "swarm/base.h"

namespace swarm {

namespace {

int find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Area of the union of discs of radius r at `centres`: per row, the union of the chords.
// Each disc is tested only on the rows it can reach (a run of rows found from its centre row by
// the very expression the rows use) and the discs are taken in x order, so that a row's chords
// come nearly sorted: every row then has the chords, the sorted order and the sums a test of
// every disc in any order gives, for a fraction of the tests and of the sort's moves.
double union_of_discs_m2(std::vector<Vec2>& centres, double r) {
  constexpr double kRow_m = 0.005;
  double y0 = centres[0].y, y1 = centres[0].y;
  bool finite = true;
  for (const Vec2& c : centres) {
    y0 = std::min(y0, c.y);
    y1 = std::max(y1, c.y);
    finite = finite && std::isfinite(c.x) && std::isfinite(c.y);
  }
  y0 -= r;
  y1 += r;
  const int rows = static_cast<int>(std::ceil((y1 - y0) / kRow_m));
  if (!(rows > 0)) return 0.0;
  auto half2 = [&](const Vec2& c, int k) {
    const double y = y0 + (k + 0.5) * kRow_m;  // the row's midpoint
    const double dy = y - c.y;
    return r * r - dy * dy;
  };
  // each disc's rows: all of them for a swarm with a robot at no finite place (as before);
  // else the run around its centre row where half2 > 0 (with k it rises, then falls: every
  // step is correctly rounded, so no later value passes an earlier one on either side)
  struct Span {
    int lo, hi;
  };
  std::vector<Span> spans(centres.size(), Span{0, rows - 1});
  if (finite) {
    std::sort(centres.begin(), centres.end(),
              [](Vec2 a, Vec2 b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
    const int reach = static_cast<int>(r / kRow_m);
    for (size_t d = 0; d < centres.size(); ++d) {
      const Vec2& c = centres[d];
      const int top =
          std::clamp(static_cast<int>(std::lround((c.y - y0) / kRow_m - 0.5)), 0, rows - 1);
      Span& s = spans[d];
      if (!(half2(c, top) > 0.0)) {
        s = {1, 0};  // (a disc thinner than a row: on no row)
        continue;
      }
      s.lo = std::max(top - reach, 0);
      while (s.lo < top && !(half2(c, s.lo) > 0.0)) ++s.lo;
      while (s.lo > 0 && half2(c, s.lo - 1) > 0.0) --s.lo;
      s.hi = std::min(top + reach, rows - 1);
      while (s.hi > top && !(half2(c, s.hi) > 0.0)) --s.hi;
      while (s.hi < rows - 1 && half2(c, s.hi + 1) > 0.0) ++s.hi;
    }
  }
  std::vector<std::pair<double, double>> chords;
  double area = 0.0;
  for (int k = 0; k < rows; ++k) {
    chords.clear();
    for (size_t d = 0; d < centres.size(); ++d) {
      if (k < spans[d].lo || k > spans[d].hi) continue;
      const Vec2& c = centres[d];
      const double h2 = half2(c, k);
      if (h2 <= 0.0) continue;
      const double h = std::sqrt(h2);
      chords.push_back({c.x - h, c.x + h});
    }
    std::sort(chords.begin(), chords.end());
    double end = -1e300, length = 0.0;
    for (const auto& [a, b] : chords) {
      if (a > end) {
        length += b - a;
        end = b;
      } else if (b > end) {
        length += b - end;
        end = b;
      }
    }
    area += length * kRow_m;
  }
  return area;
}

}  // namespace

double largest_covering_network_m2(const std::vector<Pose2>& poses, double link_m,
                                   double disc_radius_m) {
  const int n = static_cast<int>(poses.size());
  if (n == 0) return 0.0;
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  const double link2 = link_m * link_m;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const Vec2 d = poses[j].position() - poses[i].position();
      if (dot(d, d) < link2) parent[find(parent, i)] = find(parent, j);
    }
  double best = 0.0;
  std::vector<Vec2> group;
  for (int root = 0; root < n; ++root) {
    if (find(parent, root) != root) continue;
    group.clear();
    for (int i = 0; i < n; ++i)
      if (find(parent, i) == root) group.push_back(poses[i].position());
    best = std::max(best, union_of_discs_m2(group, disc_radius_m));
  }
  return best;
}

FieldMetricsTracker::FieldMetricsTracker(const ArenaSpec& arena, double resolution_m,
                                         double body_radius_m, double link_m,
                                         const ExplorationTracker* coverage, bool overlap,
                                         int interval_steps)
    : link_m_(link_m),
      coverage_(coverage),
      interval_steps_(std::max(1, interval_steps)),
      overlap_(overlap),
      radius_m_(body_radius_m) {
  if (overlap_) {
    grid_ = make_grid(arena, resolution_m);
    grid_.log_odds.clear();  // (its geometry is all this tracker uses)
    grid_.visited.clear();
    words_ = (grid_.width + 63) / 64;
    any_.assign(static_cast<size_t>(words_) * grid_.height, 0);
  }
}

void FieldMetricsTracker::mark(int robot, const Pose2& p) {
  SWARM_ASSERT(robot >= 0 && robot < static_cast<int>(own_.size()), "no such robot");
  std::vector<uint64_t>& own = own_[robot];
  const double inv = 1.0 / grid_.resolution_m;
  const double cx = (p.x_m - grid_.origin_x_m) * inv - 0.5,
               cy = (p.y_m - grid_.origin_y_m) * inv - 0.5;
  const double r = radius_m_ * inv;
  const int j0 = std::max(0, static_cast<int>(std::ceil(cy - r)));
  const int j1 = std::min(grid_.height - 1, static_cast<int>(std::floor(cy + r)));
  for (int j = j0; j <= j1; ++j) {
    const double dy = j - cy, h2 = r * r - dy * dy;
    if (h2 < 0.0) continue;
    const double h = std::sqrt(h2);
    const int i0 = std::max(0, static_cast<int>(std::ceil(cx - h)));
    const int i1 = std::min(grid_.width - 1, static_cast<int>(std::floor(cx + h)));
    for (int i = i0; i <= i1; ++i) {
      const size_t w = static_cast<size_t>(j) * words_ + (i >> 6);
      const uint64_t bit = uint64_t{1} << (i & 63);
      if (own[w] & bit) continue;
      own[w] |= bit;
      ++own_cells_;
      if (!(any_[w] & bit)) {
        any_[w] |= bit;
        ++any_cells_;
      }
    }
  }
}

void FieldMetricsTracker::on_step(const Simulation& sim) {
  const std::vector<Pose2>& poses = sim.poses();
  if (overlap_) {
    if (own_.size() != poses.size())
      own_.assign(poses.size(), std::vector<uint64_t>(any_.size(), 0));
    for (size_t i = 0; i < poses.size(); ++i) mark(static_cast<int>(i), poses[i]);
  }
  if (++steps_ % interval_steps_ != 0) return;
  m_.lcn_final_m2 = largest_covering_network_m2(poses, link_m_);
  lcn_sum_ += m_.lcn_final_m2;
  ++lcn_samples_;
  if (coverage_) {
    const double c = coverage_->last_coverage();
    if (m_.t50_s < 0.0 && c >= 0.5) m_.t50_s = sim.time_s();
    if (m_.t90_s < 0.0 && c >= 0.9) m_.t90_s = sim.time_s();
  }
}

FieldMetrics FieldMetricsTracker::result() const {
  FieldMetrics m = m_;
  m.lcn_mean_m2 = lcn_samples_ ? lcn_sum_ / lcn_samples_ : 0.0;
  m.overlap_rate = any_cells_ ? static_cast<double>(own_cells_) / any_cells_ - 1.0 : 0.0;
  return m;
}

}  // namespace swarm

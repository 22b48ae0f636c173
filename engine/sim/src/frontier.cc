#include "frontier.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>

#include "swarm/mapping.h"

namespace swarm {

namespace {
constexpr uint8_t kUnknown = 0, kFree = 1, kOccupied = 2;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kUnknownCost = 2.0;
const Vec2 kNoGoal{std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::quiet_NaN()};

// A goal in the controller's 32 bits of the R&B payload (above the layer's): x and y from the
// map's corner in centimetres + 1, 16 bits each; 0 is no goal. (Goals are planning-cell centres:
// a centimetre is well below the claim radius.)
constexpr double kGoalUnit_m = 0.01;
uint64_t encode_goal(Vec2 g, const OccupancyGrid& map) {
  if (!std::isfinite(g.x) || !std::isfinite(g.y)) return 0;
  auto q = [](double d) {
    return static_cast<uint64_t>(std::clamp(std::lround(d / kGoalUnit_m), 0L, 65534L) + 1);
  };
  return ((q(g.x - map.origin_x_m) << 16) | q(g.y - map.origin_y_m)) << 32;
}
Vec2 decode_goal(uint64_t payload, const OccupancyGrid& map) {
  const uint64_t code = payload >> 32;
  if (code == 0) return kNoGoal;
  return {map.origin_x_m + (static_cast<double>(code >> 16) - 1.0) * kGoalUnit_m,
          map.origin_y_m + (static_cast<double>(code & 0xFFFF) - 1.0) * kGoalUnit_m};
}
}  // namespace

// One robot's planning state: the grid it last planned on, its goal and its path.
struct FrontierController::Planner {
  // the planning grid
  double ox = 0, oy = 0, cell = 0.05;
  int nx = 0, ny = 0, k = 5;  // k x k map cells per planning cell
  std::vector<uint8_t> state, traversable;
  std::vector<double> dist;
  std::vector<int> parent;
  std::vector<int> cluster_of;
  // the goal
  bool has_goal = false, holding = false;
  bool shared = false;  // every frontier was claimed: it took one a team-mate goes for too
  Vec2 goal = kNoGoal;
  std::vector<Vec2> path;
  size_t next = 0;
  int steps_since_plan = 0, steps_without_progress = 0;
  double best_distance = kInf;
  std::vector<Vec2> blacklist;
  // the team-mates as their R&B messages told: where each was (in this robot's believed frame)
  // and the goal it announced, when last heard
  struct Mate {
    int64_t heard_step = -1;  // -1: never heard
    Vec2 at{0.0, 0.0};
    Vec2 goal = kNoGoal;
  };
  std::vector<Mate> mates;
  uint64_t payload = 0;  // this robot's announced goal, as broadcast() sends it

  int index(int x, int y) const { return y * nx + x; }
  Vec2 centre(int c) const { return {ox + (c % nx + 0.5) * cell, oy + (c / nx + 0.5) * cell}; }
  int cell_of(Vec2 p) const {
    const int x = std::clamp(static_cast<int>(std::floor((p.x - ox) / cell)), 0, nx - 1);
    const int y = std::clamp(static_cast<int>(std::floor((p.y - oy) / cell)), 0, ny - 1);
    return index(x, y);
  }

  // A planning cell's state from the map as it stands: occupied where any map cell is, free
  // where at least a third of its map cells are known free, else unknown
  uint8_t read_cell(const SharedMapper& map, int cx, int cy) const {
    const OccupancyGrid& g = map.geometry();
    int free = 0, cells = 0;
    bool occupied = false;
    const int i_end = std::min(g.width, cx * k + k);
    for (int j = cy * k; j < std::min(g.height, cy * k + k); ++j) {
      const int16_t* row = map.log_odds_row(j);  // (i stays in [0, width): checked per row)
      for (int i = cx * k; i < i_end; ++i) {
        const int l = row[i];
        occupied = occupied || l > 0;
        free += l < 0;
        ++cells;
      }
    }
    return occupied ? kOccupied : 3 * free >= cells ? kFree : kUnknown;
  }

  // Whether the goal cell is still a frontier (free, an unknown 4-neighbour), read from the map
  // around it only.
  bool still_frontier(const SharedMapper& map) const {
    const int c = cell_of(goal), x = c % nx, y = c / nx;
    const uint8_t here = read_cell(map, x, y);
    if (here == kUnknown) return true;  // a goal past the frontier, not yet seen
    if (here == kOccupied) return false;
    const int dx[] = {1, -1, 0, 0}, dy[] = {0, 0, 1, -1};
    for (int d = 0; d < 4; ++d) {
      const int a = x + dx[d], b = y + dy[d];
      if (a >= 0 && b >= 0 && a < nx && b < ny && read_cell(map, a, b) == kUnknown) return true;
    }
    return false;
  }

  void read_map(const SharedMapper& map, double cell_m) {
    const OccupancyGrid& g = map.geometry();
    k = std::max(1, static_cast<int>(std::lround(cell_m / g.resolution_m)));
    cell = k * g.resolution_m;
    ox = g.origin_x_m;
    oy = g.origin_y_m;
    nx = (g.width + k - 1) / k;
    ny = (g.height + k - 1) / k;
    state.assign(static_cast<size_t>(nx) * ny, kUnknown);
    for (int cy = 0; cy < ny; ++cy)
      for (int cx = 0; cx < nx; ++cx) state[index(cx, cy)] = read_cell(map, cx, cy);
    // inflated by one cell (more than the robot's radius): a free cell beside an occupied one
    // is not traversable
    traversable.assign(state.size(), 0);
    for (int cy = 0; cy < ny; ++cy)
      for (int cx = 0; cx < nx; ++cx) {
        if (state[index(cx, cy)] == kOccupied) continue;
        bool clear = true;
        for (int dy = -1; dy <= 1 && clear; ++dy)
          for (int dx = -1; dx <= 1 && clear; ++dx) {
            const int x = cx + dx, y = cy + dy;
            clear = x >= 0 && y >= 0 && x < nx && y < ny && state[index(x, y)] != kOccupied;
          }
        traversable[index(cx, cy)] = clear;
      }
  }

  // Dijkstra from `start` over traversable cells, unknown ones at kUnknownCost times the cost
  // (as move_base plans with allow_unknown); free cells beside them get a distance too (a goal
  // beside a wall), but are not expanded.
  void search(int start) {
    dist.assign(state.size(), kInf);
    parent.assign(state.size(), -1);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
    dist[start] = 0.0;
    open.push({0.0, start});
    while (!open.empty()) {
      const auto [d, c] = open.top();
      open.pop();
      if (d > dist[c]) continue;
      if (c != start && !traversable[c]) continue;
      const int cx = c % nx, cy = c / nx;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0) continue;
          const int x = cx + dx, y = cy + dy;
          if (x < 0 || y < 0 || x >= nx || y >= ny) continue;
          const int n = index(x, y);
          if (state[n] == kOccupied || (state[n] == kUnknown && !traversable[n])) continue;
          // no corner cutting: a diagonal step needs both cells beside it traversable
          if (dx != 0 && dy != 0 &&
              (!traversable[index(cx + dx, cy)] || !traversable[index(cx, cy + dy)]))
            continue;
          const double step = (dx != 0 && dy != 0 ? std::sqrt(2.0) : 1.0) * cell;
          const double nd = d + step * (state[n] == kUnknown ? kUnknownCost : 1.0);
          if (nd < dist[n]) {
            dist[n] = nd;
            parent[n] = c;
            open.push({nd, n});
          }
        }
    }
  }

  // Line of sight on the planning grid: no occupied cell on the segment (sampled at a third of
  // a cell).
  bool clear_line(Vec2 a, Vec2 b) const {
    const double len = length(b - a);
    const int steps = std::max(1, static_cast<int>(std::ceil(3.0 * len / cell)));
    for (int s = 0; s <= steps; ++s)
      if (state[cell_of(a + (b - a) * (static_cast<double>(s) / steps))] == kOccupied) return false;
    return true;
  }

  // From frontier cell c, up to `cells` cells on into the unknown its unknown 4-neighbours face,
  // as far as cells stay traversable and reached by the search.
  int into_unknown(int c, int cells) const {
    const int x = c % nx, y = c / nx;
    int ux = 0, uy = 0;
    const int dx[] = {1, -1, 0, 0}, dy[] = {0, 0, 1, -1};
    for (int d = 0; d < 4; ++d) {
      const int a = x + dx[d], b = y + dy[d];
      if (a >= 0 && b >= 0 && a < nx && b < ny && state[index(a, b)] == kUnknown) {
        ux += dx[d];
        uy += dy[d];
      }
    }
    if (ux == 0 && uy == 0) return c;
    const double n = std::hypot(ux, uy);
    int out = c;
    for (int s = 1; s <= cells; ++s) {
      const int a = x + static_cast<int>(std::lround(s * ux / n));
      const int b = y + static_cast<int>(std::lround(s * uy / n));
      if (a < 0 || b < 0 || a >= nx || b >= ny) break;
      const int e = index(a, b);
      if (!traversable[e] || dist[e] == kInf) break;
      out = e;
    }
    return out;
  }

  void take_path(int target) {
    path.clear();
    for (int c = target; c >= 0; c = parent[c]) path.push_back(centre(c));
    std::reverse(path.begin(), path.end());
    next = 0;
    goal = path.back();
    has_goal = true;
    holding = false;
  }
};

FrontierController::FrontierController(const EpuckParams& epuck, double rab_range_m,
                                       double control_period_s, FrontierParams params)
    : epuck_(epuck),
      range_m_(rab_range_m),
      dt_s_(control_period_s),
      p_(params),
      avoid_(epuck, params.avoid),
      planner_(ValuePtr<Planner>(std::make_unique<Planner>())) {}

FrontierController::FrontierController(const FrontierController&) = default;

FrontierController::~FrontierController() = default;

std::unique_ptr<Controller> FrontierController::clone() const {
  return std::make_unique<FrontierController>(*this);
}

uint64_t FrontierController::broadcast() const {
  return planner_->payload;
}

WheelCommand FrontierController::act(const SensorFrame& f) {
  const SwarmView* v = f.swarm;
  // without the shared map (a trial that builds none) there is nothing to plan on
  if (!v || !v->map) return avoid_.act(f);
  Planner& pl = *planner_;
  const OccupancyGrid& geometry = v->map->geometry();
  const Pose2& pose = f.pose;
  const Vec2 at = pose.position();
  // what this step's messages tell of the team-mates: where they are, what they go for
  for (const RabMessage& m : f.rab) {
    if (m.sender >= static_cast<int>(pl.mates.size())) pl.mates.resize(m.sender + 1);
    Planner::Mate& mate = pl.mates[m.sender];
    mate.heard_step = f.step;
    const double a = pose.yaw_rad + m.bearing_rad;
    mate.at = at + Vec2{std::cos(a), std::sin(a)} * m.range_m;
    mate.goal = decode_goal(m.payload, geometry);
  }
  const int memory_steps = std::max(1, static_cast<int>(std::lround(p_.memory_s / dt_s_)));
  auto fresh = [&](const Planner::Mate& m) {
    return m.heard_step >= 0 && f.step - m.heard_step <= memory_steps;
  };
  const int replan_steps = std::max(1, static_cast<int>(std::lround(p_.replan_s / dt_s_)));
  const int stuck_steps = std::max(1, static_cast<int>(std::lround(p_.stuck_s / dt_s_)));

  bool replan = !pl.has_goal || ++pl.steps_since_plan >= replan_steps;
  // two robots that chose one frontier before either heard the other's choice: the lower index
  // keeps it, the other chooses again
  if (pl.has_goal && !pl.holding && !pl.shared)
    for (int j = 0; j < std::min(f.robot, static_cast<int>(pl.mates.size())); ++j) {
      const Planner::Mate& m = pl.mates[j];
      if (m.heard_step == f.step && std::isfinite(m.goal.x) &&
          length(m.goal - pl.goal) < p_.claim_radius_m)
        replan = true;
    }
  if (pl.has_goal && !pl.holding) {
    const double d = length(pl.goal - at);
    if (d < p_.goal_reached_m) replan = true;
    // gone: its unknown neighbours were seen meanwhile (checked every half second)
    if (pl.steps_since_plan % 5 == 0 && !pl.still_frontier(*v->map)) replan = true;
    if (d < pl.best_distance - 0.02) {
      pl.best_distance = d;
      pl.steps_without_progress = 0;
    } else if (++pl.steps_without_progress >= stuck_steps) {
      pl.blacklist.push_back(pl.goal);  // not getting there: leave it to the others
      replan = true;
    }
  }
  if (replan) {
    pl.steps_since_plan = 0;
    pl.steps_without_progress = 0;
    pl.best_distance = kInf;
    pl.has_goal = pl.holding = false;
    pl.read_map(*v->map, p_.cell_m);
    const int start = pl.cell_of(at);
    pl.search(start);
    const double link = p_.link_fraction * range_m_;
    // within range of a team-mate where it is now, in line of sight on the planning grid (its
    // announced goal would let a chain drift apart: tried, connected 0.49 against 0.70)
    auto linked = [&](Vec2 g, double within) {
      for (const Planner::Mate& m : pl.mates)
        if (fresh(m) && length(m.at - g) <= within && pl.clear_line(m.at, g)) return true;
      return false;
    };
    bool others_moving = false;
    for (const Planner::Mate& m : pl.mates)
      others_moving = others_moving || (fresh(m) && std::isfinite(m.goal.x));
    // when every robot holds, the first one leads (else the swarm would wait for ever)
    const bool lead = p_.keep_connected && !others_moving && f.robot == 0;
    int best_claimed = -1;
    double best_claimed_cost = kInf;
    // the frontier clusters and their goals
    const size_t cells = pl.state.size();
    pl.cluster_of.assign(cells, -1);
    std::vector<int> members;
    std::vector<std::pair<double, int>> order;
    double best_cost = kInf;
    int best = -1;
    for (size_t c0 = 0; c0 < cells; ++c0) {
      auto frontier = [&](int c) {
        if (pl.state[c] != kFree) return false;
        const int x = c % pl.nx, y = c / pl.nx;
        return (x > 0 && pl.state[c - 1] == kUnknown) ||
               (x + 1 < pl.nx && pl.state[c + 1] == kUnknown) ||
               (y > 0 && pl.state[c - pl.nx] == kUnknown) ||
               (y + 1 < pl.ny && pl.state[c + pl.nx] == kUnknown);
      };
      if (pl.cluster_of[c0] >= 0 || !frontier(static_cast<int>(c0))) continue;
      // one cluster, 8-connected
      members.clear();
      members.push_back(static_cast<int>(c0));
      pl.cluster_of[c0] = static_cast<int>(c0);
      for (size_t q = 0; q < members.size(); ++q) {
        const int c = members[q], x = c % pl.nx, y = c / pl.nx;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if (nx < 0 || ny < 0 || nx >= pl.nx || ny >= pl.ny) continue;
            const int n = pl.index(nx, ny);
            if (pl.cluster_of[n] >= 0 || !frontier(n)) continue;
            pl.cluster_of[n] = static_cast<int>(c0);
            members.push_back(n);
          }
      }
      if (static_cast<int>(members.size()) < p_.min_frontier_cells) continue;
      Vec2 centroid{0, 0};
      for (int c : members) centroid = centroid + pl.centre(c);
      centroid = centroid * (1.0 / members.size());
      // the cluster's goal: its reachable cell nearest the centroid that no team-mate has
      // claimed (a long frontier offers several), moved on into the unknown it faces (the IR
      // sees 7 cm, so floor is explored by driving over it)
      order.clear();
      for (int c : members)
        if (pl.dist[c] < kInf) order.push_back({length(pl.centre(c) - centroid), c});
      std::sort(order.begin(), order.end());
      const double cost0 = -p_.gain_per_cell_m * members.size();
      for (const auto& [off, c] : order) {
        const int target = pl.into_unknown(c, p_.goal_beyond_cells);
        const Vec2 g = pl.centre(target);
        bool banned = false;
        for (const Vec2& b : pl.blacklist) banned = banned || length(b - g) < 2 * pl.cell;
        if (banned) continue;
        if (p_.keep_connected && !lead && !linked(g, link)) continue;
        bool taken = false;
        for (const Planner::Mate& m : pl.mates)
          taken = taken ||
                  (fresh(m) && std::isfinite(m.goal.x) && length(m.goal - g) < p_.claim_radius_m);
        const double cost = pl.dist[target] + cost0;
        if (taken) {
          if (cost < best_claimed_cost) {
            best_claimed_cost = cost;
            best_claimed = target;
          }
          continue;
        }
        if (cost < best_cost) {
          best_cost = cost;
          best = target;
        }
        break;  // (the cluster's first unclaimed goal)
      }
    }
    // every frontier claimed: share one rather than stand idle
    pl.shared = best < 0 && best_claimed >= 0;
    if (best < 0) best = best_claimed;
    if (best >= 0) {
      pl.take_path(best);
    } else if (p_.keep_connected && !linked(at, range_m_)) {
      // cut off: back toward the nearest team-mate it can reach
      // (where each was last heard, however long ago)
      int mate = -1;
      double nearest = kInf;
      for (const Planner::Mate& m : pl.mates) {
        if (m.heard_step < 0) continue;
        const int c = pl.cell_of(m.at);
        if (pl.dist[c] < nearest) {
          nearest = pl.dist[c];
          mate = c;
        }
      }
      if (mate >= 0) pl.take_path(mate);
    } else if (p_.keep_connected) {
      pl.holding = true;  // a relay for the others
    }
  }
  // announced with the next messages (the team-mates hear it next step)
  pl.payload = encode_goal(pl.has_goal && !pl.holding ? pl.goal : kNoGoal, geometry);
  if (pl.holding) return {0.0, 0.0};
  if (!pl.has_goal) return avoid_.act(f);  // nothing left to reach: wander
  return follow(f, pose);
}

WheelCommand FrontierController::follow(const SensorFrame& f, const Pose2& pose) {
  // IR avoidance first (the Braitenberg baseline's, which keeps its turn state)
  const WheelCommand avoid = avoid_.act(f);
  const auto& ir = f.ir_raw;
  if (front_raw(ir) > p_.avoid.turn_threshold_raw) return avoid;
  Planner& pl = *planner_;
  const Vec2 at = pose.position();
  // pure pursuit: the first path point at least the look-ahead away
  while (pl.next + 1 < pl.path.size() && length(pl.path[pl.next] - at) < p_.lookahead_m) ++pl.next;
  const Vec2 d = pl.path[pl.next] - at;
  const double bearing = std::remainder(std::atan2(d.y, d.x) - pose.yaw_rad, 2.0 * kPi);
  const double max = epuck_.max_wheel_speed_rad_s;
  if (std::abs(bearing) > kPi / 2) {  // behind: turn in place toward it
    const double w = 0.6 * max * (bearing > 0 ? 1.0 : -1.0);
    return {-w, w};
  }
  const double dist = std::max(length(d), 1e-3);
  const double v = p_.speed_fraction * epuck_.max_speed_m_s();
  const double omega = v * 2.0 * std::sin(bearing) / dist;  // curvature 2 sin(a) / L
  double l = (v - 0.5 * omega * epuck_.axle_length_m) / epuck_.wheel_radius_m;
  double r = (v + 0.5 * omega * epuck_.axle_length_m) / epuck_.wheel_radius_m;
  const double scale = std::max({1.0, std::abs(l) / max, std::abs(r) / max});
  return {l / scale, r / scale};
}

Vec2 announced_goal(uint64_t payload, const OccupancyGrid& map) {
  return decode_goal(payload, map);
}

ControllerFactory frontier_controllers(const EpuckParams& epuck, double rab_range_m,
                                       double control_period_s, bool keep_connected) {
  FrontierParams p;
  p.keep_connected = keep_connected;
  return [=](int, uint64_t) {
    return std::make_unique<FrontierController>(epuck, rab_range_m, control_period_s, p);
  };
}

}  // namespace swarm

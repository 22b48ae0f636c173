#include "swarm/controller.h"

#include <algorithm>
#include <cmath>

#include "differential_drive.h"
#include "swarm/base.h"
#include "swarm/simulation.h"

namespace swarm {

namespace {
constexpr EnumName<ConnectivityMode> kModeNames[] = {{ConnectivityMode::kNone, "none"},
                                                     {ConnectivityMode::kTether, "tether"},
                                                     {ConnectivityMode::kKNearest, "k_nearest"}};

// The layer's 32 bits of the payload (kLayerPayloadBits: the inner controller's own go above):
// bits 0-7 the root's counter, 8-15 the hops to the root + 1 (0: no tree data, what a robot
// sends before its first step), 16-31 the parent + 1 (0: none).
uint32_t pack(uint8_t counter, int hops, int parent) {
  return static_cast<uint32_t>(counter) | (static_cast<uint32_t>((hops + 1) & 0xFF) << 8) |
         (static_cast<uint32_t>((parent + 1) & 0xFFFF) << 16);
}
uint32_t layer_bits(uint64_t payload) {
  return static_cast<uint32_t>(payload & kLayerPayloadBits);
}
// (of a whole payload: each reads the layer's bits only)
uint8_t counter_of(uint64_t payload) {
  return static_cast<uint8_t>(layer_bits(payload) & 0xFF);
}
int hops_of(uint64_t payload) {  // -1: no tree data
  return static_cast<int>((layer_bits(payload) >> 8) & 0xFF) - 1;
}
int parent_of(uint64_t payload) {
  return static_cast<int>(layer_bits(payload) >> 16) - 1;
}
// how much newer counter a is than b (mod 256)
int newer(uint8_t a, uint8_t b) {
  return static_cast<int8_t>(static_cast<uint8_t>(a - b));
}

}  // namespace

const char* connectivity_mode_name(ConnectivityMode m) {
  return name_of(kModeNames, m);
}

bool parse_connectivity_mode(const std::string& name, ConnectivityMode& out) {
  return value_of(kModeNames, name, out);
}

Problems validate(const ConnectivityParams& p) {
  using P = ConnectivityParams;
  Problems out;
  check_in(out, "safe_fraction", p.safe_fraction, P::kSafeFractionRange);
  check_in(out, "gain_per_s", p.gain_per_s, P::kGainRange);
  check_in(out, "memory_s", p.memory_s, P::kMemoryRange);
  check_in(out, "stale_s", p.stale_s, P::kStaleRange);
  check_in(out, "retrace_s", p.retrace_s, P::kRetraceRange);
  check_in(out, "search_s", p.search_s, P::kSearchRange);
  check_in(out, "overshoot_s", p.overshoot_s, P::kOvershootRange);
  check_in(out, "turn_gain", p.turn_gain, P::kTurnGainRange);
  return out;
}

ConnectivitySteps connectivity_steps(const ConnectivityParams& p, double control_period_s) {
  auto steps = [&](double s) { return static_cast<int64_t>(std::llround(s / control_period_s)); };
  return {steps(p.memory_s), std::max<int64_t>(1, steps(p.stale_s)), steps(p.retrace_s),
          steps(p.search_s), steps(p.overshoot_s)};
}

ConnectivityLayer::ConnectivityLayer(std::unique_ptr<Controller> inner,
                                     const ConnectivityParams& params, const EpuckParams& epuck,
                                     double rab_range_m, double control_period_s)
    : inner_(std::move(inner)),
      p_(params),
      epuck_(epuck),
      range_m_(rab_range_m),
      dt_s_(control_period_s),
      durations_(connectivity_steps(params, control_period_s)),
      avoid_(epuck),
      path_(static_cast<size_t>(durations_.retrace)) {}

std::unique_ptr<Controller> ConnectivityLayer::clone() const {
  return std::make_unique<ConnectivityLayer>(*this);
}

uint64_t ConnectivityLayer::broadcast() const {
  const uint64_t own = p_.mode == ConnectivityMode::kTether ? pack(counter_, hops_, parent_) : 0;
  return (inner_->broadcast() & ~kLayerPayloadBits) | own;  // (the inner controller's above)
}

void ConnectivityLayer::remember(const SensorFrame& f) {
  for (const RabMessage& m : f.rab) {
    if (m.sender >= static_cast<int>(mates_.size())) mates_.resize(m.sender + 1);
    Mate& mate = mates_[m.sender];
    mate.heard_step = f.step;
    mate.x_m = m.range_m * std::cos(m.bearing_rad);
    mate.y_m = m.range_m * std::sin(m.bearing_rad);
    mate.payload = layer_bits(m.payload);
  }
}

bool ConnectivityLayer::known(int j, int64_t step) const {
  return j >= 0 && j < static_cast<int>(mates_.size()) && mates_[j].heard_step >= 0 &&
         step - mates_[j].heard_step <= durations_.memory;
}

bool ConnectivityLayer::tether_links(const SensorFrame& f, int robots) {
  const int me = f.robot;
  if (me == 0) {  // the root: its counter advances every step
    ++counter_;
    hops_ = 0;
    parent_ = -1;
  } else {
    // the parent: of the team-mates heard now, the freshest counter, then the fewest hops, then
    // the present parent, then the nearest; once cut off (lost), any that is not
    const bool lost = hops_ == kLostHops;
    const RabMessage* best = nullptr;
    auto better = [&](const RabMessage& a, const RabMessage& b) {
      const int da = newer(counter_of(a.payload), counter_of(b.payload));
      if (da != 0) return da > 0;
      if (hops_of(a.payload) != hops_of(b.payload)) return hops_of(a.payload) < hops_of(b.payload);
      if ((a.sender == parent_) != (b.sender == parent_)) return a.sender == parent_;
      return a.range_m < b.range_m;
    };
    for (const RabMessage& m : f.rab) {
      const int hops = hops_of(m.payload);
      if (hops < 0 || hops >= kLostHops - 1 || parent_of(m.payload) == me) continue;
      if (!lost && newer(counter_of(m.payload), counter_) < 0) continue;
      if (!best || better(m, *best)) best = &m;
    }
    if (best && (lost || newer(counter_of(best->payload), counter_) > 0)) {
      counter_ = counter_of(best->payload);
      stale_ = 0;
      parent_ = best->sender;
      hops_ = hops_of(best->payload) + 1;
    } else {
      if (best) {  // as fresh as ours: a parent that is still heard, or an equal one
        if (!known(parent_, f.step) || parent_ == best->sender) {
          parent_ = best->sender;
          hops_ = hops_of(best->payload) + 1;
        }
      }
      if (++stale_ > durations_.stale) {
        hops_ = kLostHops;
        parent_ = -1;
      }
    }
  }
  links_.clear();
  auto link = [&](int j) {
    const Mate& m = mates_[j];
    links_.push_back({j, std::hypot(m.x_m, m.y_m), std::atan2(m.y_m, m.x_m)});
  };
  const bool has_parent = known(parent_, f.step);
  if (has_parent) link(parent_);
  for (int j = 0; j < std::min(robots, static_cast<int>(mates_.size())); ++j)
    if (j != parent_ && known(j, f.step) && parent_of(mates_[j].payload) == me &&
        hops_of(mates_[j].payload) >= 0 && hops_of(mates_[j].payload) < kLostHops)
      link(j);
  // joined: with a parent (the root: with any child)
  return me == 0 ? !links_.empty() : has_parent && hops_ != kLostHops;
}

bool ConnectivityLayer::nearest_links(const SensorFrame& f, int robots) {
  links_.clear();
  for (int j = 0; j < std::min(robots, static_cast<int>(mates_.size())); ++j)
    if (j != f.robot && known(j, f.step)) {
      const Mate& m = mates_[j];
      links_.push_back({j, std::hypot(m.x_m, m.y_m), std::atan2(m.y_m, m.x_m)});
    }
  // nearest first, ties by index: an order any port can repeat (the projections and the way
  // back depend on it)
  std::sort(links_.begin(), links_.end(), [](const Link& a, const Link& b) {
    return a.range_m != b.range_m ? a.range_m < b.range_m : a.mate < b.mate;
  });
  const size_t k = static_cast<size_t>(robots / 2);  // = ceil((n - 1) / 2)
  if (links_.size() > k) links_.resize(k);
  return !links_.empty();
}

WheelCommand ConnectivityLayer::filter(const WheelCommand& want, const SensorFrame& f) const {
  const double rw = epuck_.wheel_radius_m, axle = epuck_.axle_length_m;
  const double v_max = rw * epuck_.max_wheel_speed_rad_s;
  const BodyVelocity asked_body = body_velocity(want, epuck_);
  const double v = asked_body.forward_m_s, w = asked_body.yaw_rate_rad_s;
  const double safe = p_.safe_fraction * range_m_;
  // The velocity the controller asks for, (v, 0) in the robot's frame, moved as little as it
  // can into the links' half-planes u . e >= -budget (its own radial speed away from a
  // team-mate at most its share of the barrier's budget): cyclic projections, which also give a
  // compromise when the swarm is overstretched and no velocity satisfies every link.
  const Vec2 asked{v, 0.0};
  Vec2 u = asked;
  for (int pass = 0; pass < 8; ++pass) {
    bool moved = false;
    for (const Link& l : links_) {
      const Vec2 e{std::cos(l.bearing_rad), std::sin(l.bearing_rad)};
      const double budget = p_.gain_per_s * (safe - l.range_m) / 2.0;
      const double slack = dot(u, e) + budget;
      if (slack < 0.0) {
        u = u - e * slack;
        moved = true;
      }
    }
    if (!moved) break;
  }
  const double speed = length(u);
  if (speed > v_max) u = u * (v_max / speed);
  const double correction = length(u - asked);
  if (correction <= 1e-9) return want;
  // a unicycle follows u: its forward part now, and turns toward it (its back toward it when
  // backing), taking the turn over from the controller as the correction grows
  double v_out = u.x;
  const double heading = std::atan2(u.y, u.x);
  const double aim = u.x >= 0.0 ? heading : wrap_angle(heading - kPi);
  const double w_max = 2.0 * v_max / axle;
  const double share = std::clamp(correction / (0.25 * v_max), 0.0, 1.0);
  const double w_out = (1.0 - share) * w + share * std::clamp(p_.turn_gain * aim, -w_max, w_max);
  // never drive into an obstacle faster than the controller chose to
  const double threshold = BraitenbergParams{}.turn_threshold_raw;
  const double front = front_raw(f.ir_raw);
  const double back = std::max(f.ir_raw[3], f.ir_raw[4]);
  if (v_out > std::max(v, 0.0) && front > threshold) v_out = std::max(v, 0.0);
  if (v_out < std::min(v, 0.0) && back > threshold) v_out = std::min(v, 0.0);
  double l = (v_out - w_out * axle / 2.0) / rw, r = (v_out + w_out * axle / 2.0) / rw;
  const double peak = std::max(std::abs(l), std::abs(r));
  if (peak > epuck_.max_wheel_speed_rad_s) {
    l *= epuck_.max_wheel_speed_rad_s / peak;
    r *= epuck_.max_wheel_speed_rad_s / peak;
  }
  return {l, r};
}

WheelCommand ConnectivityLayer::regroup(const SensorFrame& f) {
  if (path_size_ > 0) {  // back along the path: the last command first, reversed
    path_head_ = (path_head_ + path_.size() - 1) % path_.size();
    --path_size_;
    const WheelCommand& c = path_[path_head_];
    return {-c.left_rad_s, -c.right_rad_s};
  }
  WheelCommand out = avoid_.act(f);
  if (!heard_ever_ || front_raw(f.ir_raw) > BraitenbergParams{}.turn_threshold_raw) return out;
  // steer toward where the swarm was last heard
  const double bearing = std::atan2(last_swarm_.y, last_swarm_.x);
  const double max = epuck_.max_wheel_speed_rad_s;
  const double turn = std::clamp(bearing / (kPi / 2), -1.0, 1.0) * 0.8 * max;
  const double forward = 0.5 * max * std::max(0.0, std::cos(bearing));
  return {forward - turn / 2.0, forward + turn / 2.0};
}

void ConnectivityLayer::moved(const WheelCommand& c) {
  const BodyVelocity b = body_velocity(c, epuck_);
  const double ds = b.forward_m_s * dt_s_, dth = b.yaw_rate_rad_s * dt_s_;
  const double cs = std::cos(dth), sn = std::sin(dth);
  auto carry = [&](double& x, double& y) {
    const double px = x - ds, py = y;
    x = cs * px + sn * py;
    y = -sn * px + cs * py;
  };
  for (Mate& m : mates_)
    if (m.heard_step >= 0) carry(m.x_m, m.y_m);
  carry(last_swarm_.x, last_swarm_.y);
}

void ConnectivityLayer::track_missing(int64_t step) {
  // a needed team-mate that has fallen silent stays missed for durations_.search, or until heard
  missing_.erase(std::remove_if(missing_.begin(), missing_.end(),
                                [&](const std::pair<int, int64_t>& m) {
                                  return known(m.first, step) ||
                                         step - m.second > durations_.search;
                                }),
                 missing_.end());
  for (int j : needed_)
    if (!known(j, step) &&
        std::none_of(missing_.begin(), missing_.end(), [&](auto& m) { return m.first == j; }))
      missing_.push_back({j, step});
  needed_.clear();
  for (const Link& l : links_) needed_.push_back(l.mate);
}

WheelCommand ConnectivityLayer::act(const SensorFrame& f) {
  const WheelCommand want = inner_->act(f);
  ++steps_;
  const int robots = f.swarm ? f.swarm->robots : 0;
  if (p_.mode == ConnectivityMode::kNone || robots < 2) return want;
  remember(f);
  const bool joined =
      p_.mode == ConnectivityMode::kTether ? tether_links(f, robots) : nearest_links(f, robots);
  track_missing(f.step);
  WheelCommand out = want;
  // back on in: go on backing a little, so that the robot is well inside the line of sight
  // before its controller takes it out the way it came
  if (joined && missing_.empty() && backing_) {
    backing_ = false;
    overshoot_ = static_cast<int>(durations_.overshoot);
  }
  if (joined && missing_.empty() && overshoot_ > 0 && path_size_ > 0) {
    --overshoot_;
    out = regroup(f);
  } else if (joined && missing_.empty()) {
    overshoot_ = 0;
    out = filter(want, f);
    if (!path_.empty()) {  // remember the way back
      path_[path_head_] = out;
      path_head_ = (path_head_ + 1) % path_.size();
      path_size_ = std::min(path_size_ + 1, path_.size());
    }
    // where the swarm is: the first needed link
    last_swarm_ = {links_[0].range_m * std::cos(links_[0].bearing_rad),
                   links_[0].range_m * std::sin(links_[0].bearing_rad)};
    heard_ever_ = true;
  } else if (heard_ever_) {
    // lost the swarm, or a team-mate it was keeping: back the way it came
    out = regroup(f);
    backing_ = true;
  }  // (never joined yet, at the start: the controller drives until the tree has formed)
  if (!(out == want)) ++interventions_;
  moved(out);
  return out;
}

ControllerFactory with_connectivity(ControllerFactory inner, const ConnectivityParams& params,
                                    const EpuckParams& epuck, double rab_range_m,
                                    double control_period_s) {
  if (params.mode == ConnectivityMode::kNone || !inner) return inner;
  return [=](int robot, uint64_t seed) -> std::unique_ptr<Controller> {
    auto c = inner(robot, seed);
    if (!c) return nullptr;
    return std::make_unique<ConnectivityLayer>(std::move(c), params, epuck, rab_range_m,
                                               control_period_s);
  };
}

double connectivity_intervention_share(const Simulation& sim) {
  int64_t steps = 0, changed = 0;
  for (int i = 0; i < sim.num_robots(); ++i)
    if (auto* layer = dynamic_cast<const ConnectivityLayer*>(&sim.controller(i))) {
      steps += layer->steps();
      changed += layer->interventions();
    }
  return steps > 0 ? static_cast<double>(changed) / static_cast<double>(steps) : 0.0;
}

}  // namespace swarm

#include "swarm/simulation.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "int_rounding.h"
#include "simulation_internals.h"
#include "swarm/arena.h"
#include "swarm/base.h"

namespace swarm {

// ---------------------------------------------------------------------------------------------
// The tick. Everything a control step does, in order.

namespace {
// a centre outside the walls means the physics failed; the trial is not to be trusted
bool escaped(const Pose2& p, const ArenaSpec& a) {
  return !std::isfinite(p.x_m) || !std::isfinite(p.y_m) || p.x_m < a.x_min_m || p.x_m > a.x_max_m ||
         p.y_m < a.y_min_m || p.y_m > a.y_max_m;
}
}  // namespace

void Simulation::step() {
  tick(nullptr, nullptr);
}

void Simulation::step_with(const FrameEdit& inputs, const ExternalPhysics& physics) {
  SWARM_ASSERT(static_cast<bool>(physics), "step_with needs a physics");
  tick(&inputs, &physics);
}

// The tick order, written once for step() and step_with().
void Simulation::tick(const FrameEdit* inputs, const ExternalPhysics* physics) {
  // sense: IR rays and R&B from the current poses
  sense();
  // localise: the beliefs the frames are sensed at, corrected by this step's R&B
  if (localised_) correct_beliefs();
  // (step_with: the frames as another source gives them)
  if (inputs && *inputs) (*inputs)(st_.frames);
  // control: each controller sees only its own frame (so any split of the robots gives the same)
  auto control = [this](int begin, int end) {
    for (int i = begin; i < end; ++i) st_.commands[i] = st_.controllers[i]->act(st_.frames[i]);
  };
  if (split_)
    split_(spec_.robots, control);
  else
    control(0, spec_.robots);
  // broadcast: what each board sends with the messages the others hear next step
  for (int i = 0; i < spec_.robots; ++i) st_.payloads[i] = st_.controllers[i]->broadcast();
  // actuate: reject non-finite commands, motor noise, motor limits
  actuate();
  // physics: arcs in substeps, contacts detected by Bullet and projected out; or another engine's
  if (physics)
    move_with(*physics);
  else
    move();
  // odometry: each robot's belief moves by its wheels' counted turn
  if (localised_) dead_reckon();
  ++st_.step;
  // observers: trajectory now; mapping and fitness later
  for (StepObserver* o : observers_) o->on_step(*this);
}

void Simulation::move_with(const ExternalPhysics& physics) {
  const std::vector<Pose2> after = physics(st_.commands);
  SWARM_ASSERT(after.size() == st_.poses.size(),
               "an external physics must give one pose per robot");
  for (int i = 0; i < spec_.robots; ++i) {
    st_.stats[i].distance_m += length(after[i].position() - st_.poses[i].position());
    st_.poses[i] = after[i];
    st_.headings[i] = {std::cos(after[i].yaw_rad), std::sin(after[i].yaw_rad)};
    if (escaped(st_.poses[i], spec_.arena)) ++st_.health.escaped_robots;
  }
}

void Simulation::restore(const SimulationState& s) {
  const size_t n = static_cast<size_t>(spec_.robots);
  SWARM_ASSERT(s.poses.size() == n && s.headings.size() == n && s.frames.size() == n &&
                   s.controllers.size() == n && s.ir_rng.size() == n && s.touching.size() == n,
               "restore: a snapshot of another swarm");
  SWARM_ASSERT(s.odometry.size() == (localised_ ? n : 0),
               "restore: a snapshot under another localisation");
  st_ = s;
  for (SensorFrame& f : st_.frames) f.swarm = &view_;
}

void Simulation::run(int64_t steps) {
  for (int64_t k = 0; k < steps; ++k) step();
}

// ---------------------------------------------------------------------------------------------

namespace {

// robot i's stream for `purpose`, seeded from (seed, purpose, robot)
Rng robot_stream(uint64_t seed, Stream purpose, int i) {
  return Rng(derive_seed(seed, {stream_id(purpose), static_cast<uint64_t>(i)}));
}

uint64_t controller_seed(uint64_t seed, int i) {
  return derive_seed(seed, {stream_id(Stream::kController), static_cast<uint64_t>(i)});
}

// FNV-1a over values one field at a time (structs have padding whose bytes are not set)
struct StateHasher {
  uint64_t h = kFnv1aBasis;
  void add(double v) { h = fnv1a(h, &v, sizeof v); }
  void add(int64_t v) { h = fnv1a(h, &v, sizeof v); }
  void add(uint64_t v) { h = fnv1a(h, &v, sizeof v); }
  void add(const Pose2& p) {
    add(p.x_m);
    add(p.y_m);
    add(p.yaw_rad);
  }
  void add(const Vec2& v) {
    add(v.x);
    add(v.y);
  }
  void add(const Rng& r) {
    for (uint64_t w : r.words()) add(w);
  }
  template <class T>
  void add(const std::vector<T>& v) {
    add(static_cast<int64_t>(v.size()));
    for (const T& x : v) add(x);
  }
};

Aabb2 world_bounds(const ArenaSpec& a) {
  const double pad = a.wall_thickness_m + 0.05;
  return {{a.x_min_m - pad, a.y_min_m - pad}, {a.x_max_m + pad, a.y_max_m + pad}};
}

}  // namespace

void reseed_noise(SimulationState& s, uint64_t seed) {
  for (size_t i = 0; i < s.ir_rng.size(); ++i) {
    const int r = static_cast<int>(i);
    s.ir_rng[i] = robot_stream(seed, Stream::kIrNoise, r);
    s.wheel_rng[i] = robot_stream(seed, Stream::kWheelNoise, r);
    s.rab_rng[i] = robot_stream(seed, Stream::kRabNoise, r);
  }
  for (size_t i = 0; i < s.slip_rng.size(); ++i)
    s.slip_rng[i] = robot_stream(seed, Stream::kOdometrySlip, static_cast<int>(i));
}

void replace_controllers(SimulationState& s, const ControllerFactory& controllers, uint64_t seed) {
  SWARM_ASSERT(static_cast<bool>(controllers), "replace_controllers needs controllers");
  for (size_t i = 0; i < s.controllers.size(); ++i) {
    auto c = controllers(static_cast<int>(i), controller_seed(seed, static_cast<int>(i)));
    SWARM_ASSERT(c != nullptr, "a controller factory gave no controller");
    s.controllers[i] = std::move(c);
  }
  // what the old controllers broadcast was sent: the new ones are heard from their first step
}

uint64_t state_hash(const SimulationState& s) {
  StateHasher h;
  h.add(s.step);
  h.add(s.poses);
  h.add(s.headings);
  h.add(s.sensed_poses);
  h.add(s.sensed_headings);
  for (const SensorFrame& f : s.frames) {
    h.add(static_cast<int64_t>(f.robot));
    h.add(f.step);
    for (double v : f.ir_raw) h.add(v);
    h.add(f.pose);
    h.add(f.heading);
    for (const RabMessage& m : f.rab) {
      h.add(static_cast<int64_t>(m.sender));
      h.add(m.range_m);
      h.add(m.bearing_rad);
      h.add(static_cast<uint64_t>(m.payload));
    }
  }
  for (const auto& hits : s.ir_hits)
    for (const IrHit& hit : hits) {
      h.add(hit.distance_m);
      h.add(static_cast<int64_t>(hit.kind) * 1000003 + hit.id);
    }
  for (const WheelCommand& c : s.commands) {
    h.add(c.left_rad_s);
    h.add(c.right_rad_s);
  }
  h.add(s.payloads);
  for (const RobotStats& r : s.stats) {
    h.add(r.distance_m);
    h.add(r.collisions);
    h.add(r.contact_steps);
  }
  const StepHealth& hl = s.health;
  for (int64_t v :
       {hl.invalid_commands, hl.unresolved_contacts, hl.stalled_robots, hl.escaped_robots,
        static_cast<int64_t>(hl.max_projection_passes), hl.projection_passes})
    h.add(v);
  h.add(hl.max_penetration_m);
  for (const std::vector<int>& t : s.touching) {
    h.add(static_cast<int64_t>(t.size()));
    for (int id : t) h.add(static_cast<int64_t>(id));
  }
  h.add(s.ir_rng);
  h.add(s.wheel_rng);
  h.add(s.rab_rng);
  for (const Odometry& o : s.odometry) {
    h.add(o.pose());
    h.add(o.left_steps());
    h.add(o.right_steps());
    h.add(o.last_left_m());
    h.add(o.last_right_m());
  }
  h.add(s.slip_rng);
  for (const PoseBelief& b : s.beliefs) {
    h.add(b.pose);
    for (double c : b.cov) h.add(c);
  }
  h.add(s.believed);
  h.add(s.believed_sensed);
  h.add(s.believed_sensed_headings);
  h.add(s.error_sum_m);
  h.add(s.error_steps);
  h.add(s.corrections);
  h.add(s.rejections);
  return h.h;
}

namespace {
// what a SimulationModel is built from besides the arena (validate() lists them in their
// places among the other fields)
void body_radius_problems(const SimulationSpec& s, Problems& out) {
  check_in(out, "epuck.body_radius_m", s.epuck.body_radius_m, EpuckParams::kBodyRadiusRange);
}
void ir_range_problems(const SimulationSpec& s, Problems& out) {
  check_in(out, "ir.range_m", s.ir.range_m, IrParams::kRangeRange);
}
}  // namespace

Problems validate(const SimulationSpec& s) {
  Problems out = validate(s.arena);
  prefix_paths(out, "arena");
  check_in(out, "robots", s.robots, kRobotsRange);
  const EpuckParams& e = s.epuck;
  body_radius_problems(s, out);
  check_in(out, "epuck.wheel_radius_m", e.wheel_radius_m, EpuckParams::kWheelRadiusRange);
  check_in(out, "epuck.axle_length_m", e.axle_length_m, EpuckParams::kAxleLengthRange);
  check_in(out, "epuck.max_wheel_speed_rad_s", e.max_wheel_speed_rad_s,
           EpuckParams::kMaxWheelSpeedRange);
  ir_range_problems(s, out);
  check_in(out, "ir.noise_scale", s.ir.noise_scale, IrParams::kNoiseScaleRange);
  check_in(out, "ir.gain", s.ir.gain, IrParams::kGainRange);
  check_in(out, "motors.wheel_gain", s.motors.wheel_gain, MotorParams::kWheelGainRange);
  check_in(out, "rab.range_m", s.rab.range_m, RabParams::kRangeRange);
  check_in(out, "rab.range_scale", s.rab.range_scale, RabParams::kRangeScaleRange);
  check_in(out, "rab.range_offset_m", s.rab.range_offset_m, RabParams::kRangeOffsetRange);
  for (const auto& [path, message] : ir_table_problems(s.ir.table))
    out.push_back({"ir.table" + path, message});
  check_in(out, "rab.range_noise_sd_m", s.rab.range_noise_sd_m, RabParams::kRangeNoiseRange);
  check_in(out, "rab.bearing_noise_rad", s.rab.bearing_noise_rad, RabParams::kBearingNoiseRange);
  check_in(out, "rab.loss_probability", s.rab.loss_probability, RabParams::kLossProbabilityRange);
  check_in(out, "motors.wheel_noise_fraction", s.motors.wheel_noise_fraction,
           MotorParams::kWheelNoiseRange);
  const PhysicsOptions& p = s.physics;
  check_in(out, "physics.control_period_s", p.control_period_s,
           PhysicsOptions::kControlPeriodRange);
  check_in(out, "physics.contact_tolerance_m", p.contact_tolerance_m,
           PhysicsOptions::kContactToleranceRange);
  check_in(out, "physics.max_projection_iterations", p.max_projection_iterations,
           PhysicsOptions::kProjectionIterationsRange);
  check_in(out, "physics.max_substep_travel_fraction", p.max_substep_travel_fraction,
           PhysicsOptions::kSubstepTravelRange);
  Problems loc = validate(s.localisation);
  prefix_paths(loc, "localisation");
  out.insert(out.end(), loc.begin(), loc.end());
  if (s.localisation.mode == Localisation::kOdometryRab && !s.rab.enabled)
    out.push_back({"localisation.mode", "odometry_rab needs R&B to be enabled"});
  // the swarm must fit where it starts: checked up front, so that no trial fails to start
  if (s.start_poses.empty() && out.empty())
    for (Problem& p : validate_placement(s.arena, s.robots, e.body_radius_m)) out.push_back(p);
  if (!s.start_poses.empty() && out.empty()) {
    if (static_cast<int>(s.start_poses.size()) != s.robots) {
      out.push_back({"start_poses", "needs exactly one pose per robot"});
    } else {
      const auto boxes = static_boxes(s.arena);
      const double r = e.body_radius_m;
      for (size_t i = 0; i < s.start_poses.size(); ++i) {
        const Pose2& q = s.start_poses[i];
        const std::string path = "start_poses[" + std::to_string(i) + "]";
        if (!std::isfinite(q.x_m) || !std::isfinite(q.y_m) || !std::isfinite(q.yaw_rad)) {
          out.push_back({path, "must be finite"});
          continue;
        }
        bool blocked = false;
        for (const Box2& b : boxes) blocked = blocked || circle_overlaps_box(q.position(), r, b);
        if (blocked) out.push_back({path, "overlaps a wall or an obstacle"});
        for (size_t j = 0; j < i; ++j) {
          if (length(s.start_poses[j].position() - q.position()) < 2.0 * r) {
            out.push_back({path, "overlaps robot " + std::to_string(j)});
            break;
          }
        }
      }
    }
  }
  return out;
}

namespace {
bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
bool same_bits(Vec2 a, Vec2 b) {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y);
}
// the fields static_boxes() and world_bounds() read
bool same_geometry(const ArenaSpec& a, const ArenaSpec& b) {
  if (!same_bits(a.x_min_m, b.x_min_m) || !same_bits(a.x_max_m, b.x_max_m) ||
      !same_bits(a.y_min_m, b.y_min_m) || !same_bits(a.y_max_m, b.y_max_m) ||
      !same_bits(a.wall_thickness_m, b.wall_thickness_m) ||
      a.obstacles.size() != b.obstacles.size())
    return false;
  for (size_t k = 0; k < a.obstacles.size(); ++k) {
    const ObstacleSpec& p = a.obstacles[k];
    const ObstacleSpec& q = b.obstacles[k];
    if (!same_bits(p.center_m, q.center_m) || !same_bits(p.size_m, q.size_m) ||
        !same_bits(p.rotation_rad, q.rotation_rad))
      return false;
  }
  return true;
}
}  // namespace

Result<std::shared_ptr<const SimulationModel>> SimulationModel::create(const SimulationSpec& spec) {
  Result<std::shared_ptr<const SimulationModel>> res;
  res.problems = validate(spec.arena);
  prefix_paths(res.problems, "arena");
  body_radius_problems(spec, res.problems);
  ir_range_problems(spec, res.problems);
  if (res.ok()) res.value = build(spec);
  return res;
}

std::shared_ptr<const SimulationModel> SimulationModel::build(const SimulationSpec& spec) {
  std::shared_ptr<SimulationModel> m(new SimulationModel);
  m->arena_ = spec.arena;
  m->body_radius_m_ = spec.epuck.body_radius_m;
  m->ir_range_m_ = spec.ir.range_m;
  m->statics_ = static_boxes(spec.arena);
  m->bounds_ = world_bounds(spec.arena);
  m->contacts_ = std::make_shared<const ContactScene>(m->statics_, m->body_radius_m_, m->bounds_);
  m->ir_ =
      std::make_shared<const IrScene>(m->statics_, m->body_radius_m_, m->ir_range_m_, m->bounds_);
  return m;
}

SimulationModel::~SimulationModel() = default;

bool SimulationModel::fits(const SimulationSpec& spec) const {
  return same_bits(spec.epuck.body_radius_m, body_radius_m_) &&
         same_bits(spec.ir.range_m, ir_range_m_) && same_geometry(spec.arena, arena_);
}

Simulation::Simulation(const SimulationSpec& spec) : spec_(spec) {}

Simulation::~Simulation() = default;

Result<std::unique_ptr<Simulation>> Simulation::create(
    const SimulationSpec& spec, const ControllerFactory& controllers,
    std::shared_ptr<const SimulationModel> model) {
  SWARM_ASSERT(static_cast<bool>(controllers), "a simulation needs controllers");
  Result<std::unique_ptr<Simulation>> res;
  res.problems = validate(spec);
  if (!res.ok()) return res;
  if (model && !model->fits(spec)) {
    res.problems.push_back(
        {"model", "was built for another arena geometry, body radius or IR range"});
    return res;
  }
  if (!model) model = SimulationModel::build(spec);  // (validate() checked what it reads)
  std::unique_ptr<Simulation> sim(new Simulation(spec));
  Simulation& s = *sim;
  const int n = spec.robots;
  const double r = spec.epuck.body_radius_m;

  if (spec.start_poses.empty()) {
    auto placed =
        place_robots(spec.arena, n, r, derive_seed(spec.seed, {stream_id(Stream::kPlacement)}));
    if (!placed.ok()) {
      res.problems = placed.problems;
      return res;
    }
    s.st_.poses = placed.value;
  } else {
    s.st_.poses = spec.start_poses;
    for (Pose2& p : s.st_.poses) p.yaw_rad = wrap_angle(p.yaw_rad);
  }

  for (const Pose2& p : s.st_.poses)
    s.st_.headings.push_back({std::cos(p.yaw_rad), std::sin(p.yaw_rad)});
  s.no_hit_ = ir_response(spec.ir.table, spec.ir.range_m);
  s.table_ = !spec.ir.table.empty();
  s.model_ = std::move(model);
  const Aabb2 bounds = s.model_->bounds();
  s.in_ = std::make_unique<Internals>();
  s.world_ = std::make_unique<BulletWorld>(s.model_->contacts_, n);
  s.caster_ = std::make_unique<RayCaster>(s.model_->ir_);
  s.in_->rab_grid = UniformGrid(bounds, std::max(0.05, spec.rab.range_m));

  for (int i = 0; i < n; ++i) {
    s.st_.ir_rng.push_back(robot_stream(spec.seed, Stream::kIrNoise, i));
    s.st_.wheel_rng.push_back(robot_stream(spec.seed, Stream::kWheelNoise, i));
    s.st_.rab_rng.push_back(robot_stream(spec.seed, Stream::kRabNoise, i));
    auto c = controllers(i, controller_seed(spec.seed, i));
    if (!c) {
      res.problems.push_back({"controller", "no controller for robot " + std::to_string(i)});
      return res;
    }
    s.st_.controllers.push_back(std::move(c));
  }
  s.localised_ = spec.localisation.mode != Localisation::kGroundTruth;
  if (s.localised_) {
    // the robots start knowing their poses exactly (covariance 0)
    for (int i = 0; i < n; ++i) {
      const uint64_t id = static_cast<uint64_t>(i);
      Rng errors(derive_seed(spec.seed, {stream_id(Stream::kOdometryErrors), id}));
      s.st_.odometry.emplace_back(s.st_.poses[i], spec.epuck, spec.localisation.odometry, errors);
      s.st_.slip_rng.push_back(robot_stream(spec.seed, Stream::kOdometrySlip, i));
      s.st_.beliefs.push_back({s.st_.poses[i], {}});
    }
    s.st_.believed = s.st_.poses;
    s.st_.believed_sensed = s.st_.poses;
    s.st_.believed_sensed_headings = s.st_.headings;
  }
  s.st_.frames.resize(n);
  s.view_.robots = n;
  for (int i = 0; i < n; ++i) {
    s.st_.frames[i].robot = i;
    s.st_.frames[i].swarm = &s.view_;
  }
  s.st_.ir_hits.resize(n);
  s.st_.commands.resize(n);
  s.st_.payloads.assign(n, 0);
  s.st_.stats.resize(n);
  s.positions_.resize(n);
  s.start_positions_.resize(n);
  s.in_->velocities.resize(n);
  s.st_.touching.resize(n);
  res.value = std::move(sim);
  return res;
}

void Simulation::sense() {
  const int n = spec_.robots;
  st_.sensed_poses = st_.poses;
  st_.sensed_headings = st_.headings;
  for (int i = 0; i < n; ++i) positions_[i] = st_.poses[i].position();
  caster_->set_robots(positions_);

  // IR: exact rays, then the Webots table and its relative noise
  const double noise = spec_.ir.noise_scale;
  const double gain = spec_.ir.gain;
  for (int i = 0; i < n; ++i) {
    SensorFrame& f = st_.frames[i];
    f.step = st_.step;
    // where the robot believes it is: the truth here; under localisation correct_beliefs(),
    // which runs next, sets its belief with this step's R&B corrections
    if (!localised_) {
      f.pose = st_.poses[i];
      f.heading = st_.headings[i];
    }
    caster_->cast_ir(i, st_.poses[i], st_.headings[i], st_.ir_hits[i]);
    for (int s = 0; s < kNumIr; ++s) {
      const IrHit& hit = st_.ir_hits[i][s];
      const IrResponse resp = hit.kind == IrHit::kNone ? no_hit_
                              : table_                 ? ir_response(spec_.ir.table, hit.distance_m)
                                                       : ir_response(hit.distance_m);
      double v = resp.value * gain;
      if (noise > 0.0) v *= 1.0 + noise * resp.relative_noise_sd * st_.ir_rng[i].normal();
      f.ir_raw[s] = std::clamp(v, 0.0, kIrMaxValue);
    }
    f.rab.clear();
  }
  if (!spec_.rab.enabled) return;

  // R&B: pairs within range and in line of sight, each pair tested once; a grid with cells of
  // the range keeps the candidates to neighbouring cells in large arenas
  const RabParams& rp = spec_.rab;
  const double range2 = rp.range_m * rp.range_m;
  auto consider = [&](int i, int j) {
    const Vec2 d = positions_[j] - positions_[i];
    if (dot(d, d) > range2) return;
    if (rp.occlusion && !caster_->line_of_sight(positions_[i], positions_[j])) return;
    // true range and world-frame direction, once per pair (atan2 dominates R&B's cost)
    const double range = std::sqrt(dot(d, d));
    const double angle = std::atan2(d.y, d.x);
    // (the world-frame direction is turned into the receiver's bearing below)
    st_.frames[i].rab.push_back({j, range, angle, st_.payloads[j]});
    st_.frames[j].rab.push_back({i, range, wrap_angle(angle + kPi), st_.payloads[i]});
  };
  if (n > Internals::kRabGridMinRobots &&
      in_->rab_grid.num_cells() >= Internals::kRabGridMinCells) {
    in_->rab_grid.build(positions_);
    for (int i = 0; i < n; ++i)
      in_->rab_grid.query(positions_[i], rp.range_m, [&](int j) {
        if (j > i) consider(i, j);
      });
    // the grid visits cells in order, not senders: restore sender order
    for (int i = 0; i < n; ++i) {
      auto& m = st_.frames[i].rab;
      std::sort(m.begin(), m.end(),
                [](const RabMessage& x, const RabMessage& y) { return x.sender < y.sender; });
    }
  } else {
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) consider(i, j);
  }
  // noise and loss per receiver, in sender order, from the receiver's own stream
  for (int i = 0; i < n; ++i) {
    auto& msgs = st_.frames[i].rab;
    Rng& rng = st_.rab_rng[i];
    size_t kept = 0;
    for (size_t k = 0; k < msgs.size(); ++k) {
      RabMessage m = msgs[k];
      if (rp.loss_probability > 0.0 && rng.bernoulli(rp.loss_probability)) continue;
      // the board's calibration (exact for offset 0, scale 1), never below 0
      double range = std::max(0.0, rp.range_offset_m + rp.range_scale * m.range_m);
      double bearing = m.bearing_rad - st_.poses[i].yaw_rad;  // world direction -> receiver frame
      if (rp.range_noise_sd_m > 0.0)
        range = std::max(0.0, range + rp.range_noise_sd_m * rng.normal());
      if (rp.bearing_noise_rad > 0.0)
        bearing += rng.uniform(-rp.bearing_noise_rad, rp.bearing_noise_rad);
      m.range_m = range;
      m.bearing_rad = wrap_angle(bearing);
      msgs[kept++] = m;
    }
    msgs.resize(kept);
  }
}

void Simulation::correct_beliefs() {
  const int n = spec_.robots;
  const LocalisationParams& lp = spec_.localisation;
  if (lp.mode == Localisation::kOdometryRab) {
    // every receiver is corrected against the beliefs as their senders broadcast them, in
    // receiver order and within it in sender order (the frames' order)
    broadcast_ = st_.beliefs;
    for (int i = 0; i < n; ++i)
      for (const RabMessage& m : st_.frames[i].rab) {
        if (correct_belief(st_.beliefs[i], broadcast_[m.sender], m.range_m, m.bearing_rad,
                           lp.cooperative))
          ++st_.corrections;
        else
          ++st_.rejections;
      }
    for (int i = 0; i < n; ++i) st_.odometry[i].set_pose(st_.beliefs[i].pose);
  }
  for (int i = 0; i < n; ++i) {
    const Pose2& b = st_.beliefs[i].pose;
    st_.believed_sensed[i] = b;
    st_.believed_sensed_headings[i] = {std::cos(b.yaw_rad), std::sin(b.yaw_rad)};
    // the controllers see what the robots believe
    st_.frames[i].pose = b;
    st_.frames[i].heading = st_.believed_sensed_headings[i];
  }
}

void Simulation::dead_reckon() {
  const int n = spec_.robots;
  const LocalisationParams& lp = spec_.localisation;
  const double dt = spec_.physics.control_period_s;
  double error_m = 0.0;
  for (int i = 0; i < n; ++i) {
    // the wheels turned as commanded (after noise and limits), whether or not the body moved:
    // a robot pushing a wall counts steps it did not travel
    Odometry& o = st_.odometry[i];
    PoseBelief& b = st_.beliefs[i];
    const double yaw_before = b.pose.yaw_rad;
    o.step(st_.commands[i].left_rad_s * dt, st_.commands[i].right_rad_s * dt, st_.slip_rng[i]);
    b.pose = o.pose();
    if (lp.mode == Localisation::kOdometryRab)
      propagate_covariance(b.cov, yaw_before, o.last_left_m(), o.last_right_m(),
                           o.believed_axle_m(), lp.cooperative);
    st_.believed[i] = b.pose;
    error_m += length(b.pose.position() - st_.poses[i].position());
  }
  st_.error_sum_m += error_m / n;
  ++st_.error_steps;
}

PoseError Simulation::pose_error() const {
  PoseError e;
  if (!localised_) return e;
  if (st_.error_steps > 0) e.mean_m = st_.error_sum_m / st_.error_steps;
  for (int i = 0; i < spec_.robots; ++i) {
    e.final_m += length(st_.believed[i].position() - st_.poses[i].position());
    e.final_yaw_rad += std::abs(wrap_angle(st_.believed[i].yaw_rad - st_.poses[i].yaw_rad));
  }
  e.final_m /= spec_.robots;
  e.final_yaw_rad /= spec_.robots;
  return e;
}

void Simulation::actuate() {
  const int n = spec_.robots;
  const EpuckParams& e = spec_.epuck;
  const double wmax = e.max_wheel_speed_rad_s;
  const double noise = spec_.motors.wheel_noise_fraction;
  for (int i = 0; i < n; ++i) {
    WheelCommand& c = st_.commands[i];
    if (!std::isfinite(c.left_rad_s) || !std::isfinite(c.right_rad_s)) {
      ++st_.health.invalid_commands;
      c = {};
    }
    c.left_rad_s *= spec_.motors.wheel_gain;
    c.right_rad_s *= spec_.motors.wheel_gain;
    if (noise > 0.0) {
      c.left_rad_s *= st_.wheel_rng[i].uniform(1.0 - noise, 1.0 + noise);
      c.right_rad_s *= st_.wheel_rng[i].uniform(1.0 - noise, 1.0 + noise);
    }
    c.left_rad_s = std::clamp(c.left_rad_s, -wmax, wmax);
    c.right_rad_s = std::clamp(c.right_rad_s, -wmax, wmax);
    in_->velocities[i] = body_velocity(c, e);
  }
}

double Simulation::stall_jammed_robots() {
  // The projection did not converge (a dense jam). The substep's start positions were within
  // tolerance, so put every robot still in a too-deep contact back where it started (its yaw
  // keeps turning: rotation moves no circle), and repeat: each round stalls at least one more
  // robot and all stalled robots together are a valid state, so this ends within tolerance.
  const double tol = spec_.physics.contact_tolerance_m;
  stalled_.assign(spec_.robots, 0);
  for (;;) {
    world_->detect(positions_, in_->fallback_contacts);
    double deepest = 0.0;
    bool stalled_any = false;
    for (const Contact& c : in_->fallback_contacts) {
      if (c.depth_m <= tol) continue;
      deepest = std::max(deepest, c.depth_m);
      for (int r : {c.a, c.b}) {
        if (r >= spec_.robots || stalled_[r]) continue;
        stalled_[r] = 1;
        positions_[r] = start_positions_[r];
        ++st_.health.stalled_robots;
        stalled_any = true;
      }
    }
    if (deepest <= tol || !stalled_any) return deepest;
  }
}

void Simulation::move() {
  const int n = spec_.robots;
  const EpuckParams& e = spec_.epuck;
  const double dt = spec_.physics.control_period_s;
  const std::vector<BodyVelocity>& vel = in_->velocities;
  double max_speed = 0.0;
  for (const BodyVelocity& v : vel) max_speed = std::max(max_speed, std::abs(v.forward_m_s));

  // substeps small enough that no robot moves more than a fraction of its radius
  const double max_travel = spec_.physics.max_substep_travel_fraction * e.body_radius_m;
  // (ceil_int: the same integer as std::ceil, without a libm call every step)
  const int substeps = std::max(1, ceil_int(max_speed * dt / max_travel));
  const double h = dt / substeps;
  touching_now_.resize(n);
  for (auto& t : touching_now_) t.clear();
  for (int sub = 0; sub < substeps; ++sub) {
    for (int i = 0; i < n; ++i) {
      start_positions_[i] = st_.poses[i].position();
      st_.poses[i] = integrate_pose(st_.poses[i], st_.headings[i], vel[i], h);
      positions_[i] = st_.poses[i].position();
    }
    const ProjectionResult pr =
        world_->resolve(positions_, spec_.physics.contact_tolerance_m,
                        spec_.physics.max_projection_iterations, &in_->first_contacts);
    double depth = pr.max_depth_m;
    if (!pr.converged) {
      ++st_.health.unresolved_contacts;
      depth = stall_jammed_robots();
    }
    st_.health.max_penetration_m = std::max(st_.health.max_penetration_m, depth);
    st_.health.max_projection_passes = std::max(st_.health.max_projection_passes, pr.iterations);
    st_.health.projection_passes += pr.iterations;
    for (const Contact& c : in_->first_contacts) {
      touching_now_[c.a].push_back(c.b);
      if (c.b < n) touching_now_[c.b].push_back(c.a);
    }
    for (int i = 0; i < n; ++i) {
      // the path length includes the projection: it is the path the body really took
      st_.stats[i].distance_m += length(positions_[i] - start_positions_[i]);
      st_.poses[i].x_m = positions_[i].x;
      st_.poses[i].y_m = positions_[i].y;
    }
  }

  // contacts: a collision is a contact with a body the robot was not touching the step before
  const ArenaSpec& a = spec_.arena;
  for (int i = 0; i < n; ++i) {
    std::vector<int>& now = touching_now_[i];
    std::sort(now.begin(), now.end());
    now.erase(std::unique(now.begin(), now.end()), now.end());
    const std::vector<int>& before = st_.touching[i];
    for (int id : now)
      if (!std::binary_search(before.begin(), before.end(), id)) ++st_.stats[i].collisions;
    if (!now.empty()) ++st_.stats[i].contact_steps;
    st_.touching[i].swap(now);
    if (escaped(st_.poses[i], a)) ++st_.health.escaped_robots;
  }
}

}  // namespace swarm

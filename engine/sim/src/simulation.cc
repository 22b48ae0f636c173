#include "swarm/simulation.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "simulation_internals.h"
#include "swarm/assert.h"
#include "swarm/placement.h"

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
  if (inputs && *inputs) (*inputs)(frames_);
  // control: each controller sees only its own frame
  for (int i = 0; i < spec_.robots; ++i) commands_[i] = controllers_[i]->act(frames_[i]);
  // broadcast: what each board sends with the messages the others hear next step
  for (int i = 0; i < spec_.robots; ++i) payloads_[i] = controllers_[i]->broadcast();
  // actuate: reject non-finite commands, motor noise, motor limits
  actuate();
  // physics: arcs in substeps, contacts detected by Bullet and projected out; or another engine's
  if (physics)
    move_with(*physics);
  else
    move();
  // odometry: each robot's belief moves by its wheels' counted turn
  if (localised_) dead_reckon();
  ++step_;
  // observers: trajectory now; mapping and fitness later
  for (StepObserver* o : observers_) o->on_step(*this);
}

void Simulation::move_with(const ExternalPhysics& physics) {
  const std::vector<Pose2> after = physics(commands_);
  SWARM_ASSERT(after.size() == poses_.size(), "an external physics must give one pose per robot");
  for (int i = 0; i < spec_.robots; ++i) {
    stats_[i].distance_m += length(after[i].position() - poses_[i].position());
    poses_[i] = after[i];
    headings_[i] = {std::cos(after[i].yaw_rad), std::sin(after[i].yaw_rad)};
    if (escaped(poses_[i], spec_.arena)) ++health_.escaped_robots;
  }
}

void Simulation::run(int64_t steps) {
  for (int64_t k = 0; k < steps; ++k) step();
}

// ---------------------------------------------------------------------------------------------

namespace {

Aabb2 world_bounds(const ArenaSpec& a) {
  const double pad = a.wall_thickness_m + 0.05;
  return {{a.x_min_m - pad, a.y_min_m - pad}, {a.x_max_m + pad, a.y_max_m + pad}};
}

}  // namespace

Problems validate(const SimulationSpec& s) {
  Problems out = validate(s.arena);
  prefix_paths(out, "arena");
  if (s.robots < 1 || s.robots > kMaxRobots)
    out.push_back({"robots", "must be in [1, " + std::to_string(kMaxRobots) + "]"});
  const EpuckParams& e = s.epuck;
  if (!finite_in(e.body_radius_m, 0.005, 0.5))
    out.push_back({"epuck.body_radius_m", "must be in [0.005, 0.5]"});
  if (!finite_in(e.wheel_radius_m, 0.001, 0.5))
    out.push_back({"epuck.wheel_radius_m", "must be in [0.001, 0.5]"});
  if (!finite_in(e.axle_length_m, 0.001, 1.0))
    out.push_back({"epuck.axle_length_m", "must be in [0.001, 1]"});
  if (!finite_in(e.max_wheel_speed_rad_s, 0.0, 100.0))
    out.push_back({"epuck.max_wheel_speed_rad_s", "must be in [0, 100]"});
  if (!(s.ir.range_m > 0.0) || !finite_in(s.ir.range_m, 0.0, 0.5))
    out.push_back({"ir.range_m", "must be in (0, 0.5]"});
  if (!finite_in(s.ir.noise_scale, 0.0, 10.0))
    out.push_back({"ir.noise_scale", "must be in [0, 10]"});
  if (!finite_in(s.ir.gain, 0.1, 10.0)) out.push_back({"ir.gain", "must be in [0.1, 10]"});
  if (!finite_in(s.motors.wheel_gain, 0.1, 10.0))
    out.push_back({"motors.wheel_gain", "must be in [0.1, 10]"});
  if (!(s.rab.range_m > 0.0) || !finite_in(s.rab.range_m, 0.0, 100.0))
    out.push_back({"rab.range_m", "must be in (0, 100]"});
  if (!finite_in(s.rab.range_scale, 0.5, 2.0))
    out.push_back({"rab.range_scale", "must be in [0.5, 2]"});
  if (!finite_in(s.rab.range_offset_m, -0.5, 0.5))
    out.push_back({"rab.range_offset_m", "must be in [-0.5, 0.5]"});
  for (const auto& [path, message] : ir_table_problems(s.ir.table))
    out.push_back({"ir.table" + path, message});
  if (!finite_in(s.rab.range_noise_sd_m, 0.0, 10.0))
    out.push_back({"rab.range_noise_sd_m", "must be in [0, 10]"});
  if (!finite_in(s.rab.bearing_noise_rad, 0.0, kPi))
    out.push_back({"rab.bearing_noise_rad", "must be in [0, pi]"});
  if (!finite_in(s.rab.loss_probability, 0.0, 1.0))
    out.push_back({"rab.loss_probability", "must be in [0, 1]"});
  if (!finite_in(s.motors.wheel_noise_fraction, 0.0, 0.999))
    out.push_back({"motors.wheel_noise_fraction", "must be in [0, 1)"});
  const PhysicsOptions& p = s.physics;
  if (!(p.control_period_s > 0.0) || !finite_in(p.control_period_s, 0.0, 1.0))
    out.push_back({"physics.control_period_s", "must be in (0, 1]"});
  if (!finite_in(p.contact_tolerance_m, 1e-6, 0.01))
    out.push_back({"physics.contact_tolerance_m", "must be in [1e-6, 0.01]"});
  if (p.max_projection_iterations < 1 || p.max_projection_iterations > 1000)
    out.push_back({"physics.max_projection_iterations", "must be in [1, 1000]"});
  if (!(p.max_substep_travel_fraction > 0.0) || !finite_in(p.max_substep_travel_fraction, 0.0, 1.0))
    out.push_back({"physics.max_substep_travel_fraction", "must be in (0, 1]"});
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

Simulation::Simulation(const SimulationSpec& spec) : spec_(spec) {}

Simulation::~Simulation() = default;

Result<std::unique_ptr<Simulation>> Simulation::create(const SimulationSpec& spec,
                                                       const ControllerFactory& controllers) {
  SWARM_ASSERT(static_cast<bool>(controllers), "a simulation needs controllers");
  Result<std::unique_ptr<Simulation>> res;
  res.problems = validate(spec);
  if (!res.ok()) return res;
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
    s.poses_ = placed.value;
  } else {
    s.poses_ = spec.start_poses;
    for (Pose2& p : s.poses_) p.yaw_rad = wrap_angle(p.yaw_rad);
  }

  for (const Pose2& p : s.poses_) s.headings_.push_back({std::cos(p.yaw_rad), std::sin(p.yaw_rad)});
  s.no_hit_ = ir_response(spec.ir.table, spec.ir.range_m);
  s.table_ = !spec.ir.table.empty();
  s.statics_ = static_boxes(spec.arena);
  const Aabb2 bounds = world_bounds(spec.arena);
  s.in_ = std::make_unique<Internals>();
  s.world_ = std::make_unique<BulletWorld>(s.statics_, n, r, bounds);
  s.caster_ = std::make_unique<RayCaster>(s.statics_, r, spec.ir.range_m, bounds);
  s.in_->rab_grid = UniformGrid(bounds, std::max(0.05, spec.rab.range_m));

  for (int i = 0; i < n; ++i) {
    const uint64_t id = static_cast<uint64_t>(i);
    s.ir_rng_.emplace_back(derive_seed(spec.seed, {stream_id(Stream::kIrNoise), id}));
    s.wheel_rng_.emplace_back(derive_seed(spec.seed, {stream_id(Stream::kWheelNoise), id}));
    s.rab_rng_.emplace_back(derive_seed(spec.seed, {stream_id(Stream::kRabNoise), id}));
    auto c = controllers
                 ? controllers(i, derive_seed(spec.seed, {stream_id(Stream::kController), id}))
                 : nullptr;
    if (!c) {
      res.problems.push_back({"controller", "no controller for robot " + std::to_string(i)});
      return res;
    }
    s.controllers_.push_back(std::move(c));
  }
  s.localised_ = spec.localisation.mode != Localisation::kGroundTruth;
  if (s.localised_) {
    // the robots start knowing their poses exactly (covariance 0)
    for (int i = 0; i < n; ++i) {
      const uint64_t id = static_cast<uint64_t>(i);
      Rng errors(derive_seed(spec.seed, {stream_id(Stream::kOdometryErrors), id}));
      s.odometry_.emplace_back(s.poses_[i], spec.epuck, spec.localisation.odometry, errors);
      s.slip_rng_.emplace_back(derive_seed(spec.seed, {stream_id(Stream::kOdometrySlip), id}));
      s.beliefs_.push_back({s.poses_[i], {}});
    }
    s.believed_ = s.poses_;
    s.believed_sensed_ = s.poses_;
    s.believed_sensed_headings_ = s.headings_;
  }
  s.frames_.resize(n);
  // the controllers see what the robots believe
  s.view_.poses = s.localised_ ? &s.believed_sensed_ : &s.sensed_poses_;
  s.view_.headings = s.localised_ ? &s.believed_sensed_headings_ : &s.sensed_headings_;
  s.goals_.assign(n, Vec2{std::nan(""), std::nan("")});
  s.view_.goals = &s.goals_;
  for (int i = 0; i < n; ++i) {
    s.frames_[i].robot = i;
    s.frames_[i].swarm = &s.view_;
  }
  s.ir_hits_.resize(n);
  s.commands_.resize(n);
  s.payloads_.assign(n, 0);
  s.stats_.resize(n);
  s.positions_.resize(n);
  s.start_positions_.resize(n);
  s.in_->velocities.resize(n);
  s.touching_.resize(n);
  res.value = std::move(sim);
  return res;
}

void Simulation::sense() {
  const int n = spec_.robots;
  sensed_poses_ = poses_;
  sensed_headings_ = headings_;
  for (int i = 0; i < n; ++i) positions_[i] = poses_[i].position();
  caster_->set_robots(positions_);

  // IR: exact rays, then the Webots table and its relative noise
  const double noise = spec_.ir.noise_scale;
  const double gain = spec_.ir.gain;
  for (int i = 0; i < n; ++i) {
    SensorFrame& f = frames_[i];
    f.step = step_;
    caster_->cast_ir(i, poses_[i], headings_[i], ir_hits_[i]);
    for (int s = 0; s < kNumIr; ++s) {
      const IrHit& hit = ir_hits_[i][s];
      const IrResponse resp = hit.kind == IrHit::kNone ? no_hit_
                              : table_                 ? ir_response(spec_.ir.table, hit.distance_m)
                                                       : ir_response(hit.distance_m);
      double v = resp.value * gain;
      if (noise > 0.0) v *= 1.0 + noise * resp.relative_noise_sd * ir_rng_[i].normal();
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
    frames_[i].rab.push_back({j, range, angle, payloads_[j]});
    frames_[j].rab.push_back({i, range, wrap_angle(angle + kPi), payloads_[i]});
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
      auto& m = frames_[i].rab;
      std::sort(m.begin(), m.end(),
                [](const RabMessage& x, const RabMessage& y) { return x.sender < y.sender; });
    }
  } else {
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) consider(i, j);
  }
  // noise and loss per receiver, in sender order, from the receiver's own stream
  for (int i = 0; i < n; ++i) {
    auto& msgs = frames_[i].rab;
    Rng& rng = rab_rng_[i];
    size_t kept = 0;
    for (size_t k = 0; k < msgs.size(); ++k) {
      RabMessage m = msgs[k];
      if (rp.loss_probability > 0.0 && rng.bernoulli(rp.loss_probability)) continue;
      // the board's calibration (exact for offset 0, scale 1), never below 0
      double range = std::max(0.0, rp.range_offset_m + rp.range_scale * m.range_m);
      double bearing = m.bearing_rad - poses_[i].yaw_rad;  // world direction -> receiver frame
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
    broadcast_ = beliefs_;
    for (int i = 0; i < n; ++i)
      for (const RabMessage& m : frames_[i].rab) {
        if (correct_belief(beliefs_[i], broadcast_[m.sender], m.range_m, m.bearing_rad,
                           lp.cooperative))
          ++corrections_;
        else
          ++rejections_;
      }
    for (int i = 0; i < n; ++i) odometry_[i].set_pose(beliefs_[i].pose);
  }
  for (int i = 0; i < n; ++i) {
    const Pose2& b = beliefs_[i].pose;
    believed_sensed_[i] = b;
    believed_sensed_headings_[i] = {std::cos(b.yaw_rad), std::sin(b.yaw_rad)};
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
    Odometry& o = odometry_[i];
    PoseBelief& b = beliefs_[i];
    const double yaw_before = b.pose.yaw_rad;
    o.step(commands_[i].left_rad_s * dt, commands_[i].right_rad_s * dt, slip_rng_[i]);
    b.pose = o.pose();
    if (lp.mode == Localisation::kOdometryRab)
      propagate_covariance(b.cov, yaw_before, o.last_left_m(), o.last_right_m(),
                           o.believed_axle_m(), lp.cooperative);
    believed_[i] = b.pose;
    error_m += length(b.pose.position() - poses_[i].position());
  }
  error_sum_m_ += error_m / n;
  ++error_steps_;
}

PoseError Simulation::pose_error() const {
  PoseError e;
  if (!localised_) return e;
  if (error_steps_ > 0) e.mean_m = error_sum_m_ / error_steps_;
  for (int i = 0; i < spec_.robots; ++i) {
    e.final_m += length(believed_[i].position() - poses_[i].position());
    e.final_yaw_rad += std::abs(wrap_angle(believed_[i].yaw_rad - poses_[i].yaw_rad));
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
    WheelCommand& c = commands_[i];
    if (!std::isfinite(c.left_rad_s) || !std::isfinite(c.right_rad_s)) {
      ++health_.invalid_commands;
      c = {};
    }
    c.left_rad_s *= spec_.motors.wheel_gain;
    c.right_rad_s *= spec_.motors.wheel_gain;
    if (noise > 0.0) {
      c.left_rad_s *= wheel_rng_[i].uniform(1.0 - noise, 1.0 + noise);
      c.right_rad_s *= wheel_rng_[i].uniform(1.0 - noise, 1.0 + noise);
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
        ++health_.stalled_robots;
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
  const int substeps = std::max(1, static_cast<int>(std::ceil(max_speed * dt / max_travel)));
  const double h = dt / substeps;
  touching_now_.resize(n);
  for (auto& t : touching_now_) t.clear();
  for (int sub = 0; sub < substeps; ++sub) {
    for (int i = 0; i < n; ++i) {
      start_positions_[i] = poses_[i].position();
      poses_[i] = integrate_pose(poses_[i], headings_[i], vel[i], h);
      positions_[i] = poses_[i].position();
    }
    const ProjectionResult pr =
        world_->resolve(positions_, spec_.physics.contact_tolerance_m,
                        spec_.physics.max_projection_iterations, &in_->first_contacts);
    double depth = pr.max_depth_m;
    if (!pr.converged) {
      ++health_.unresolved_contacts;
      depth = stall_jammed_robots();
    }
    health_.max_penetration_m = std::max(health_.max_penetration_m, depth);
    health_.max_projection_passes = std::max(health_.max_projection_passes, pr.iterations);
    health_.projection_passes += pr.iterations;
    for (const Contact& c : in_->first_contacts) {
      touching_now_[c.a].push_back(c.b);
      if (c.b < n) touching_now_[c.b].push_back(c.a);
    }
    for (int i = 0; i < n; ++i) {
      // the path length includes the projection: it is the path the body really took
      stats_[i].distance_m += length(positions_[i] - start_positions_[i]);
      poses_[i].x_m = positions_[i].x;
      poses_[i].y_m = positions_[i].y;
    }
  }

  // contacts: a collision is a contact with a body the robot was not touching the step before
  const ArenaSpec& a = spec_.arena;
  for (int i = 0; i < n; ++i) {
    std::vector<int>& now = touching_now_[i];
    std::sort(now.begin(), now.end());
    now.erase(std::unique(now.begin(), now.end()), now.end());
    const std::vector<int>& before = touching_[i];
    for (int id : now)
      if (!std::binary_search(before.begin(), before.end(), id)) ++stats_[i].collisions;
    if (!now.empty()) ++stats_[i].contact_steps;
    touching_[i].swap(now);
    if (escaped(poses_[i], a)) ++health_.escaped_robots;
  }
}

}  // namespace swarm

#include "swarm/evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>

#include "swarm/archive.h"
#include "swarm/base.h"
#include "swarm/benchmark.h"

namespace swarm {

namespace {

void add_prefixed(Problems& out, Problems in, const std::string& prefix) {
  prefix_paths(in, prefix);
  out.insert(out.end(), in.begin(), in.end());
}
}  // namespace

Problems validate(const Experiment& e) {
  // (problems name the Experiment's fields; the config layer maps them to the job file's)
  Problems out;
  add_prefixed(out, validate(e.sim), "sim");
  add_prefixed(out, validate(e.network), "network");
  add_prefixed(out, validate(e.connectivity), "connectivity");
  if (e.connectivity.mode != ConnectivityMode::kNone && !e.sim.rab.enabled)
    out.push_back({"connectivity.mode", "needs R&B to be enabled (the layer hears team-mates)"});
  if (e.network.rab_inputs && !e.sim.rab.enabled)
    out.push_back({"network.rab_inputs", "needs R&B to be enabled"});
  // the elite and the rates are the GA's: other optimisers use only the population size
  Problems ga = validate(e.ga);
  if (e.optimizer.algorithm != Algorithm::kGa)
    ga.erase(std::remove_if(ga.begin(), ga.end(),
                            [](const Problem& p) { return p.path != "population"; }),
             ga.end());
  add_prefixed(out, ga, "ga");
  add_prefixed(out, validate(e.optimizer, e.ga), "optimizer");
  if (!e.initial_genes.empty()) {
    if (static_cast<int>(e.initial_genes.size()) != weight_count(e.network))
      out.push_back({"initial_genes", "has " + std::to_string(e.initial_genes.size()) +
                                          " genes, the network " +
                                          std::to_string(weight_count(e.network))});
    for (double g : e.initial_genes)
      if (!(g >= 0.0 && g <= 1.0)) {
        out.push_back({"initial_genes", "genes must be in [0, 1]"});
        break;
      }
  }
  check_in(out, "generations", e.generations, kGenerationsRange);
  check_in(out, "trials", e.trials, kTrialsRange);
  check_in(out, "steps", e.steps, kStepsRange);
  add_prefixed(out, validate(e.fitness, e.sim), "fitness");
  add_prefixed(out, validate(e.randomisation), "randomisation");
  if (e.optimizer.algorithm == Algorithm::kMapElites && !e.archive)
    out.push_back({"archive", "is required by map_elites (the descriptors and their bins)"});
  if (e.archive) {
    add_prefixed(out, validate(*e.archive), "archive");
    if (e.optimizer.algorithm != Algorithm::kMapElites)
      out.push_back({"archive", "is for map_elites only"});
    if (e.archive->resample > e.ga.population / 2)
      out.push_back({"archive.resample", "must be at most half the population (" +
                                             std::to_string(e.ga.population / 2) +
                                             "): a batch breeds new genomes too"});
  }
  if (e.validation) {
    add_prefixed(out, validate(*e.validation), "validation");
    if (e.optimizer.algorithm == Algorithm::kNsga2)
      out.push_back({"validation", "not for nsga2 (its result is a front, not one champion)"});
  }
  if (validate(e.sim.arena).empty()) add_prefixed(out, validate(e.mapping, e.sim.arena), "mapping");
  // the training set: its entries, then each arena one that the swarm and the map fit (the
  // generated arenas are valid by construction but may be small)
  add_prefixed(out, validate(e.training), "training");
  if (static_cast<int>(e.robot_counts.size()) > kMaxRobotCounts)
    out.push_back({"robot_counts", "at most " + std::to_string(kMaxRobotCounts) + " swarm sizes"});
  for (size_t k = 0; k < e.robot_counts.size(); ++k)
    if (e.robot_counts[k] < 1 || e.robot_counts[k] > e.sim.robots)
      out.push_back({"robot_counts", "swarm size " + std::to_string(k) + " must be in [1, " +
                                         std::to_string(e.sim.robots) + "] (the largest size)"});
  if (!out.empty()) return out;
  for (int k = 1; k < e.training.size(); ++k) {
    SimulationSpec sim = e.sim;
    sim.arena = e.training.at(k);
    Problems more;
    add_prefixed(more, validate(sim), "sim");
    if (validate(sim.arena).empty()) add_prefixed(more, validate(e.mapping, sim.arena), "mapping");
    for (Problem& p : more) {
      p.message = "arena " + std::to_string(k) + " (" + sim.arena.name + "): " + p.message;
      out.push_back(p);
    }
  }
  return out;
}

Problems validate(const Randomisation& r) {
  Problems out;
  auto range = [&](const double* v, const Range& in, const char* path) {
    check_pair_in(out, path, v[0], v[1], in);
  };
  using R = Randomisation;
  range(r.ir_gain, R::kIrGainRange, "ir_gain");
  range(r.ir_noise_scale, R::kIrNoiseScaleRange, "ir_noise_scale");
  range(r.wheel_gain, R::kWheelGainRange, "wheel_gain");
  range(r.wheel_noise, R::kWheelNoiseRange, "wheel_noise");
  range(r.rab_range_noise_m, R::kRabRangeNoiseRange, "rab_range_noise_m");
  range(r.rab_loss, R::kRabLossRange, "rab_loss");
  return out;
}

SimulationSpec randomised(const SimulationSpec& sim, const Randomisation& r, uint64_t seed) {
  if (!r.enabled) return sim;
  SimulationSpec s = sim;
  Rng rng(derive_seed(seed, {stream_id(Stream::kRandomisation)}));
  auto draw = [&](const double* v) { return rng.uniform(v[0], v[1]); };
  s.ir.gain = draw(r.ir_gain);
  s.ir.noise_scale = draw(r.ir_noise_scale);
  s.motors.wheel_gain = draw(r.wheel_gain);
  s.motors.wheel_noise_fraction = draw(r.wheel_noise);
  s.rab.range_noise_sd_m = draw(r.rab_range_noise_m);
  s.rab.loss_probability = draw(r.rab_loss);
  return s;
}

void run_tasks(const std::vector<std::function<void()>>& tasks, const TaskRunner& run) {
  if (run)
    run(tasks);
  else
    for (const auto& task : tasks) task();
}

uint64_t trial_seed(uint64_t job_seed, int generation, int genome, int trial) {
  return derive_seed(job_seed, {stream_id(Stream::kTrial), static_cast<uint64_t>(generation),
                                static_cast<uint64_t>(genome), static_cast<uint64_t>(trial)});
}

uint64_t ga_seed(uint64_t job_seed, int generation) {
  return derive_seed(job_seed, {stream_id(Stream::kGa), static_cast<uint64_t>(generation)});
}

namespace {
constexpr EnumName<TrialFailure> kFailureNames[] = {
    {TrialFailure::kNone, "none"},
    {TrialFailure::kInvalidCommand, "invalid_command"},
    {TrialFailure::kEscaped, "escaped_arena"},
    {TrialFailure::kNoStartPoses, "no_start_poses"}};
}  // namespace

const char* failure_name(TrialFailure f) {
  return name_of(kFailureNames, f);
}

int ArenaSet::size() const {
  int n = static_cast<int>(fixed.size());
  for (const RoomsParams& g : generated) n += g.count;
  return n;
}

ArenaSpec ArenaSet::at(int k) const {
  SWARM_ASSERT(k >= 0 && k < size(), "an arena index outside the set");
  if (k < static_cast<int>(fixed.size())) return fixed[k];
  k -= static_cast<int>(fixed.size());
  for (const RoomsParams& g : generated) {
    if (k < g.count) return generate_rooms(g, k);
    k -= g.count;
  }
  throw AssertionFailure("ArenaSet::at: unreachable");  // (size() counts what the loops see)
}

Problems validate(const ArenaSet& set) {
  Problems out;
  for (size_t k = 0; k < set.generated.size(); ++k)
    add_prefixed(out, validate(set.generated[k]), "generated[" + std::to_string(k) + "]");
  if (out.empty() && set.size() > kMaxTrainingArenas)
    out.push_back({"size", "at most " + std::to_string(kMaxTrainingArenas) + " arenas in all"});
  return out;
}

int trial_arena(const Experiment& e, int generation, int trial) {
  const int n = e.training.size();
  if (n <= 1) return 0;
  return static_cast<int>(
      derive_seed(e.seed, {stream_id(Stream::kArena), static_cast<uint64_t>(generation),
                           static_cast<uint64_t>(trial)}) %
      static_cast<uint64_t>(n));
}

int trial_robots(const Experiment& e, int generation, int trial) {
  const int n = static_cast<int>(e.robot_counts.size());
  if (n == 0) return e.sim.robots;
  if (n == 1) return e.robot_counts[0];
  return e.robot_counts[derive_seed(e.seed, {stream_id(Stream::kSwarmSize),
                                             static_cast<uint64_t>(generation),
                                             static_cast<uint64_t>(trial)}) %
                        static_cast<uint64_t>(n)];
}

ArenaSpec trial_arena_spec(const Experiment& e, int generation, int trial) {
  return e.training.empty() ? e.sim.arena : e.training.at(trial_arena(e, generation, trial));
}

ExperimentModel::ExperimentModel(const Experiment& e) : e_(e) {
  if (e.training.empty()) {
    arenas_.push_back(e.sim.arena);
  } else {
    for (int k = 0; k < e.training.size(); ++k) arenas_.push_back(e.training.at(k));
  }
  for (const ArenaSpec& a : arenas_) {
    truths_.push_back(ground_truth_occupancy(make_grid(a, e.mapping.resolution_m), a));
    SimulationSpec spec = e.sim;
    spec.arena = a;
    auto model = SimulationModel::create(spec);
    models_.push_back(model.ok() ? std::move(model.value) : nullptr);
  }
}

void set_connectivity(Experiment& e, const ConnectivityParams& p) {
  e.connectivity = p;
  if (p.mode != ConnectivityMode::kNone) e.sim.rab.enabled = true;
}

bool fitness_reads_map(FitnessKind kind) {
  return kind == FitnessKind::kCoverage || kind == FitnessKind::kExploration;
}

namespace {
bool describes_by(const Experiment& e, std::initializer_list<Descriptor> any) {
  if (!e.archive) return false;
  for (Descriptor d : e.archive->descriptors)
    if (std::find(any.begin(), any.end(), d) != any.end()) return true;
  return false;
}
}  // namespace

bool reads_map(const Experiment& e) {
  return fitness_reads_map(e.fitness.kind) || e.optimizer.algorithm == Algorithm::kNsga2 ||
         e.network.map.sectors > 0 ||
         describes_by(e, {Descriptor::kCoverage, Descriptor::kLcnMean, Descriptor::kOverlapRate});
}

namespace {
// Samples the tracker's coverage at the end of each of its intervals (it is registered before
// this one, so it has sampled this step).
class CoverageCurve final : public StepObserver {
 public:
  explicit CoverageCurve(const ExplorationTracker* tracker) : tracker_(tracker) {}
  void rebind(const ExplorationTracker* tracker) { tracker_ = tracker; }
  void on_step(const Simulation&) override {
    if (++steps_ % kCoverageCurveSteps == 0)
      values.push_back(static_cast<float>(tracker_->last_coverage()));
  }
  std::vector<float> values;

 private:
  const ExplorationTracker* tracker_;
  int steps_ = 0;
};
// The mean distance of a robot to the swarm's centroid, over the steps (true poses).
class DispersionTracker final : public StepObserver {
 public:
  void on_step(const Simulation& sim) override {
    const std::vector<Pose2>& p = sim.poses();
    if (p.empty()) return;
    double cx = 0.0, cy = 0.0;
    for (const Pose2& q : p) {
      cx += q.x_m;
      cy += q.y_m;
    }
    const double n = static_cast<double>(p.size());
    cx /= n;
    cy /= n;
    double d = 0.0;
    for (const Pose2& q : p) d += std::hypot(q.x_m - cx, q.y_m - cy);
    sum_m_ += d / n;
    ++steps_;
  }
  double mean_m() const { return steps_ ? sum_m_ / static_cast<double>(steps_) : 0.0; }

 private:
  double sum_m_ = 0.0;
  int64_t steps_ = 0;
};

// Calls the observer it is pointed at, if any (the caller's, which a trial's copy does not keep).
class ForwardingObserver final : public StepObserver {
 public:
  void on_step(const Simulation& sim) override {
    if (target) target->on_step(sim);
  }
  StepObserver* target = nullptr;
};

static_assert(kCoverageCurveSteps == ExplorationTracker::kDefaultIntervalSteps,
              "the curve samples where the tracker does");
}  // namespace

// What a trial holds, in the order its observers run (the simulation's observers point here).
struct Trial::Parts {
  ControllerFactory controllers;
  SimulationSpec spec;
  int arena = 0;
  bool placed = false;
  std::unique_ptr<Simulation> sim;
  std::optional<SharedMapper> mapper;
  ConnectivityTracker links;
  std::optional<ExplorationTracker> exploration;
  std::optional<FieldMetricsTracker> field;
  std::optional<CoverageCurve> curve;
  std::unique_ptr<FitnessFunction> fitness;
  ForwardingObserver observer;
  std::optional<DispersionTracker> dispersion;
  std::function<void(Simulation&)> physics;  // empty: ours
  // what the fitness reads: this trial's own trackers
  TrialTrackers trackers(const std::vector<uint8_t>& truth) const {
    return {mapper ? &*mapper : nullptr, &links, &truth, exploration ? &*exploration : nullptr};
  }
};

Trial::Trial(const ExperimentModel& m, const ControllerFactory& controllers, uint64_t seed,
             TrialOutputs outputs, int arena, int robots)
    : m_(&m), p_(std::make_unique<Parts>()) {
  SWARM_ASSERT(arena >= 0 && arena < m.num_arenas(), "run_trial: no such arena");
  SWARM_ASSERT(robots >= 0, "run_trial: robots >= 0 (0: the spec's)");
  SWARM_ASSERT(static_cast<bool>(controllers), "run_trial needs controllers");
  const Experiment& e = m.experiment();
  Parts& p = *p_;
  p.controllers = controllers;
  p.arena = arena;
  p.spec = randomised(e.sim, e.randomisation, seed);
  p.spec.arena = m.arena(arena);
  p.spec.seed = seed;
  if (robots > 0) p.spec.robots = robots;
  auto created = Simulation::create(p.spec, controllers, m.simulation_model(arena));
  // placement can fail for an unlucky seed in a crowded spawn region: a failed trial
  if (!created.ok()) return;
  p.placed = true;
  p.sim = std::move(created.value);
  if (outputs.initial_poses) *outputs.initial_poses = p.sim->poses();
  const std::vector<uint8_t>& truth = m.truth(arena);
  // the map costs more than the simulation: build it only where something reads it
  if (reads_map(e) || outputs.grid || outputs.map_metrics || outputs.coverage_curve) {
    p.mapper.emplace(p.spec.arena, e.mapping, p.spec.epuck, p.spec.ir);
    p.mapper->mark_footprints(p.sim->poses());
    p.exploration.emplace(*p.mapper, p.links, truth);
    // the overlap costs a footprint per robot and step: only where the map is looked at
    p.field.emplace(
        p.spec.arena, e.mapping.resolution_m, p.spec.epuck.body_radius_m, p.spec.rab.range_m,
        &*p.exploration,
        outputs.map_metrics || outputs.grid || describes_by(e, {Descriptor::kOverlapRate}),
        ExplorationTracker::kDefaultIntervalSteps);
    if (outputs.coverage_curve) p.curve.emplace(&*p.exploration);
  }
  p.fitness = make_fitness(e.fitness, p.spec, p.trackers(truth));
  p.observer.target = outputs.observer;
  if (describes_by(e, {Descriptor::kDispersion})) p.dispersion.emplace();
  wire();
  if (outputs.physics) p.physics = outputs.physics(*p.sim);
}

Trial::Trial(const Trial& o) : m_(o.m_), p_(std::make_unique<Parts>()) {
  const Parts& q = *o.p_;
  SWARM_ASSERT(!q.physics, "a trial on another engine's physics is not copied");
  Parts& p = *p_;
  p.controllers = q.controllers;
  p.spec = q.spec;
  p.arena = q.arena;
  p.placed = q.placed;
  if (!p.placed) return;
  auto created = Simulation::create(p.spec, p.controllers, q.sim->model());
  SWARM_ASSERT(created.ok(), "a trial's spec builds again");
  p.sim = std::move(created.value);
  p.sim->restore(q.sim->state());
  p.mapper = q.mapper;
  p.links = q.links;
  p.exploration = q.exploration;
  if (p.exploration) p.exploration->rebind(*p.mapper, p.links);
  p.field = q.field;
  if (p.field) p.field->rebind(&*p.exploration);
  p.curve = q.curve;
  if (p.curve) p.curve->rebind(&*p.exploration);
  p.fitness = q.fitness->clone(p.trackers(m_->truth(p.arena)));
  p.dispersion = q.dispersion;
  wire();
}

Trial::~Trial() = default;

// the observers in the order they run: the map first, the trackers that read it, the fitness,
// the caller's, then the descriptors'
void Trial::wire() {
  Parts& p = *p_;
  if (p.mapper) {
    p.sim->add_observer(&*p.mapper);
    p.sim->set_shared_map(&*p.mapper);
  }
  p.sim->add_observer(&p.links);
  if (p.exploration) p.sim->add_observer(&*p.exploration);
  if (p.field) p.sim->add_observer(&*p.field);
  if (p.curve) p.sim->add_observer(&*p.curve);
  p.sim->add_observer(p.fitness.get());
  p.sim->add_observer(&p.observer);
  if (p.dispersion) p.sim->add_observer(&*p.dispersion);
}

bool Trial::ok() const {
  return p_->placed;
}

bool Trial::done() const {
  const Parts& p = *p_;
  return !p.placed || p.sim->steps_done() >= m_->experiment().steps || p.sim->health().failed();
}

void Trial::step() {
  Parts& p = *p_;
  SWARM_ASSERT(p.placed, "a trial whose robots were not placed does not step");
  if (p.physics)
    p.physics(*p.sim);
  else
    p.sim->step();
}

void Trial::run() {
  while (!done()) step();
}

void Trial::run_to(int64_t step_k) {
  while (!done() && p_->sim->steps_done() < step_k) step();
}

Simulation& Trial::simulation() {
  SWARM_ASSERT(p_->placed, "a trial whose robots were not placed has no simulation");
  return *p_->sim;
}

const Simulation& Trial::simulation() const {
  SWARM_ASSERT(p_->placed, "a trial whose robots were not placed has no simulation");
  return *p_->sim;
}

const SharedMapper* Trial::mapper() const {
  return p_->mapper ? &*p_->mapper : nullptr;
}

const std::vector<float>& Trial::coverage_curve() const {
  static const std::vector<float> kNone;
  return p_->curve ? p_->curve->values : kNone;
}

void Trial::set_observer(StepObserver* observer) {
  p_->observer.target = observer;
}

void Trial::branch(const ControllerFactory& then, int draw) {
  SWARM_ASSERT(draw >= 0, "a branch's draw is 0 (the run's) or from 1");
  Simulation& sim = simulation();
  SimulationState s = sim.snapshot();
  const uint64_t seed = draw == 0
                            ? p_->spec.seed
                            : derive_seed(p_->spec.seed, {stream_id(Stream::kBranch),
                                                          static_cast<uint64_t>(sim.steps_done()),
                                                          static_cast<uint64_t>(draw)});
  if (draw > 0) reseed_noise(s, seed);
  if (then) replace_controllers(s, then, seed);
  sim.restore(s);
}

TrialResult Trial::result() const {
  const Parts& p = *p_;
  TrialResult res;
  res.arena = p.arena;
  res.robots = p.spec.robots;
  if (!p.placed) {
    res.failure = TrialFailure::kNoStartPoses;
    return res;
  }
  const Simulation& sim = *p.sim;
  res.health = sim.health();
  res.dispersion_m = p.dispersion ? p.dispersion->mean_m() : 0.0;
  if (p.mapper) {
    res.mapped = true;
    res.map = score_map(p.mapper->grid(), m_->truth(p.arena));
    res.coverage_while_connected = p.exploration->value();
    res.field = p.field->result();
  }
  res.connected_fraction = p.links.fraction();
  res.layer_intervention = connectivity_intervention_share(sim);
  res.pose_error = sim.pose_error();
  for (const RobotStats& s : sim.robot_stats()) res.path_length_m.push_back(s.distance_m);
  if (res.health.invalid_commands > 0) {
    res.failure = TrialFailure::kInvalidCommand;
  } else if (res.health.escaped_robots > 0) {
    res.failure = TrialFailure::kEscaped;
  } else {
    res.fitness = p.fitness->result();
    if (!std::isfinite(res.fitness)) {
      res.fitness = 0.0;
      res.failure = TrialFailure::kInvalidCommand;
    }
  }
  return res;
}

TrialResult run_trial(const ExperimentModel& m, const ControllerFactory& controllers, uint64_t seed,
                      TrialOutputs outputs, int arena, int robots) {
  Trial trial(m, controllers, seed, outputs, arena, robots);
  trial.run();
  TrialResult res = trial.result();
  if (outputs.grid && trial.mapper()) *outputs.grid = trial.mapper()->grid();
  if (outputs.coverage_curve && trial.ok()) *outputs.coverage_curve = trial.coverage_curve();
  return res;
}

TrialResult run_trial(const Experiment& e, const ControllerFactory& controllers, uint64_t seed,
                      TrialOutputs outputs) {
  return run_trial(ExperimentModel(e), controllers, seed, outputs);
}

ControllerFactory genome_controllers(const Experiment& e, const Genome& genes) {
  auto net = std::make_shared<const NeuralNetwork>(e.network, weights_from_genes(e.network, genes));
  return with_connectivity(
      neural_controllers(net, e.sim.epuck, RabInputScale{e.sim.rab.range_m, 0}), e.connectivity,
      e.sim.epuck, e.sim.rab.range_m, e.sim.physics.control_period_s);
}

GenomeResult evaluate_genome(const ExperimentModel& m, const Genome& genes, int generation,
                             int index, TrialOutputs outputs) {
  const Experiment& e = m.experiment();
  GenomeResult g;
  const ControllerFactory controllers = genome_controllers(e, genes);
  double sum = 0.0;
  for (int t = 0; t < e.trials; ++t) {
    TrialResult r = run_trial(m, controllers, trial_seed(e.seed, generation, index, t), outputs,
                              trial_arena(e, generation, t), trial_robots(e, generation, t));
    if (r.failure != TrialFailure::kNone) ++g.failed_trials;
    sum += r.fitness;
    g.trials.push_back(std::move(r));
  }
  // one failed trial makes the genome the worst: a controller that breaks the physics is unfit
  g.fitness = g.failed_trials > 0 ? 0.0 : sum / e.trials;
  return g;
}

std::vector<GenomeResult> SerialEvaluator::evaluate(const ExperimentModel& m, int generation,
                                                    const std::vector<Genome>& genomes) {
  std::vector<GenomeResult> out;
  for (size_t i = 0; i < genomes.size(); ++i)
    out.push_back(evaluate_genome(m, genomes[i], generation, static_cast<int>(i)));
  return out;
}

}  // namespace swarm

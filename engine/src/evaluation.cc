#include "swarm/evaluation.h"

#include <cmath>
#include <memory>
#include <string>

namespace swarm {

namespace {

void add_prefixed(Problems& out, Problems in, const std::string& prefix) {
  prefix_paths(in, prefix);
  out.insert(out.end(), in.begin(), in.end());
}
}  // namespace

Problems validate(const Experiment& e) {
  Problems out = validate(e.sim);
  add_prefixed(out, validate(e.network), "controller");
  add_prefixed(out, validate(e.ga), "evolution");
  if (e.generations < 1 || e.generations > kMaxGenerations)
    out.push_back(
        {"evolution.generations", "must be in [1, " + std::to_string(kMaxGenerations) + "]"});
  if (e.trials < 1 || e.trials > kMaxTrials)
    out.push_back({"evaluation.trials", "must be in [1, " + std::to_string(kMaxTrials) + "]"});
  if (e.steps < 1 || e.steps > kMaxSteps)
    out.push_back({"evaluation.steps", "must be in [1, " + std::to_string(kMaxSteps) + "]"});
  add_prefixed(out, validate(e.fitness, e.sim), "fitness");
  if (validate(e.sim.arena).empty()) add_prefixed(out, validate(e.mapping, e.sim.arena), "mapping");
  return out;
}

uint64_t trial_seed(uint64_t job_seed, int generation, int genome, int trial) {
  return derive_seed(job_seed, {stream_id(Stream::kTrial), static_cast<uint64_t>(generation),
                                static_cast<uint64_t>(genome), static_cast<uint64_t>(trial)});
}

uint64_t ga_seed(uint64_t job_seed, int generation) {
  return derive_seed(job_seed, {stream_id(Stream::kGa), static_cast<uint64_t>(generation)});
}

const char* failure_name(TrialFailure f) {
  switch (f) {
    case TrialFailure::kNone:
      return "none";
    case TrialFailure::kInvalidCommand:
      return "invalid_command";
    case TrialFailure::kEscaped:
      return "escaped_arena";
    case TrialFailure::kNoStartPoses:
      return "no_start_poses";
  }
  return "?";
}

ExperimentModel::ExperimentModel(const Experiment& e)
    : e_(e),
      truth_(ground_truth_occupancy(make_grid(e.sim.arena, e.mapping.resolution_m), e.sim.arena)) {}

bool fitness_reads_map(FitnessKind kind) {
  return kind == FitnessKind::kCoverage;
}

TrialResult run_trial(const ExperimentModel& m, const ControllerFactory& controllers, uint64_t seed,
                      TrialOutputs outputs) {
  const Experiment& e = m.experiment();
  TrialResult res;
  SimulationSpec spec = e.sim;
  spec.seed = seed;
  auto created = Simulation::create(spec, controllers);
  if (!created.ok()) {
    // placement can fail for an unlucky seed in a crowded spawn region: a failed trial
    res.failure = TrialFailure::kNoStartPoses;
    return res;
  }
  Simulation& sim = *created.value;
  if (outputs.initial_poses) *outputs.initial_poses = sim.poses();
  // the map costs more than the simulation: build it only where something reads it
  std::unique_ptr<SharedMapper> mapper;
  if (fitness_reads_map(e.fitness.kind) || outputs.grid || outputs.map_metrics) {
    mapper = std::make_unique<SharedMapper>(spec.arena, e.mapping, spec.epuck, spec.ir);
    mapper->mark_footprints(sim.poses());
    sim.add_observer(mapper.get());
  }
  ConnectivityTracker links;
  auto fitness = make_fitness(e.fitness, spec, mapper.get(), &links, &m.truth());
  sim.add_observer(&links);
  sim.add_observer(fitness.get());
  if (outputs.observer) sim.add_observer(outputs.observer);
  for (int k = 0; k < e.steps; ++k) {
    sim.step();
    if (sim.health().failed()) break;  // a broken trial is not worth finishing
  }
  res.health = sim.health();
  if (mapper) {
    res.mapped = true;
    res.map = score_map(mapper->grid(), m.truth());
  }
  res.connected_fraction = links.fraction();
  for (const RobotStats& s : sim.robot_stats()) res.path_length_m.push_back(s.distance_m);
  if (res.health.invalid_commands > 0) {
    res.failure = TrialFailure::kInvalidCommand;
  } else if (res.health.escaped_robots > 0) {
    res.failure = TrialFailure::kEscaped;
  } else {
    res.fitness = fitness->result();
    if (!std::isfinite(res.fitness)) {
      res.fitness = 0.0;
      res.failure = TrialFailure::kInvalidCommand;
    }
  }
  if (outputs.grid && mapper) *outputs.grid = mapper->grid();
  return res;
}

TrialResult run_trial(const Experiment& e, const ControllerFactory& controllers, uint64_t seed,
                      TrialOutputs outputs) {
  return run_trial(ExperimentModel(e), controllers, seed, outputs);
}

ControllerFactory genome_controllers(const Experiment& e, const Genome& genes) {
  auto net = std::make_shared<const NeuralNetwork>(e.network, weights_from_genes(e.network, genes));
  return neural_controllers(net, e.sim.epuck);
}

GenomeResult evaluate_genome(const ExperimentModel& m, const Genome& genes, int generation,
                             int index, TrialOutputs outputs) {
  const Experiment& e = m.experiment();
  GenomeResult g;
  const ControllerFactory controllers = genome_controllers(e, genes);
  double sum = 0.0;
  for (int t = 0; t < e.trials; ++t) {
    TrialResult r = run_trial(m, controllers, trial_seed(e.seed, generation, index, t), outputs);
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

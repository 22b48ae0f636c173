// The fitness functions (formulas in README.md). Each is an observer accumulating over one trial;
// result() gives the trial's fitness, >= 0, where 0 is the worst.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "swarm/base.h"
#include "swarm/mapping.h"
#include "swarm/simulation.h"

namespace swarm {

enum class FitnessKind {
  kFloreano,
  kFloreanoProgress,
  kReportFinal,
  kGradedComms,
  kCoverage,
  kExploration
};

struct FitnessSpec {
  FitnessKind kind = FitnessKind::kReportFinal;
  // graded_comms: full reward up to soft_range_m (rising linearly from 0), a cosine fall-off to
  // 0 at max_range_m (0 = the R&B range), 0 beyond
  double soft_range_m = 0.3;
  double max_range_m = 0.0;
  // graded_comms: multiply by the progress term pos_y as report_final does
  bool progress = true;
  // exploration: E times (the share of steps connected)^connected_power. E rewards only the
  // floor explored while connected, so a swarm that splits once little floor is left loses
  // nothing; a power > 0 makes every step apart cost (0: E alone, as before)
  double connected_power = 0.0;
};
constexpr double kMaxConnectedPower = 8.0;
constexpr Range kConnectedPowerRange = closed(0, kMaxConnectedPower);

const char* fitness_name(FitnessKind kind);
// false if `name` is not one of floreano, floreano_progress, report_final, graded_comms,
// coverage, exploration
bool parse_fitness_name(const std::string& name, FitnessKind& kind);

Problems validate(const FitnessSpec& spec, const SimulationSpec& sim);

// The trial's own observers a fitness may read (registered before it; null where absent).
struct TrialTrackers {
  const SharedMapper* mapper = nullptr;  // coverage
  const ConnectivityTracker* links = nullptr;
  const std::vector<uint8_t>* truth = nullptr;
  const ExplorationTracker* exploration = nullptr;  // exploration
};

class FitnessFunction : public StepObserver {
 public:
  virtual double result() const = 0;
  // A copy with what it summed so far that reads `trackers` (a trial's snapshot: the copy's).
  virtual std::unique_ptr<FitnessFunction> clone(const TrialTrackers& trackers) const = 0;
};

// Builds the function for one trial. coverage needs the mapper, links and truth; exploration its
// tracker (fitness_reads_map() says which).
std::unique_ptr<FitnessFunction> make_fitness(const FitnessSpec& spec, const SimulationSpec& sim,
                                              const TrialTrackers& trackers);

// The per-robot per-step terms, exposed for tests.
namespace fitness_terms {
// Floreano & Mondada: V (1 - sqrt(dV)) (1 - i), wheel speeds normalised to [-1, 1].
double floreano(double left, double right, double max_ir_normalised);
// Report eq. 2.2 motion terms with speeds mapped to [0, 1] (0 full reverse, 0.5 stop).
double report_motion(double left, double right, double max_ir_normalised);
// Normalised progress through the arena along y, in [0, 1].
double progress(double y_m, const ArenaSpec& arena);
// graded communication reward at centre distance d
double graded(double d_m, double soft_m, double max_m);
}  // namespace fitness_terms

}  // namespace swarm

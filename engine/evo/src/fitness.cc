#include "swarm/fitness.h"

#include <algorithm>
#include <cmath>

#include "swarm/base.h"

namespace swarm {

namespace {
constexpr EnumName<FitnessKind> kFitnessNames[] = {
    {FitnessKind::kFloreano, "floreano"},
    {FitnessKind::kFloreanoProgress, "floreano_progress"},
    {FitnessKind::kReportFinal, "report_final"},
    {FitnessKind::kGradedComms, "graded_comms"},
    {FitnessKind::kCoverage, "coverage"},
    {FitnessKind::kExploration, "exploration"}};
}  // namespace

const char* fitness_name(FitnessKind k) {
  return name_of(kFitnessNames, k);
}

bool parse_fitness_name(const std::string& name, FitnessKind& kind) {
  return value_of(kFitnessNames, name, kind);
}

Problems validate(const FitnessSpec& f, const SimulationSpec& sim) {
  Problems out;
  const bool comms = f.kind == FitnessKind::kReportFinal || f.kind == FitnessKind::kGradedComms ||
                     f.kind == FitnessKind::kCoverage || f.kind == FitnessKind::kExploration;
  if (comms && !sim.rab.enabled && sim.robots > 1)
    out.push_back({"name", std::string(fitness_name(f.kind)) + " needs R&B (sensors.rab.enabled)"});
  if (check_in(out, "connected_power", f.connected_power, kConnectedPowerRange) &&
      f.connected_power != 0.0 && f.kind != FitnessKind::kExploration)
    out.push_back({"connected_power", "only for fitness \"exploration\""});
  if (f.kind == FitnessKind::kGradedComms) {
    const double max_m = f.max_range_m > 0 ? f.max_range_m : sim.rab.range_m;
    if (!std::isfinite(f.soft_range_m) || !(f.soft_range_m > 0.0))
      out.push_back({"soft_range_m", "must be > 0"});
    else if (!std::isfinite(max_m) || !(max_m > f.soft_range_m))
      out.push_back({"max_range_m", "must be greater than soft_range_m"});
    else if (max_m > sim.rab.range_m + 1e-12)
      out.push_back({"max_range_m", "must not exceed the R&B range"});
  }
  return out;
}

namespace fitness_terms {

double floreano(double l, double r, double i) {
  const double v = 0.5 * (std::abs(l) + std::abs(r));
  const double dv = 0.5 * std::abs(l - r);
  return v * (1.0 - std::sqrt(dv)) * (1.0 - i);
}

double report_motion(double l, double r, double i) {
  const double vl = 0.5 * (l + 1.0), vr = 0.5 * (r + 1.0);
  return 0.5 * (vl + vr) * (1.0 - std::sqrt(std::abs(vl - vr))) * (1.0 - i);
}

double progress(double y, const ArenaSpec& a) {
  return std::clamp((y - a.y_min_m) / (a.y_max_m - a.y_min_m), 0.0, 1.0);
}

double graded(double d, double soft, double max) {
  if (d <= soft) return d / soft;
  if (d >= max) return 0.0;
  return 0.5 * (1.0 + std::cos(kPi * (d - soft) / (max - soft)));
}

}  // namespace fitness_terms

namespace {

// Mean over steps and robots of a per-robot per-step term.
class StepMean : public FitnessFunction {
 public:
  StepMean(FitnessSpec spec, const SimulationSpec& sim) : spec_(spec), sim_(sim) {
    max_range_m_ = spec.max_range_m > 0 ? spec.max_range_m : sim.rab.range_m;
  }
  void on_step(const Simulation& s) override {
    const double wmax = sim_.epuck.max_wheel_speed_rad_s;
    const int n = s.num_robots();
    for (int i = 0; i < n; ++i) {
      const WheelCommand& c = s.commands()[i];
      const double l = wmax > 0 ? c.left_rad_s / wmax : 0.0;
      const double r = wmax > 0 ? c.right_rad_s / wmax : 0.0;
      const auto& ir = s.frames()[i].ir_raw;
      const double imax = *std::max_element(ir.begin(), ir.end()) / kIrMaxValue;
      sum_ += term(s, i, l, r, imax);
    }
    count_ += n;
  }
  double result() const override { return count_ ? sum_ / count_ : 0.0; }
  std::unique_ptr<FitnessFunction> clone(const TrialTrackers&) const override {
    return std::make_unique<StepMean>(*this);
  }

 private:
  double comms(const Simulation& s, int i) const {
    const int n = s.num_robots();
    if (n <= 1) return 1.0;
    double sum = 0.0;
    for (const RabMessage& m : s.frames()[i].rab) {
      if (spec_.kind == FitnessKind::kGradedComms)
        sum += fitness_terms::graded(m.range_m, spec_.soft_range_m, max_range_m_);
      else
        sum += std::clamp(m.range_m / sim_.rab.range_m, 0.0, 1.0);
    }
    return sum / (n - 1);
  }

  double term(const Simulation& s, int i, double l, double r, double imax) const {
    using namespace fitness_terms;
    const double y = s.poses()[i].y_m;
    switch (spec_.kind) {
      case FitnessKind::kFloreano:
        return floreano(l, r, imax);
      case FitnessKind::kFloreanoProgress:
        return floreano(l, r, imax) * progress(y, sim_.arena);
      case FitnessKind::kReportFinal:
        return report_motion(l, r, imax) * comms(s, i) * progress(y, sim_.arena);
      case FitnessKind::kGradedComms:
        return report_motion(l, r, imax) * comms(s, i) *
               (spec_.progress ? progress(y, sim_.arena) : 1.0);
      case FitnessKind::kCoverage:
      case FitnessKind::kExploration:
        return 0.0;  // (not step means: see below)
    }
    return 0.0;
  }

  FitnessSpec spec_;
  SimulationSpec sim_;
  double max_range_m_ = 0.0;
  double sum_ = 0.0;
  int64_t count_ = 0;
};

// Explored share of the free floor at the end, times the share of steps the swarm was connected.
class Coverage : public FitnessFunction {
 public:
  explicit Coverage(const TrialTrackers& t) : t_(t) {}
  void on_step(const Simulation&) override {}
  double result() const override {
    return score_map(t_.mapper->grid(), *t_.truth).coverage * t_.links->fraction();
  }
  std::unique_ptr<FitnessFunction> clone(const TrialTrackers& t) const override {
    return std::make_unique<Coverage>(t);
  }

 private:
  TrialTrackers t_;
};

// The free floor explored while the swarm was connected (ExplorationTracker's E), times the
// connected share of steps to connected_power.
class Exploration : public FitnessFunction {
 public:
  Exploration(const TrialTrackers& t, double power) : t_(t), power_(power) {}
  void on_step(const Simulation&) override {}
  double result() const override {
    const double e = std::max(0.0, t_.exploration->value());
    return power_ == 0.0 ? e : e * std::pow(t_.links->fraction(), power_);
  }
  std::unique_ptr<FitnessFunction> clone(const TrialTrackers& t) const override {
    return std::make_unique<Exploration>(t, power_);
  }

 private:
  TrialTrackers t_;
  double power_;
};

}  // namespace

std::unique_ptr<FitnessFunction> make_fitness(const FitnessSpec& spec, const SimulationSpec& sim,
                                              const TrialTrackers& trackers) {
  SWARM_ASSERT(
      spec.kind != FitnessKind::kCoverage || (trackers.mapper && trackers.truth && trackers.links),
      "coverage needs the trial's mapper, ground truth and links");
  SWARM_ASSERT(spec.kind != FitnessKind::kExploration || trackers.exploration,
               "exploration needs the trial's exploration tracker");
  if (spec.kind == FitnessKind::kCoverage) return std::make_unique<Coverage>(trackers);
  if (spec.kind == FitnessKind::kExploration)
    return std::make_unique<Exploration>(trackers, spec.connected_power);
  return std::make_unique<StepMean>(spec, sim);
}

}  // namespace swarm

// Tests for server/export/epuck2_export.cc through the module it writes: the exported C of one
// shipped genome (SWARM_EXPORTED_GENOME, generated at build time by `swarmmap export`) built
// natively and linked here. Its outputs against our controller's on frames of our simulation,
// and the module driving our robots against the genome itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "config/genome_json.h"
#include "config/job_json.h"
#include "export/epuck2_export.h"
#include "swarm/arena.h"
#include "swarm/benchmark.h"
#include "swarm/controller.h"
#include "swarm/evaluation.h"

extern "C" {
#include "swarm_controller.h"
}

namespace swarm {
namespace {

// The genome as exported: with the layer given to `swarmmap export --connectivity`, if any.
config::GenomeFile genome() {
  auto g = config::load_builtin_genome(SWARM_EXPORTED_GENOME);
  EXPECT_TRUE(g.ok());
  const std::string layer = SWARM_EXPORTED_CONNECTIVITY;
  if (!layer.empty()) {
    EXPECT_TRUE(config::connectivity_from_text(layer, g.value.job.connectivity).empty()) << layer;
    g.value.job.sim.rab.enabled = true;
  }
  return g.value;
}

// What get_calibrated_prox() would read for a simulated reading: the ADC's whole counts, less
// the reading with nothing in range.
int calibrated_prox(double raw) {
  return static_cast<int>(std::lround(raw - exporter::kProxNoReturnRaw));
}

// The module's view of one frame.
struct ModuleInputs {
  int prox[SMC_NUM_PROX];
  smc_rab_message rab[64];
  int rab_count = 0;
  float map[SMC_NUM_MAP_INPUTS > 0 ? SMC_NUM_MAP_INPUTS : 1] = {};
};

ModuleInputs module_inputs(const SensorFrame& f, const MapInputs& map) {
  ModuleInputs in;
  for (int s = 0; s < kNumIr; ++s) in.prox[s] = calibrated_prox(f.ir_raw[s]);
  for (const RabMessage& m : f.rab) {
    if (in.rab_count == 64) break;
    in.rab[in.rab_count++] = {static_cast<float>(m.range_m), static_cast<float>(m.bearing_rad),
                              m.sender, static_cast<uint32_t>(m.payload & kLayerPayloadBits)};
  }
  double values[kMaxMapSectors] = {};
  if (map.count() > 0) map.compute(f, values);
  for (int k = 0; k < SMC_NUM_MAP_INPUTS; ++k) in.map[k] = static_cast<float>(values[k]);
  return in;
}

constexpr double kRadPerStep = 2.0 * kPi / exporter::kStepsPerTurn;

// What the module did differently from our controller over a run.
struct Differences {
  double worst_rad_s = 0.0;  // the largest difference per wheel
  int64_t frames = 0;
  int64_t apart = 0;            // frames whose wheels differ by more than 0.1 motor step/s
  int64_t payloads_differ = 0;  // frames after which the two broadcast different payloads
  int64_t interventions = 0;    // the module's layer's, summed over robots
  int64_t our_interventions = 0;
};

// Our controller (under the genome's layer, if any) on frames whose IR is quantised as the
// robot's ADC is, and the module beside it on the same readings. With `mirror`, the module
// starts each step from our network's hidden state; without, it carries its own (in float32, as
// on the robot). The layer's memory the module always carries itself.
class SideBySide final : public Controller {
 public:
  SideBySide(std::unique_ptr<Controller> ours, int robot, const MapInputsSpec& map, bool mirror,
             Differences* d)
      : ours_(std::move(ours)), map_(map), mirror_(mirror), d_(d) {
    smc_init(&state_, robot);
    const auto* layer = dynamic_cast<const ConnectivityLayer*>(ours_.get());
    layer_ = layer;
    network_ = dynamic_cast<const NeuralController*>(layer ? &layer->inner() : ours_.get());
  }
  ~SideBySide() override {
#if SMC_LAYER
    d_->interventions += state_.interventions;
    if (layer_) d_->our_interventions += layer_->interventions();
#endif
  }
  uint64_t broadcast() const override {
    return ours_->broadcast();
  }
  // (it counts into its test's totals when destroyed: a copy would count twice)
  std::unique_ptr<Controller> clone() const override {
    throw std::logic_error("SideBySide is not copied");
  }
  WheelCommand act(const SensorFrame& frame) override {
    SensorFrame f = frame;
    for (double& raw : f.ir_raw)
      raw = std::clamp(calibrated_prox(raw) + exporter::kProxNoReturnRaw, 0.0, kIrMaxValue);
    if (mirror_) {
      // the hidden state as ours holds it (in double): compares the network's step alone
      for (size_t k = 0; k < network_->context().size(); ++k)
        state_.context[k] = static_cast<float>(network_->context()[k]);
    }
    const WheelCommand c = ours_->act(f);
    ModuleInputs in = module_inputs(f, map_);
    const smc_wheels w = smc_step(&state_, in.prox, in.rab, in.rab_count, f.swarm->robots, in.map);
    const double diff = std::max(std::abs(w.left_steps_s * kRadPerStep - c.left_rad_s),
                                 std::abs(w.right_steps_s * kRadPerStep - c.right_rad_s));
    d_->worst_rad_s = std::max(d_->worst_rad_s, diff);
    if (diff > 0.1 * kRadPerStep) ++d_->apart;
    if (smc_broadcast(&state_) != ours_->broadcast()) ++d_->payloads_differ;
    ++d_->frames;
    return c;
  }

 private:
  std::unique_ptr<Controller> ours_;
  const ConnectivityLayer* layer_ = nullptr;
  const NeuralController* network_ = nullptr;
  MapInputs map_;
  bool mirror_;
  smc_state state_;
  Differences* d_;
};

// The module alone, as on the robot: whole-count proximity in, whole steps/s out.
class ModuleController final : public Controller {
 public:
  ModuleController(int robot, const MapInputsSpec& map) : map_(map) { smc_init(&state_, robot); }
  uint64_t broadcast() const override { return smc_broadcast(&state_); }
  std::unique_ptr<Controller> clone() const override {
    return std::make_unique<ModuleController>(*this);
  }
  WheelCommand act(const SensorFrame& f) override {
    ModuleInputs in = module_inputs(f, map_);
    const smc_wheels w = smc_step(&state_, in.prox, in.rab, in.rab_count, f.swarm->robots, in.map);
    return {w.left_steps_s_int * kRadPerStep, w.right_steps_s_int * kRadPerStep};
  }

 private:
  MapInputs map_;
  smc_state state_;
};

Experiment in_rooms(Experiment e, int robots, int steps, int arena) {
  RoomsParams rooms;
  rooms.seed = 90210;  // the held-out suite's generator
  e.sim.arena = generate_rooms(rooms, arena);
  e.training = {};
  e.robot_counts.clear();
  e.randomisation.enabled = false;
  e.sim.robots = robots;
  e.steps = steps;
  return e;
}

TEST(Epuck2Module, DescribesTheGenomesNetwork) {
  const config::GenomeFile g = genome();
  EXPECT_EQ(SMC_NUM_INPUTS, input_count(g.job.network));
  EXPECT_EQ(SMC_NUM_HIDDEN, g.job.network.hidden);
  EXPECT_EQ(SMC_NUM_WEIGHTS, weight_count(g.job.network));
  EXPECT_EQ(SMC_ELMAN, g.job.network.type == NetworkType::kElman ? 1 : 0);
  EXPECT_EQ(SMC_CONTROL_PERIOD_MS, 100);
  EXPECT_EQ(SMC_MOTOR_SPEED_LIMIT, 1100);
  EXPECT_FLOAT_EQ(SMC_RAB_RANGE_M, static_cast<float>(g.job.sim.rab.range_m));
  // an output of 1 is the e-puck's top speed: 6.28 rad/s, 1000 steps per turn
  EXPECT_NEAR(SMC_MAX_STEPS_S, g.job.sim.epuck.max_wheel_speed_rad_s / kRadPerStep, 1e-3);
  const ConnectivityParams& layer = g.job.connectivity;
#if SMC_LAYER
  EXPECT_NE(layer.mode, ConnectivityMode::kNone);
  EXPECT_EQ(SMC_LAYER_TETHER, layer.mode == ConnectivityMode::kTether ? 1 : 0);
  EXPECT_FLOAT_EQ(SMC_SAFE_RANGE_M,
                  static_cast<float>(layer.safe_fraction * g.job.sim.rab.range_m));
  EXPECT_FLOAT_EQ(SMC_GAIN_PER_S, static_cast<float>(layer.gain_per_s));
  EXPECT_EQ(SMC_RETRACE_STEPS, std::llround(layer.retrace_s / 0.1));
  EXPECT_EQ(SMC_SEARCH_STEPS, std::llround(layer.search_s / 0.1));
  EXPECT_EQ(SMC_MEMORY_STEPS, std::llround(layer.memory_s / 0.1));
#else
  EXPECT_EQ(layer.mode, ConnectivityMode::kNone);
#endif
}

// 4 robots x 2500 steps in a held-out floor: the module beside our controller on each frame
Differences side_by_side(bool mirror) {
  const config::GenomeFile g = genome();
  const Experiment e = in_rooms(g.job, 4, 2500, 0);
  const ControllerFactory ours = genome_controllers(e, g.genes);
  Differences d;
  const ControllerFactory both = [&](int robot, uint64_t seed) -> std::unique_ptr<Controller> {
    return std::make_unique<SideBySide>(ours(robot, seed), robot, e.network.map, mirror, &d);
  };
  TrialOutputs outputs;
  outputs.map_metrics = true;  // (the map inputs read the shared map)
  const TrialResult r = run_trial(e, both, 7, outputs);
  EXPECT_EQ(r.failure, TrialFailure::kNone);
  EXPECT_EQ(d.frames, 10000);
  std::printf(
      "over %lld frames%s: largest difference per wheel %.3g rad/s, %lld frames apart by more "
      "than 0.1 step/s, %lld payloads differ; layer interventions %lld (module) %lld (ours)\n",
      static_cast<long long>(d.frames), mirror ? " (our hidden state)" : "", d.worst_rad_s,
      static_cast<long long>(d.apart), static_cast<long long>(d.payloads_differ),
      static_cast<long long>(d.interventions), static_cast<long long>(d.our_interventions));
  return d;
}

TEST(Epuck2Module, OutputsEqualOurControllersOnTenThousandFrames) {
  const Differences mirrored = side_by_side(true);
  const Differences own = side_by_side(false);
#if SMC_LAYER
  // the layer in float32 beside ours in double: the same links, the same way back, the same
  // payloads, and the same steps changed. Its rounding stays below half a motor step/s, less
  // than the robot's own rounding to whole steps/s changes (measured: 0.05 step/s under tether,
  // 0.13 under k_nearest, whose projections near the safe range are sharper)
  for (const Differences* d : {&mirrored, &own}) {
    EXPECT_GT(d->our_interventions, 1000) << "the run must exercise the layer";
    EXPECT_EQ(d->interventions, d->our_interventions);
    EXPECT_EQ(d->payloads_differ, 0);
    EXPECT_LT(d->worst_rad_s, 0.5 * kRadPerStep) << "rad/s";
  }
#else
  EXPECT_LT(mirrored.worst_rad_s, 1e-5) << "rad/s";
  // carrying its own float32 state, the Elman network's rounding feeds back: still below a
  // tenth of a motor step per second (0.1 x 2 pi / 1000 rad/s)
  EXPECT_LT(own.worst_rad_s, 0.1 * kRadPerStep) << "rad/s";
#endif
}

TEST(Epuck2Module, DrivesOurRobotsWithTheGenomesMetrics) {
  // the module alone (whole proximity counts in, whole steps/s out) against the genome on 5
  // held-out floors x 40 seeds, paired. Rounding changes each path (the trajectories are
  // chaotic: 20 runs differed by 0.15 in connected fraction), not the behaviour: 200 runs agree.
  const config::GenomeFile g = genome();
  std::vector<double> ours_cov, module_cov, ours_conn, module_conn;
  for (int arena = 0; arena < 5; ++arena) {
    const Experiment e = in_rooms(g.job, 4, 1000, arena);
    const ControllerFactory module = [&](int robot, uint64_t) -> std::unique_ptr<Controller> {
      return std::make_unique<ModuleController>(robot, e.network.map);
    };
    TrialOutputs outputs;
    outputs.map_metrics = true;
    for (uint64_t seed = 1; seed <= 40; ++seed) {
      const TrialResult a = run_trial(e, genome_controllers(e, g.genes), seed, outputs);
      const TrialResult b = run_trial(e, module, seed, outputs);
      ASSERT_EQ(b.failure, TrialFailure::kNone);
      ours_cov.push_back(a.map.coverage);
      module_cov.push_back(b.map.coverage);
      ours_conn.push_back(a.connected_fraction);
      module_conn.push_back(b.connected_fraction);
    }
  }
  const MeanStd oc = mean_std(ours_cov), mc = mean_std(module_cov);
  const MeanStd on = mean_std(ours_conn), mn = mean_std(module_conn);
  std::printf("coverage %.3f (genome) %.3f (module); connected %.3f %.3f\n", oc.mean, mc.mean,
              on.mean, mn.mean);
  // equivalent within stated margins (the mean paired difference: 0.02 of coverage, 0.04 of
  // connected fraction); the exact paired tests are printed, not asserted: with 200 pairs they
  // flag differences far below the margins (the report genome: 0.275 both, p = 0.011)
  EXPECT_NEAR(mc.mean, oc.mean, 0.02);
  EXPECT_NEAR(mn.mean, on.mean, 0.04);
  std::vector<double> dcov, dconn;
  for (size_t k = 0; k < ours_cov.size(); ++k) {
    dcov.push_back(module_cov[k] - ours_cov[k]);
    dconn.push_back(module_conn[k] - ours_conn[k]);
  }
  const double p_cov = wilcoxon_signed_rank(dcov).p_two_sided;
  const double p_conn = wilcoxon_signed_rank(dconn).p_two_sided;
  std::printf("paired Wilcoxon p: coverage %.3f, connected %.3f\n", p_cov, p_conn);
}

}  // namespace
}  // namespace swarm

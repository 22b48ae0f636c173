// The evolved controller: a feed-forward network (report section 2) or an Elman network (its
// hidden layer also sees its own previous activations).
//
// Inputs: the 8 IR readings (raw / 4095), then, with R&B inputs on, kRabInputs values derived
// from the messages received this step (rab_inputs()), then, with map inputs on, one value per
// map sector (controller.h).
//
// Layout of the weights (and of the genes, one gene per weight): for each hidden unit, its
// weights from inputs 0..n-1, then (Elman only) from the previous hidden activations 0..h-1,
// then its bias; then for each output unit, its weights from hidden units 0..h-1 (or from the
// inputs when there is no hidden layer) then its bias. 8-3-4 has (8+1)*3 + (3+1)*4 = 43
// weights. Sigmoid units throughout.
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "swarm/base.h"
#include "swarm/controller.h"

namespace swarm {

enum class NetworkType { kFeedforward, kElman };

const char* network_type_name(NetworkType t);
bool parse_network_type(const std::string& name, NetworkType& t);

// R&B inputs: per 90-degree bearing sector (front, left, back, right, centred on 0, +90, 180,
// -90 degrees) the strength 1 - range / R&B range of the nearest team-mate heard there (0 when
// none), then the share of team-mates heard, n_heard / (robots - 1), with robots the trial's
// own swarm size: the same meaning whatever the size (a job may train on several).
constexpr int kRabInputs = 5;

struct NetworkShape {
  NetworkType type = NetworkType::kFeedforward;
  bool rab_inputs = false;   // add the kRabInputs R&B inputs after the IR ones
  MapInputsSpec map;         // map inputs after the R&B ones (sectors 0: none)
  int inputs = 8;            // 8 IR (+ kRabInputs) (+ map sectors): always input_count(*this)
  int hidden = 3;            // 0 = no hidden layer (feed-forward only)
  int outputs = 4;           // wheels = (o0 - o1, o2 - o3) x max speed
  double weight_min = -5.0;  // a gene of 0 maps to this weight
  double weight_max = 5.0;   // a gene of 1 maps to this one
};

constexpr int kMaxHidden = 64;
constexpr Range kHiddenRange = closed(0, kMaxHidden);
// each of [weight_min, weight_max] (and min < max, a rule between the two)
constexpr Range kWeightBoundRange = closed(-1000, 1000);

constexpr int input_count(bool rab_inputs, int map_sectors = 0) {
  return kNumIr + (rab_inputs ? kRabInputs : 0) + map_sectors;
}
inline int input_count(const NetworkShape& s) {
  return input_count(s.rab_inputs, s.map.sectors);
}

Problems validate(const NetworkShape& shape);

// Number of weights (= genes) of the network.
int weight_count(const NetworkShape& shape);

// Genes in [0, 1] scaled linearly to weights in [weight_min, weight_max].
std::vector<double> weights_from_genes(const NetworkShape& shape, const std::vector<double>& genes);

// The genes of network `from` as genes of network `to`, which must have the same type, hidden
// and output units and weight bounds, and every input of `from` (it may add the R&B inputs or
// the map inputs): every weight keeps its value and every weight from an added input is 0, so
// the grown network computes exactly what `from` did, whatever the added inputs read. It is
// how an evolution starts from a genome evolved with fewer inputs (evolution.initial_genome).
// Problems name `to`'s fields; `out` is set only when there are none.
Problems grow_genes(const NetworkShape& from, const std::vector<double>& genes,
                    const NetworkShape& to, std::vector<double>& out);

class NeuralNetwork {
 public:
  // `weights` must have weight_count(shape) entries.
  NeuralNetwork(NetworkShape shape, std::vector<double> weights);

  const NetworkShape& shape() const { return shape_; }
  const std::vector<double>& weights() const { return weights_; }

  // Pure function of the weights, the input and (Elman) `context`, the previous hidden
  // activations (size shape().hidden; unused by a feed-forward network): `hidden` receives the
  // new ones, so the network holds no state and many threads may share it.
  void forward(const double* input, const double* context, double* hidden, double* output) const;

 private:
  NetworkShape shape_;
  std::vector<double> weights_;
};

inline double sigmoid(double x) {
  return 1.0 / (1.0 + std::exp(-x));
}

// What the R&B inputs are computed against.
struct RabInputScale {
  double range_m = 0.8;  // the R&B range: a team-mate at 0 m gives 1, at the range 0
  int robots = 0;        // swarm size (the share heard is over robots - 1); 0: the frame's own
};

// The kRabInputs R&B inputs of one frame (see kRabInputs).
void rab_inputs(const SensorFrame& frame, const RabInputScale& scale, double* out);

// A robot driven by a (shared, read-only) network. An Elman network's context starts at 0 and
// lives in this controller: one per robot per trial, so it is reset with every trial.
class NeuralController final : public Controller {
 public:
  NeuralController(std::shared_ptr<const NeuralNetwork> net, const EpuckParams& epuck,
                   RabInputScale rab = {});
  WheelCommand act(const SensorFrame& frame) override;
  // (the network stays shared; the context is copied)
  std::unique_ptr<Controller> clone() const override {
    return std::make_unique<NeuralController>(*this);
  }
  const std::vector<double>& context() const { return context_; }

 private:
  std::shared_ptr<const NeuralNetwork> net_;
  double max_rad_s_;
  RabInputScale rab_;
  MapInputs map_;
  std::vector<double> in_;
  std::vector<double> context_;
  std::vector<double> hidden_;
  std::vector<double> out_;
};

ControllerFactory neural_controllers(std::shared_ptr<const NeuralNetwork> net,
                                     const EpuckParams& epuck, RabInputScale rab = {});

}  // namespace swarm

// The evolved controller: a feed-forward network (report section 2).
//
// Layout of the weights (and of the genes, one gene per weight): for each hidden unit, its
// weights from inputs 0..n-1 then its bias; then for each output unit, its weights from hidden
// units 0..h-1 (or from the inputs when there is no hidden layer) then its bias. 8-3-4 has
// (8+1)*3 + (3+1)*4 = 43 weights. Sigmoid units throughout.
#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include "swarm/controller.h"
#include "swarm/problem.h"

namespace swarm {

struct NetworkShape {
  int inputs = 8;            // the IR sensors
  int hidden = 3;            // 0 = no hidden layer
  int outputs = 4;           // wheels = (o0 - o1, o2 - o3) x max speed
  double weight_min = -5.0;  // a gene of 0 maps to this weight
  double weight_max = 5.0;   // a gene of 1 maps to this one
};

constexpr int kMaxHidden = 64;

Problems validate(const NetworkShape& shape);

// Number of weights (= genes) of the network.
int weight_count(const NetworkShape& shape);

// Genes in [0, 1] scaled linearly to weights in [weight_min, weight_max].
std::vector<double> weights_from_genes(const NetworkShape& shape, const std::vector<double>& genes);

class NeuralNetwork {
 public:
  // `weights` must have weight_count(shape) entries.
  NeuralNetwork(NetworkShape shape, std::vector<double> weights);

  const NetworkShape& shape() const { return shape_; }
  const std::vector<double>& weights() const { return weights_; }

  // Pure function of the weights and the input: `hidden_scratch` holds the hidden activations
  // (size shape().hidden), so no state survives between calls and many threads may share one
  // network.
  void forward(const double* input, double* output, double* hidden_scratch) const;

 private:
  NetworkShape shape_;
  std::vector<double> weights_;
};

inline double sigmoid(double x) {
  return 1.0 / (1.0 + std::exp(-x));
}

// A robot driven by a (shared, read-only) network: inputs = IR raw / 4095.
class NeuralController final : public Controller {
 public:
  NeuralController(std::shared_ptr<const NeuralNetwork> net, const EpuckParams& epuck);
  WheelCommand act(const SensorFrame& frame) override;

 private:
  std::shared_ptr<const NeuralNetwork> net_;
  double max_rad_s_;
  std::vector<double> hidden_;
  std::vector<double> out_;
};

ControllerFactory neural_controllers(std::shared_ptr<const NeuralNetwork> net,
                                     const EpuckParams& epuck);

}  // namespace swarm

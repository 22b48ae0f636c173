#include "swarm/neural_network.h"

#include <cmath>
#include <string>

namespace swarm {

Problems validate(const NetworkShape& s) {
  Problems out;
  if (s.inputs != kNumIr) out.push_back({"inputs", "must be 8 (the IR sensors)"});
  if (s.hidden < 0 || s.hidden > kMaxHidden)
    out.push_back({"hidden", "must be in [0, " + std::to_string(kMaxHidden) + "]"});
  if (s.outputs != 4) out.push_back({"outputs", "must be 4 (two per wheel)"});
  if (!std::isfinite(s.weight_min) || !std::isfinite(s.weight_max) ||
      !(s.weight_min < s.weight_max) || std::abs(s.weight_min) > 1e3 ||
      std::abs(s.weight_max) > 1e3)
    out.push_back({"weight_bounds", "must be [min, max] with min < max, within +-1000"});
  return out;
}

int weight_count(const NetworkShape& s) {
  if (s.hidden == 0) return (s.inputs + 1) * s.outputs;
  return (s.inputs + 1) * s.hidden + (s.hidden + 1) * s.outputs;
}

std::vector<double> weights_from_genes(const NetworkShape& s, const std::vector<double>& genes) {
  std::vector<double> w(genes.size());
  const double span = s.weight_max - s.weight_min;
  for (size_t k = 0; k < genes.size(); ++k) w[k] = s.weight_min + genes[k] * span;
  return w;
}

NeuralNetwork::NeuralNetwork(NetworkShape shape, std::vector<double> weights)
    : shape_(shape), weights_(std::move(weights)) {}

void NeuralNetwork::forward(const double* in, double* out, double* hidden) const {
  const double* w = weights_.data();
  const int n = shape_.inputs;
  const double* layer = in;
  int width = n;
  if (shape_.hidden > 0) {
    for (int h = 0; h < shape_.hidden; ++h) {
      double sum = 0.0;  // fresh every call: no state leaks from step to step
      for (int k = 0; k < n; ++k) sum += w[k] * in[k];
      sum += w[n];  // bias
      hidden[h] = sigmoid(sum);
      w += n + 1;
    }
    layer = hidden;
    width = shape_.hidden;
  }
  for (int o = 0; o < shape_.outputs; ++o) {
    double sum = 0.0;
    for (int k = 0; k < width; ++k) sum += w[k] * layer[k];
    sum += w[width];
    out[o] = sigmoid(sum);
    w += width + 1;
  }
}

NeuralController::NeuralController(std::shared_ptr<const NeuralNetwork> net,
                                   const EpuckParams& epuck)
    : net_(std::move(net)),
      max_rad_s_(epuck.max_wheel_speed_rad_s),
      hidden_(net_->shape().hidden),
      out_(net_->shape().outputs) {}

WheelCommand NeuralController::act(const SensorFrame& f) {
  double in[kNumIr];
  for (int s = 0; s < kNumIr; ++s) in[s] = f.ir_raw[s] / kIrMaxValue;
  net_->forward(in, out_.data(), hidden_.data());
  return {(out_[0] - out_[1]) * max_rad_s_, (out_[2] - out_[3]) * max_rad_s_};
}

ControllerFactory neural_controllers(std::shared_ptr<const NeuralNetwork> net,
                                     const EpuckParams& epuck) {
  return [net, epuck](int, uint64_t) { return std::make_unique<NeuralController>(net, epuck); };
}

}  // namespace swarm

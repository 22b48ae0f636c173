#include "swarm/neural_network.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace swarm {

const char* network_type_name(NetworkType t) {
  return t == NetworkType::kElman ? "elman" : "feedforward";
}

bool parse_network_type(const std::string& name, NetworkType& t) {
  for (NetworkType k : {NetworkType::kFeedforward, NetworkType::kElman})
    if (name == network_type_name(k)) {
      t = k;
      return true;
    }
  return false;
}

Problems validate(const NetworkShape& s) {
  Problems out;
  if (s.inputs != input_count(s))
    out.push_back({"inputs", "must be " + std::to_string(input_count(s)) + " (8 IR" +
                                 (s.rab_inputs ? " + 5 R&B" : "") +
                                 (s.map.sectors > 0 ? " + map sectors" : "") + ")"});
  Problems map = validate(s.map);
  prefix_paths(map, "map_inputs");
  out.insert(out.end(), map.begin(), map.end());
  if (s.hidden < 0 || s.hidden > kMaxHidden)
    out.push_back({"hidden", "must be in [0, " + std::to_string(kMaxHidden) + "]"});
  else if (s.type == NetworkType::kElman && s.hidden == 0)
    out.push_back({"hidden", "must be >= 1 for an elman network (its memory is the hidden layer)"});
  if (s.outputs != 4) out.push_back({"outputs", "must be 4 (two per wheel)"});
  if (!std::isfinite(s.weight_min) || !std::isfinite(s.weight_max) ||
      !(s.weight_min < s.weight_max) || std::abs(s.weight_min) > 1e3 ||
      std::abs(s.weight_max) > 1e3)
    out.push_back({"weight_bounds", "must be [min, max] with min < max, within +-1000"});
  return out;
}

int weight_count(const NetworkShape& s) {
  if (s.hidden == 0) return (s.inputs + 1) * s.outputs;
  const int context = s.type == NetworkType::kElman ? s.hidden : 0;
  return (s.inputs + context + 1) * s.hidden + (s.hidden + 1) * s.outputs;
}

std::vector<double> weights_from_genes(const NetworkShape& s, const std::vector<double>& genes) {
  std::vector<double> w(genes.size());
  const double span = s.weight_max - s.weight_min;
  for (size_t k = 0; k < genes.size(); ++k) w[k] = s.weight_min + genes[k] * span;
  return w;
}

NeuralNetwork::NeuralNetwork(NetworkShape shape, std::vector<double> weights)
    : shape_(shape), weights_(std::move(weights)) {}

void NeuralNetwork::forward(const double* in, const double* context, double* hidden,
                            double* out) const {
  const double* w = weights_.data();
  const int n = shape_.inputs;
  const int h = shape_.hidden;
  const bool elman = shape_.type == NetworkType::kElman;
  const double* layer = in;
  int width = n;
  if (h > 0) {
    for (int u = 0; u < h; ++u) {
      double sum = 0.0;
      for (int k = 0; k < n; ++k) sum += w[k] * in[k];
      w += n;
      if (elman) {
        for (int k = 0; k < h; ++k) sum += w[k] * context[k];
        w += h;
      }
      sum += w[0];  // bias
      hidden[u] = sigmoid(sum);
      w += 1;
    }
    layer = hidden;
    width = h;
  }
  for (int o = 0; o < shape_.outputs; ++o) {
    double sum = 0.0;
    for (int k = 0; k < width; ++k) sum += w[k] * layer[k];
    sum += w[width];
    out[o] = sigmoid(sum);
    w += width + 1;
  }
}

void rab_inputs(const SensorFrame& f, const RabInputScale& scale, double* out) {
  for (int k = 0; k < kRabInputs; ++k) out[k] = 0.0;
  for (const RabMessage& m : f.rab) {
    // sector k covers bearings within 45 degrees of k x 90 degrees (front, left, back, right)
    const double turns = m.bearing_rad / (0.5 * kPi);
    const int sector = static_cast<int>(std::floor(turns + 0.5)) & 3;
    const double strength = std::clamp(1.0 - m.range_m / scale.range_m, 0.0, 1.0);
    out[sector] = std::max(out[sector], strength);
  }
  const int robots = scale.robots > 0 ? scale.robots : f.swarm ? f.swarm->robots() : 1;
  const int others = robots - 1;
  out[4] = others > 0 ? std::min(1.0, static_cast<double>(f.rab.size()) / others) : 1.0;
}

NeuralController::NeuralController(std::shared_ptr<const NeuralNetwork> net,
                                   const EpuckParams& epuck, RabInputScale rab)
    : net_(std::move(net)),
      max_rad_s_(epuck.max_wheel_speed_rad_s),
      rab_(rab),
      map_(net_->shape().map),
      in_(net_->shape().inputs),
      context_(net_->shape().type == NetworkType::kElman ? net_->shape().hidden : 0, 0.0),
      hidden_(net_->shape().hidden),
      out_(net_->shape().outputs) {}

WheelCommand NeuralController::act(const SensorFrame& f) {
  for (int s = 0; s < kNumIr; ++s) in_[s] = f.ir_raw[s] / kIrMaxValue;
  double* next = in_.data() + kNumIr;
  if (net_->shape().rab_inputs) {
    rab_inputs(f, rab_, next);
    next += kRabInputs;
  }
  if (map_.count() > 0) map_.compute(f, next);
  net_->forward(in_.data(), context_.data(), hidden_.data(), out_.data());
  if (!context_.empty()) std::copy(hidden_.begin(), hidden_.end(), context_.begin());
  return {(out_[0] - out_[1]) * max_rad_s_, (out_[2] - out_[3]) * max_rad_s_};
}

ControllerFactory neural_controllers(std::shared_ptr<const NeuralNetwork> net,
                                     const EpuckParams& epuck, RabInputScale rab) {
  return [net, epuck, rab](int, uint64_t) {
    return std::make_unique<NeuralController>(net, epuck, rab);
  };
}

}  // namespace swarm

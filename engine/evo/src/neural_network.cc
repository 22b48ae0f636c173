#include "swarm/neural_network.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "int_rounding.h"
#include "swarm/base.h"

namespace swarm {

namespace {
constexpr EnumName<NetworkType> kNetworkTypeNames[] = {{NetworkType::kFeedforward, "feedforward"},
                                                       {NetworkType::kElman, "elman"}};
}  // namespace

const char* network_type_name(NetworkType t) {
  return name_of(kNetworkTypeNames, t);
}

bool parse_network_type(const std::string& name, NetworkType& t) {
  return value_of(kNetworkTypeNames, name, t);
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
  if (check_in(out, "hidden", s.hidden, kHiddenRange) && s.type == NetworkType::kElman &&
      s.hidden == 0)
    out.push_back({"hidden", "must be >= 1 for an elman network (its memory is the hidden layer)"});
  if (s.outputs != 4) out.push_back({"outputs", "must be 4 (two per wheel)"});
  if (!kWeightBoundRange.contains(s.weight_min) || !kWeightBoundRange.contains(s.weight_max) ||
      !(s.weight_min < s.weight_max))
    out.push_back({"weight_bounds", "must be [min, max] with min < max, within +-1000"});
  return out;
}

int weight_count(const NetworkShape& s) {
  if (s.hidden == 0) return (s.inputs + 1) * s.outputs;
  const int context = s.type == NetworkType::kElman ? s.hidden : 0;
  return (s.inputs + context + 1) * s.hidden + (s.hidden + 1) * s.outputs;
}

std::vector<double> weights_from_genes(const NetworkShape& s, const std::vector<double>& genes) {
  SWARM_ASSERT(static_cast<int>(genes.size()) == weight_count(s),
               "a genome must have weight_count(shape) genes");
  std::vector<double> w(genes.size());
  const double span = s.weight_max - s.weight_min;
  for (size_t k = 0; k < genes.size(); ++k) w[k] = s.weight_min + genes[k] * span;
  return w;
}

namespace {
// Where input k of `s` reads from, as (kind, index within the kind): 0 IR, 1 R&B, 2 map.
std::pair<int, int> input_source(const NetworkShape& s, int k) {
  if (k < kNumIr) return {0, k};
  k -= kNumIr;
  if (s.rab_inputs) {
    if (k < kRabInputs) return {1, k};
    k -= kRabInputs;
  }
  return {2, k};
}
}  // namespace

Problems grow_genes(const NetworkShape& from, const std::vector<double>& genes,
                    const NetworkShape& to, std::vector<double>& out) {
  Problems p;
  if (from.type != to.type) p.push_back({"type", "must be the genome's network type"});
  if (from.hidden != to.hidden || from.outputs != to.outputs)
    p.push_back({"hidden", "must be the genome's (" + std::to_string(from.hidden) + ")"});
  if (from.weight_min != to.weight_min || from.weight_max != to.weight_max)
    p.push_back({"weight_bounds", "must be the genome's"});
  if (from.rab_inputs && !to.rab_inputs)
    p.push_back({"rab_inputs", "must be on: the genome reads R&B"});
  if (from.map.sectors > 0 &&
      (from.map.sectors != to.map.sectors || from.map.radius_m != to.map.radius_m))
    p.push_back({"map_inputs", "must be the genome's"});
  if (!p.empty()) return p;
  if (static_cast<int>(genes.size()) != weight_count(from))
    return {{"genes", "the genome has " + std::to_string(genes.size()) + " genes, its network " +
                          std::to_string(weight_count(from))}};
  // the gene of a zero weight
  const double zero = -to.weight_min / (to.weight_max - to.weight_min);
  if (!(zero >= 0.0 && zero <= 1.0))
    return {{"weight_bounds", "must include 0 (an added input's weight starts at 0)"}};
  std::vector<int> old_of(to.inputs, -1);  // to's input k is from's input old_of[k], or new
  for (int k = 0; k < to.inputs; ++k)
    for (int j = 0; j < from.inputs; ++j)
      if (input_source(to, k) == input_source(from, j)) old_of[k] = j;
  out.clear();
  out.reserve(weight_count(to));
  size_t g = 0;  // the next gene of `from`
  // a unit that reads the inputs: its input weights, then `rest` more (context, bias) as they were
  auto input_unit = [&](int rest) {
    for (int k = 0; k < to.inputs; ++k) out.push_back(old_of[k] >= 0 ? genes[g + old_of[k]] : zero);
    g += from.inputs;
    for (int k = 0; k < rest; ++k) out.push_back(genes[g++]);
  };
  if (to.hidden == 0) {
    for (int o = 0; o < to.outputs; ++o) input_unit(1);
  } else {
    const int context = to.type == NetworkType::kElman ? to.hidden : 0;
    for (int u = 0; u < to.hidden; ++u) input_unit(context + 1);
    out.insert(out.end(), genes.begin() + static_cast<std::ptrdiff_t>(g), genes.end());
  }
  return {};
}

NeuralNetwork::NeuralNetwork(NetworkShape shape, std::vector<double> weights)
    : shape_(shape), weights_(std::move(weights)) {
  SWARM_ASSERT(static_cast<int>(weights_.size()) == weight_count(shape_),
               "a network's weights must be weight_count(shape) long");
}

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
    const int sector = floor_int(turns + 0.5) & 3;
    const double strength = std::clamp(1.0 - m.range_m / scale.range_m, 0.0, 1.0);
    out[sector] = std::max(out[sector], strength);
  }
  const int robots = scale.robots > 0 ? scale.robots : f.swarm ? f.swarm->robots : 1;
  const int others = robots - 1;
  out[4] = others > 0 ? std::min(1.0, static_cast<double>(f.rab.size()) / others) : 1.0;
}

NeuralController::NeuralController(std::shared_ptr<const NeuralNetwork> net,
                                   const EpuckParams& epuck, RabInputScale rab)
    : net_((SWARM_ASSERT(net, "a neural controller needs a network"), std::move(net))),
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

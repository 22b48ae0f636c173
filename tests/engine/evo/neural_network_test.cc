// Tests for engine/evo/src/neural_network.cc.
#include "swarm/neural_network.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "swarm/rng.h"

namespace swarm {
namespace {

TEST(NeuralNetwork, Has43WeightsFor834) {
  EXPECT_EQ(weight_count(NetworkShape{}), 43);
  NetworkShape s;
  s.hidden = 5;
  EXPECT_EQ(weight_count(s), 9 * 5 + 6 * 4);
  s.hidden = 0;
  EXPECT_EQ(weight_count(s), 9 * 4);
}

TEST(NeuralNetwork, GenesScaleLinearlyToTheBounds) {
  NetworkShape s;
  std::vector<double> genes(static_cast<size_t>(weight_count(s)), 0.5);
  genes[0] = 0.0;
  genes[2] = 1.0;
  genes[3] = 0.25;
  const auto w = weights_from_genes(s, genes);
  EXPECT_DOUBLE_EQ(w[0], -5.0);
  EXPECT_DOUBLE_EQ(w[1], 0.0);
  EXPECT_DOUBLE_EQ(w[2], 5.0);
  EXPECT_DOUBLE_EQ(w[3], -2.5);
  // (a genome of another shape is a caller's mistake: engine/sim/assert_test.cc)
}

TEST(NeuralNetwork, ForwardMatchesAHandComputation) {
  // weights w_k = 0.1 k - 2 in the documented layout, computed by hand below
  NetworkShape s;
  std::vector<double> w(43);
  for (int k = 0; k < 43; ++k) w[k] = 0.1 * k - 2.0;
  NeuralNetwork net(s, w);
  const double in[8] = {0.1, 0.2, 0.0, 0.5, 1.0, 0.0, 0.3, 0.9};
  double h[3], out[4];
  net.forward(in, nullptr, h, out);
  double hid[3];
  for (int j = 0; j < 3; ++j) {
    double sum = w[j * 9 + 8];
    for (int k = 0; k < 8; ++k) sum += w[j * 9 + k] * in[k];
    hid[j] = 1.0 / (1.0 + std::exp(-sum));
  }
  for (int o = 0; o < 4; ++o) {
    double sum = w[27 + o * 4 + 3];
    for (int j = 0; j < 3; ++j) sum += w[27 + o * 4 + j] * hid[j];
    EXPECT_NEAR(out[o], 1.0 / (1.0 + std::exp(-sum)), 1e-15) << o;
  }
}

TEST(NeuralNetwork, ForwardTakesEachUnitsSumInTheDocumentedOrder) {
  // the outputs must be the documented sums bit for bit, each taken in input order (inputs,
  // then the context, then the bias), whatever the shape (a forward() that reorders them, e.g.
  // to run units in SIMD lanes, must keep that order)
  Rng rng(7);
  for (int round = 0; round < 400; ++round) {
    NetworkShape s;
    s.type = round % 2 ? NetworkType::kElman : NetworkType::kFeedforward;
    s.rab_inputs = round % 3 == 0;
    s.inputs = input_count(s);
    s.hidden = static_cast<int>(rng.below(8)) + (s.type == NetworkType::kElman);
    std::vector<double> w(weight_count(s));
    for (double& x : w) x = rng.uniform(-5, 5);
    std::vector<double> in(s.inputs), context(s.hidden), hidden(s.hidden), out(s.outputs);
    for (double& x : in) x = rng.uniform(0, 1);
    for (double& x : context) x = rng.uniform(0, 1);
    const NeuralNetwork net(s, w);
    net.forward(in.data(), context.data(), hidden.data(), out.data());
    // the reference
    const double* p = w.data();
    std::vector<double> layer = in, next;
    auto unit = [&](const std::vector<double>& x, const std::vector<double>& x2) {
      double sum = 0.0;
      for (double v : x) sum += *p++ * v;
      for (double v : x2) sum += *p++ * v;
      sum += *p++;
      return sigmoid(sum);
    };
    if (s.hidden > 0) {
      const std::vector<double> none;
      for (int u = 0; u < s.hidden; ++u)
        next.push_back(unit(in, s.type == NetworkType::kElman ? context : none));
      for (int u = 0; u < s.hidden; ++u) ASSERT_EQ(hidden[u], next[u]) << round << " unit " << u;
      layer = next;
    }
    for (int o = 0; o < s.outputs; ++o) ASSERT_EQ(out[o], unit(layer, {})) << round << " out " << o;
    ASSERT_EQ(p, w.data() + w.size());
  }
}

TEST(NeuralNetwork, NoStateLeaksBetweenCalls) {
  // the report's network kept its sums in static arrays and never cleared them
  NetworkShape s;
  std::vector<double> w(43, 0.3);
  NeuralNetwork net(s, w);
  const double a[8] = {1, 0, 0, 0, 0, 0, 0, 0}, b[8] = {0, 0, 0, 0, 0, 0, 0, 1};
  double h[3], o1[4], o2[4], o3[4];
  net.forward(a, nullptr, h, o1);
  net.forward(b, nullptr, h, o2);
  net.forward(a, nullptr, h, o3);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(o1[k], o3[k]);
}

TEST(NeuralController, MapsOutputsToWheels) {
  // all weights 0: every output is sigmoid(0) = 0.5, so both wheels stop
  auto net = std::make_shared<const NeuralNetwork>(NetworkShape{}, std::vector<double>(43, 0.0));
  NeuralController c(net, EpuckParams{});
  SensorFrame f;
  f.ir_raw.fill(100);
  WheelCommand w = c.act(f);
  EXPECT_DOUBLE_EQ(w.left_rad_s, 0.0);
  EXPECT_DOUBLE_EQ(w.right_rad_s, 0.0);
  // output biases +10 / -10: o0 ~ 1, o1 ~ 0 -> left forward at ~max; o2 ~ 0, o3 ~ 1 -> right back
  std::vector<double> v(43, 0.0);
  v[27 + 3] = 10;
  v[27 + 4 + 3] = -10;
  v[27 + 8 + 3] = -10;
  v[27 + 12 + 3] = 10;
  NeuralController c2(std::make_shared<const NeuralNetwork>(NetworkShape{}, v), EpuckParams{});
  w = c2.act(f);
  EXPECT_NEAR(w.left_rad_s, 6.28, 0.001);
  EXPECT_NEAR(w.right_rad_s, -6.28, 0.001);
}

TEST(NeuralNetwork, ValidationNamesTheField) {
  NetworkShape s;
  s.hidden = -1;
  s.weight_min = 3;
  s.weight_max = 1;
  const Problems p = validate(s);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].path, "hidden");
  EXPECT_EQ(p[1].path, "weight_bounds");
}

TEST(NeuralNetwork, ElmanCountsItsContextWeights) {
  NetworkShape s;
  s.type = NetworkType::kElman;
  s.rab_inputs = true;
  s.inputs = input_count(true);
  EXPECT_EQ(s.inputs, 13);
  // per hidden unit 13 inputs + 3 context + bias, then (3 + 1) x 4
  EXPECT_EQ(weight_count(s), (13 + 3 + 1) * 3 + 4 * 4);
  EXPECT_TRUE(validate(s).empty());
  s.hidden = 0;
  ASSERT_EQ(validate(s).size(), 1u);
  EXPECT_EQ(validate(s)[0].path, "hidden");
  s.hidden = 3;
  s.inputs = 8;  // inconsistent with rab_inputs
  ASSERT_EQ(validate(s).size(), 1u);
  EXPECT_EQ(validate(s)[0].path, "inputs");
}

TEST(NeuralNetwork, ElmanHiddenUnitsSeeTheirPreviousActivations) {
  NetworkShape s;
  s.type = NetworkType::kElman;
  s.hidden = 2;
  const int n = weight_count(s);
  ASSERT_EQ(n, (8 + 2 + 1) * 2 + 3 * 4);
  std::vector<double> w(n);
  for (int k = 0; k < n; ++k) w[k] = 0.05 * (k % 7) - 0.1;
  NeuralNetwork net(s, w);
  const double in[8] = {0.1, 0.2, 0.0, 0.5, 1.0, 0.0, 0.3, 0.9};
  const double ctx[2] = {0.25, 0.75};
  double h[2], out[4];
  net.forward(in, ctx, h, out);
  for (int u = 0; u < 2; ++u) {
    const double* wu = &w[u * 11];
    double sum = wu[10];
    for (int k = 0; k < 8; ++k) sum += wu[k] * in[k];
    sum += wu[8] * ctx[0] + wu[9] * ctx[1];
    EXPECT_NEAR(h[u], 1.0 / (1.0 + std::exp(-sum)), 1e-15) << u;
  }
  // another context gives other activations: the memory is used
  const double ctx2[2] = {0.0, 0.0};
  double h2[2], out2[4];
  net.forward(in, ctx2, h2, out2);
  EXPECT_NE(h[0], h2[0]);
}

TEST(NeuralController, ElmanContextStartsAtZeroAndCarriesTheHiddenLayer) {
  NetworkShape s;
  s.type = NetworkType::kElman;
  s.hidden = 3;
  std::vector<double> w(weight_count(s), 0.4);
  auto net = std::make_shared<const NeuralNetwork>(s, w);
  SensorFrame f;
  f.ir_raw.fill(500);
  NeuralController a(net, EpuckParams{});
  EXPECT_EQ(a.context(), std::vector<double>(3, 0.0));
  const WheelCommand first = a.act(f);
  std::vector<double> in(8, 500 / kIrMaxValue), h(3), out(4);
  const std::vector<double> zero(3, 0.0);
  net->forward(in.data(), zero.data(), h.data(), out.data());
  EXPECT_EQ(a.context(), h);  // the context is the last hidden layer
  a.act(f);
  // a fresh controller (a new trial) starts again from zero: its first command is the same
  NeuralController b(net, EpuckParams{});
  EXPECT_EQ(b.act(f), first);
}

SensorFrame frame_with(std::vector<RabMessage> rab) {
  SensorFrame f;
  f.rab = std::move(rab);
  return f;
}

TEST(RabInputs, SectorsHoldTheNearestTeamMateAndTheShareHeard) {
  const RabInputScale scale{0.8, 5};
  double v[kRabInputs];
  // nobody heard: all zero
  rab_inputs(frame_with({}), scale, v);
  for (double x : v) EXPECT_EQ(x, 0.0);
  // one ahead at 0.2 m, two to the left (the nearer wins), one behind (bearing near -pi)
  rab_inputs(
      frame_with(
          {{1, 0.2, 0.1}, {2, 0.6, kPi / 2}, {3, 0.4, kPi / 2 + 0.3}, {4, 0.8, -kPi + 0.01}}),
      scale, v);
  EXPECT_DOUBLE_EQ(v[0], 1.0 - 0.2 / 0.8);
  EXPECT_DOUBLE_EQ(v[1], 1.0 - 0.4 / 0.8);
  EXPECT_DOUBLE_EQ(v[2], 0.0);  // at the range exactly: strength 0
  EXPECT_EQ(v[3], 0.0);         // nobody to the right
  EXPECT_DOUBLE_EQ(v[4], 4.0 / 4.0);
  // a team-mate at -80 degrees is on the right; sector edges at +-45 degrees
  rab_inputs(frame_with({{1, 0.4, -80 * kPi / 180}}), scale, v);
  EXPECT_DOUBLE_EQ(v[3], 0.5);
  EXPECT_DOUBLE_EQ(v[4], 0.25);
  rab_inputs(frame_with({{1, 0.4, 44 * kPi / 180}}), scale, v);
  EXPECT_DOUBLE_EQ(v[0], 0.5);
  rab_inputs(frame_with({{1, 0.4, 46 * kPi / 180}}), scale, v);
  EXPECT_DOUBLE_EQ(v[1], 0.5);
  // a noisy range beyond the nominal range is clamped to 0, never negative
  rab_inputs(frame_with({{1, 0.85, 0.0}}), scale, v);
  EXPECT_EQ(v[0], 0.0);
}

TEST(NeuralController, RabInputsReachTheNetwork) {
  // a network without hidden layer whose left wheel follows the front R&B sector only
  NetworkShape s;
  s.rab_inputs = true;
  s.inputs = input_count(true);
  s.hidden = 0;
  std::vector<double> w(weight_count(s), 0.0);
  w[kNumIr + 0] = 10.0;  // output 0 from the front sector
  w[13] = -5.0;          // its bias
  auto net = std::make_shared<const NeuralNetwork>(s, w);
  NeuralController c(net, EpuckParams{}, RabInputScale{0.8, 2});
  const WheelCommand alone = c.act(frame_with({}));
  const WheelCommand near = c.act(frame_with({{1, 0.0, 0.0}}));
  EXPECT_LT(alone.left_rad_s, 0.0);  // sigmoid(-5) - 0.5 < 0
  EXPECT_GT(near.left_rad_s, 0.0);   // sigmoid(+5) - 0.5 > 0
  EXPECT_DOUBLE_EQ(alone.right_rad_s, near.right_rad_s);
}

// A genome grown into a network with more inputs computes bit for bit what it did, whatever the
// added inputs read: each weight kept, each added one 0.
TEST(GrowGenes, TheGrownNetworkIgnoresItsAddedInputs) {
  for (NetworkType type : {NetworkType::kElman, NetworkType::kFeedforward}) {
    for (int hidden : {0, 3}) {
      if (type == NetworkType::kElman && hidden == 0) continue;
      NetworkShape from;  // IR only
      from.type = type;
      from.hidden = hidden;
      NetworkShape to = from;  // + R&B + 3 map sectors
      to.rab_inputs = true;
      to.map.sectors = 3;
      to.inputs = input_count(to);
      std::vector<double> genes(weight_count(from));
      for (size_t k = 0; k < genes.size(); ++k) genes[k] = 0.1 + 0.8 * ((k * 37) % 11) / 10.0;
      std::vector<double> grown;
      ASSERT_TRUE(grow_genes(from, genes, to, grown).empty());
      ASSERT_EQ(static_cast<int>(grown.size()), weight_count(to));
      NeuralNetwork a(from, weights_from_genes(from, genes));
      NeuralNetwork b(to, weights_from_genes(to, grown));
      std::vector<double> in(to.inputs);
      double ctx[3] = {0.2, 0.9, 0.4}, ha[3], hb[3], oa[4], ob[4];
      for (int trial = 0; trial < 20; ++trial) {
        for (int k = 0; k < to.inputs; ++k) in[k] = ((trial * 13 + k * 7) % 17) / 16.0;
        a.forward(in.data(), ctx, ha, oa);  // reads the 8 IR values only
        b.forward(in.data(), ctx, hb, ob);
        for (int o = 0; o < 4; ++o) ASSERT_EQ(oa[o], ob[o]) << hidden << " " << trial;
        for (int u = 0; u < hidden; ++u) ASSERT_EQ(ha[u], hb[u]);
      }
      // the added inputs are there to be evolved: a non-zero weight on one changes the output
      const int first_added = kNumIr;  // unit 0's weight from R&B input 0
      grown[first_added] = 1.0;
      NeuralNetwork c(to, weights_from_genes(to, grown));
      in[first_added] = 1.0;
      b.forward(in.data(), ctx, hb, ob);
      c.forward(in.data(), ctx, ha, oa);
      EXPECT_NE(hidden ? ha[0] : oa[0], hidden ? hb[0] : ob[0]);
    }
  }
}

TEST(GrowGenes, RefusesANetworkThatIsNotALargerOneOfTheSameKind) {
  NetworkShape from;
  from.type = NetworkType::kElman;
  from.rab_inputs = true;
  from.inputs = input_count(from);
  const std::vector<double> genes(weight_count(from), 0.5);
  std::vector<double> out;
  NetworkShape to = from;
  to.hidden = 4;
  auto p = grow_genes(from, genes, to, out);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].path, "hidden");
  to = from;
  to.rab_inputs = false;
  to.inputs = input_count(to);
  p = grow_genes(from, genes, to, out);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].path, "rab_inputs");
  to = from;
  to.weight_min = 0.5;  // no zero weight to start the added inputs at
  to.map.sectors = 2;
  to.inputs = input_count(to);
  p = grow_genes(from, genes, to, out);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].path, "weight_bounds");
  p = grow_genes(from, std::vector<double>(3, 0.5), from, out);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].path, "genes");
  EXPECT_TRUE(out.empty());
}

}  // namespace
}  // namespace swarm

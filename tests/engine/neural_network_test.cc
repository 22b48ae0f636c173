// Tests for engine/src/neural_network.cc.
#include "swarm/neural_network.h"

#include <gtest/gtest.h>

#include <cmath>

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
  const auto w = weights_from_genes(s, {0.0, 0.5, 1.0, 0.25});
  EXPECT_DOUBLE_EQ(w[0], -5.0);
  EXPECT_DOUBLE_EQ(w[1], 0.0);
  EXPECT_DOUBLE_EQ(w[2], 5.0);
  EXPECT_DOUBLE_EQ(w[3], -2.5);
}

TEST(NeuralNetwork, ForwardMatchesAHandComputation) {
  // weights w_k = 0.1 k - 2 in the documented layout, computed by hand below
  NetworkShape s;
  std::vector<double> w(43);
  for (int k = 0; k < 43; ++k) w[k] = 0.1 * k - 2.0;
  NeuralNetwork net(s, w);
  const double in[8] = {0.1, 0.2, 0.0, 0.5, 1.0, 0.0, 0.3, 0.9};
  double h[3], out[4];
  net.forward(in, out, h);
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

TEST(NeuralNetwork, NoStateLeaksBetweenCalls) {
  // the report's network kept its sums in static arrays and never cleared them
  NetworkShape s;
  std::vector<double> w(43, 0.3);
  NeuralNetwork net(s, w);
  const double a[8] = {1, 0, 0, 0, 0, 0, 0, 0}, b[8] = {0, 0, 0, 0, 0, 0, 0, 1};
  double h[3], o1[4], o2[4], o3[4];
  net.forward(a, o1, h);
  net.forward(b, o2, h);
  net.forward(a, o3, h);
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

}  // namespace
}  // namespace swarm

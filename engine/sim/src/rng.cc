#include "swarm/rng.h"

#include <cmath>

namespace swarm {

namespace {
constexpr int kLayers = kZigguratLayers;
constexpr double kTailStart = 3.442619855899;       // R: where the tail begins
constexpr double kLayerArea = 9.91256303526217e-3;  // V: area of each layer
}  // namespace

ZigguratTables::ZigguratTables() {
  double f = std::exp(-0.5 * kTailStart * kTailStart);
  x[0] = kLayerArea / f;  // the bottom layer includes the tail
  x[1] = kTailStart;
  x[kLayers] = 0.0;
  for (int i = 2; i < kLayers; ++i) {
    x[i] = std::sqrt(-2.0 * std::log(kLayerArea / x[i - 1] + f));
    f = std::exp(-0.5 * x[i] * x[i]);
  }
  for (int i = 0; i < kLayers; ++i) ratio[i] = x[i + 1] / x[i];
}

const ZigguratTables& ziggurat_tables() {
  static const ZigguratTables t;
  return t;
}

double Rng::normal_slow(int i, double u) {
  const ZigguratTables& t = ziggurat_tables();
  for (;;) {
    if (i == 0) {
      // the tail beyond R (Marsaglia 1964), sign from u
      double a, b;
      do {
        a = std::log(1.0 - uniform01()) / kTailStart;  // 1 - u01 lies in (0, 1]
        b = std::log(1.0 - uniform01());
      } while (-2.0 * b < a * a);
      return u < 0.0 ? a - kTailStart : kTailStart - a;
    }
    // the wedge between the rectangle and the density
    const double xx = u * t.x[i];
    const double f0 = std::exp(-0.5 * (t.x[i] * t.x[i] - xx * xx));
    const double f1 = std::exp(-0.5 * (t.x[i + 1] * t.x[i + 1] - xx * xx));
    if (f1 + uniform01() * (f0 - f1) < 1.0) return xx;
    // rejected: draw again, fast path first
    const uint64_t bits = next_u64();
    i = static_cast<int>(bits & (kLayers - 1));
    u = 2.0 * (static_cast<double>(bits >> 11) * 0x1.0p-53) - 1.0;
    if (std::abs(u) < t.ratio[i]) return u * t.x[i];
  }
}

}  // namespace swarm

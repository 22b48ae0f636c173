// Deterministic random numbers with a fully specified algorithm.
//
// Every random draw in the engine comes from an Rng passed explicitly or owned by one object. The
// generator is xoshiro256** (Blackman & Vigna 2018) seeded through SplitMix64; the uniform and
// normal transforms are our own, so results do not depend on the standard library. Seeds derive
// from identities (job seed, generation, genome, trial, robot, purpose) with derive_seed(), never
// from order or time.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>

#include "swarm/base.h"

namespace swarm {

// One SplitMix64 step: advances `state` and returns a well-mixed 64-bit value.
inline uint64_t splitmix64(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// Mixes a base seed with identity words, e.g. derive_seed(job_seed, {generation, genome, trial}).
// Different word lists give independent-looking seeds; the order of the words matters.
inline uint64_t derive_seed(uint64_t base, std::initializer_list<uint64_t> words) {
  uint64_t state = base;
  uint64_t h = splitmix64(state);
  for (uint64_t w : words) {
    state = h ^ (w + 0x632BE59BD9B4E019ULL);
    h = splitmix64(state);
  }
  return h;
}

// Stream purposes, so that each consumer of randomness has its own independent stream. The values
// are part of every derived seed: changing one changes results.
enum class Stream : uint64_t {
  kPlacement = 1,
  kIrNoise = 2,
  kWheelNoise = 3,
  kRabNoise = 4,
  kController = 5,
  kOdometryErrors = 6,          // a robot's calibration errors (drawn once)
  kOdometrySlip = 7,            // its wheels' slip, per control step
  kInitialPopulation = 0x696e,  // "in"
  kGa = 0x6761,                 // "ga": breeding one generation
  kTrial = 0x7472,              // "tr": one trial of one genome
  kArena = 0x6172,              // "ar": the training arena of one trial
  kSwarmSize = 0x737a,          // "sz": the swarm size of one trial
  kRandomisation = 0x6472,      // "dr": one trial's domain randomisation
  kMapElites = 0x6d65,          // "me": one MAP-Elites batch
  kBranch = 0x6272,             // "br": one branch of a run from a snapshot
};

inline uint64_t stream_id(Stream s) {
  return static_cast<uint64_t>(s);
}

// Layer edges x[i] and the ratios x[i+1]/x[i] of the normal ziggurat, computed once and then only
// read (a constant table, not shared mutable state).
constexpr int kZigguratLayers = 128;
struct ZigguratTables {
  ZigguratTables();
  double x[kZigguratLayers + 1];
  double ratio[kZigguratLayers];
};
const ZigguratTables& ziggurat_tables();

class Rng {
 public:
  explicit Rng(uint64_t seed = 0) { reseed(seed); }

  void reseed(uint64_t seed) {
    uint64_t sm = seed;
    for (auto& word : s_) word = splitmix64(sm);
  }

  // Next raw 64-bit output of xoshiro256**.
  uint64_t next_u64() {
    const uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform in [0, 1) with 53 random bits.
  double uniform01() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

  // Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }

  // Uniform integer in [0, n) without modulo bias (Lemire's method with rejection). n > 0.
  uint64_t below(uint64_t n) {
    SWARM_ASSERT(n > 0, "below(0): no integer in [0, 0)");
    unsigned __int128 m = static_cast<unsigned __int128>(next_u64()) * n;
    uint64_t low = static_cast<uint64_t>(m);
    if (low < n) {
      const uint64_t threshold = (0 - n) % n;
      while (low < threshold) {
        m = static_cast<unsigned __int128>(next_u64()) * n;
        low = static_cast<uint64_t>(m);
      }
    }
    return static_cast<uint64_t>(m >> 64);
  }

  // True with probability p.
  bool bernoulli(double p) { return uniform01() < p; }

  // Standard normal N(0, 1) by the ziggurat method (Doornik 2005, "ZIGNOR", 128 layers): one
  // 64-bit draw for ~99% of the samples; exp/log only in the wedges and the tail.
  double normal() {
    const ZigguratTables& t = ziggurat_tables();
    const uint64_t bits = next_u64();
    const int i = static_cast<int>(bits & (kZigguratLayers - 1));
    // the upper 53 bits give u in [-1, 1)
    const double u = 2.0 * (static_cast<double>(bits >> 11) * 0x1.0p-53) - 1.0;
    if (std::abs(u) < t.ratio[i]) return u * t.x[i];  // inside the layer's rectangle
    return normal_slow(i, u);
  }

  // the generator's whole state (what a snapshot's hash reads)
  std::array<uint64_t, 4> words() const { return {s_[0], s_[1], s_[2], s_[3]}; }

  bool operator==(const Rng& o) const {
    return s_[0] == o.s_[0] && s_[1] == o.s_[1] && s_[2] == o.s_[2] && s_[3] == o.s_[3];
  }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  // the wedge and tail of the ziggurat, after the fast path rejected layer i with value u
  double normal_slow(int i, double u);

  uint64_t s_[4];
};

}  // namespace swarm

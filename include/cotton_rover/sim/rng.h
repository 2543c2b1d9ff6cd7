#pragma once
/// @file rng.h
/// Portable deterministic random numbers for the simulator.
///
/// The standard library's distributions are implementation-defined, so the simulator uses its own
/// generator (xoshiro256**, seeded by splitmix64) and its own uniform / normal transforms: the
/// same seed gives bit-identical streams on every platform and compiler.  Each subsystem owns
/// its own stream (`Rng(seed, stream_id)`), so switching one sensor on or off does not change the
/// noise of the others.

#include <cmath>
#include <cstdint>

namespace cotton_rover {
namespace sim {

/// xoshiro256** generator with uniform and Gaussian draws.
class Rng {
 public:
  /// Stream `stream` of the generator family seeded by `seed`.
  explicit Rng(uint64_t seed = 1, uint64_t stream = 0) {
    uint64_t x = seed ^ (0x9E3779B97F4A7C15ULL * (stream + 1));
    for (auto& s : s_) s = splitmix(x);
  }

  /// Next raw 64-bit value.
  uint64_t next() {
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

  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box-Muller, both values used).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = uniform();
    while (u1 <= 1e-300) u1 = uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * M_PI * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * M_PI * u2);
  }
  /// Normal with mean and standard deviation.
  double normal(double mean, double stddev) { return mean + stddev * normal(); }
  /// True with probability p.
  bool bernoulli(double p) { return uniform() < p; }
  /// Poisson draw (Knuth; fine for the small means used here).
  int poisson(double mean) {
    if (!(mean > 0.0)) return 0;
    const double limit = std::exp(-mean);
    int k = 0;
    double p = uniform();
    while (p > limit && k < 1000) {
      ++k;
      p *= uniform();
    }
    return k;
  }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static uint64_t splitmix(uint64_t& x) {
    uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// Stream ids, one per subsystem.
enum RngStream : uint64_t {
  kStreamField = 1,
  kStreamDrive = 2,
  kStreamPot = 3,
  kStreamImu1 = 4,
  kStreamImu2 = 5,
  kStreamGps = 6,
  kStreamCamera = 7,
  kStreamPick = 8,
  kStreamTerrain = 9,
  kStreamRuts = 10,
  kStreamMultipath = 11,
};

}  // namespace sim
}  // namespace cotton_rover

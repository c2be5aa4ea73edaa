// The simulator's random numbers: uniform, normal and exponential draws computed from the raw 64-bit output of
// std::mt19937_64 (never a <random> distribution), so that one seed gives the same numbers with every standard
// library.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <string_view>

#include "core/splitmix.h"

namespace reckon::sim {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  std::uint64_t Next() { return engine_(); }
  /// Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Standard normal by the Box–Muller transform (both values of a pair are used).
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - Uniform();  // (0, 1]: the logarithm stays finite
    const double u2 = Uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 6.283185307179586 * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }
  double Normal(double mean, double sd) { return mean + sd * Normal(); }
  /// Exponential with the given mean (> 0).
  double Exponential(double mean) { return -mean * std::log(1.0 - Uniform()); }
  bool Bernoulli(double p) { return Uniform() < p; }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// An independent seed for a named part of a run (an individual, a trial, a stream): SplitMix64 of the run's seed
/// mixed with a 64-bit FNV-1a hash of the label, so that adding a trial does not change the others.
inline std::uint64_t MixSeed(std::uint64_t seed, std::string_view label) {
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : label) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return SplitMix64((seed ^ h) + 0x9e3779b97f4a7c15ull);
}

}  // namespace reckon::sim

namespace reckon::sim {

/// An Ornstein–Uhlenbeck process with its exact step coefficients precomputed for one fixed dt.
class Ou {
 public:
  Ou() = default;
  Ou(double dt_s, double tau_s, double sd) : a_(std::exp(-dt_s / tau_s)), b_(sd * std::sqrt(1.0 - a_ * a_)) {}
  /// Starts from the stationary distribution.
  void Start(double sd, Rng* rng) { x_ = sd * rng->Normal(); }
  double Step(Rng* rng) { return x_ = a_ * x_ + b_ * rng->Normal(); }
  double value() const { return x_; }

 private:
  double a_ = 0.0, b_ = 0.0, x_ = 0.0;
};

}  // namespace reckon::sim

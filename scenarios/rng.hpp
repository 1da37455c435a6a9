#pragma once
// Seeded random numbers for scenarios (DESIGN.md, Determinism).
//
// One `Rng` per scenario instance, seeded by `DeriveSeed(base, scenario, repetition)`, so adding a
// controller or a scenario never shifts another run's noise. The std::*_distribution classes are
// implementation-defined; uniform and normal variates are therefore written out here, and a given
// seed gives the same sequence on every conforming standard library.
#include <cstdint>
#include <random>
#include <string_view>

namespace seatbench::scenarios {

/// SplitMix64 finaliser (Steele, Lea & Flood 2014): returns the mix of x + 0x9e3779b97f4a7c15.
/// A bijection on 64-bit words with full avalanche; used to derive independent sub-seeds.
std::uint64_t SplitMix64(std::uint64_t x);

/// 64-bit FNV-1a hash of a string (offset basis 0xcbf29ce484222325, prime 0x100000001b3).
std::uint64_t Fnv1a64(std::string_view text);

/// Sub-seed of one run: SplitMix64(SplitMix64(SplitMix64(base_seed) ^ Fnv1a64(scenario_name))
/// ^ repetition). Deterministic, and different names or repetitions give unrelated seeds.
std::uint64_t DeriveSeed(std::uint64_t base_seed, std::string_view scenario_name,
                         std::uint64_t repetition);

/// Random number generator of one scenario instance: std::mt19937_64 plus hand-written
/// uniform and standard normal variates (bitwise reproducible across standard libraries).
class Rng {
 public:
  /// Seeds the Mersenne Twister with `seed` (use DeriveSeed for a run's seed).
  explicit Rng(std::uint64_t seed);

  /// Restarts the sequence from `seed` and drops the cached normal variate.
  void Seed(std::uint64_t seed);

  /// Uniform on [0, 1) with 53 random bits: (engine() >> 11) * 2^-53.
  double Uniform01();

  /// Uniform on [a, b): a + (b - a) * Uniform01().
  double Uniform(double a, double b);

  /// Standard normal by the Box–Muller transform. Each pair of uniforms gives two variates;
  /// the second is cached and returned by the next call. u1 is taken in (0, 1] so log(u1) is
  /// finite.
  double StandardNormal();

  /// The underlying engine (for callers that need raw 64-bit words).
  std::mt19937_64& Engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
  double cached_normal_ = 0.0;
  bool has_cached_normal_ = false;
};

}  // namespace seatbench::scenarios

#include "scenarios/rng.hpp"

#include <cmath>
#include <numbers>

namespace seatbench::scenarios {

std::uint64_t SplitMix64(std::uint64_t x) {
  std::uint64_t z = x + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t Fnv1a64(std::string_view text) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char c : text) {
    hash ^= static_cast<std::uint64_t>(static_cast<unsigned char>(c));
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

std::uint64_t DeriveSeed(std::uint64_t base_seed, std::string_view scenario_name,
                         std::uint64_t repetition) {
  std::uint64_t seed = SplitMix64(base_seed);
  seed = SplitMix64(seed ^ Fnv1a64(scenario_name));
  return SplitMix64(seed ^ repetition);
}

Rng::Rng(std::uint64_t seed) : engine_(seed) {}

void Rng::Seed(std::uint64_t seed) {
  engine_.seed(seed);
  cached_normal_ = 0.0;
  has_cached_normal_ = false;
}

double Rng::Uniform01() {
  // top 53 bits of one 64-bit word: exactly representable, never 1
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

double Rng::Uniform(double a, double b) { return a + (b - a) * Uniform01(); }

double Rng::StandardNormal() {
  if (has_cached_normal_) {
    has_cached_normal_ = false;
    return cached_normal_;
  }
  // u1 in (0, 1] keeps log(u1) finite
  const double u1 = 1.0 - Uniform01();
  const double u2 = Uniform01();
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * std::numbers::pi * u2;
  cached_normal_ = radius * std::sin(angle);
  has_cached_normal_ = true;
  return radius * std::cos(angle);
}

}  // namespace seatbench::scenarios

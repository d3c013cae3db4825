// rng.hpp: the simulator's one seeded random source (mt19937_64) with its own uniform and normal
// transforms, so that the same seed gives the same draws with any standard library.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace gyrorts::sim {

class rng {
 public:
  explicit rng(std::uint64_t seed) : engine_(seed) {}
  rng(const rng&) = delete;
  rng& operator=(const rng&) = delete;

  // Uniform in [0, 1), the top 53 bits of one engine draw.
  double uniform() {
    ++draws_;
    return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // True with probability p (one draw).
  bool chance(double p) { return uniform() < p; }
  // Normal(0, sigma) by Box-Muller; always exactly two engine draws, nothing cached.
  double normal(double sigma) {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  // Engine draws so far (the truth log records it, so a divergence can be located).
  std::uint64_t draws() const { return draws_; }

 private:
  std::mt19937_64 engine_;
  std::uint64_t draws_ = 0;
};

}  // namespace gyrorts::sim

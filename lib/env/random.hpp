#pragma once
// Reproducible random numbers: a fixed engine (std::mt19937_64, specified exactly by the standard) and
// our own range mappings, so that a seed gives the same draws with every standard library (SPEC §3).
#include <cstdint>
#include <random>

namespace cubeswarm::env {

using Rng = std::mt19937_64;

/// Uniform integer in [0, n), n > 0, without modulo bias (rejection of the incomplete top block).
inline std::uint64_t uniform_below(Rng& rng, std::uint64_t n) {
  const std::uint64_t reject_below = (0 - n) % n;  // 2^64 mod n
  std::uint64_t x = rng();
  while (x < reject_below) x = rng();
  return x % n;
}

/// Uniform double in [0, 1) with 53 random bits.
inline double uniform_unit(Rng& rng) { return double(rng() >> 11) * 0x1.0p-53; }

/// SplitMix64 finaliser: a bijective 64-bit mix.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// Seed of an independent stream `stream` (e.g. environment e of a batch) derived from a run's seed.
constexpr std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  return mix64(mix64(seed) ^ mix64(stream + 0x632be59bd9b4e019ULL));
}

}  // namespace cubeswarm::env

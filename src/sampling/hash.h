// Integer hashing: the only source of randomness in obscura. Every "random" value is a pure
// function of its inputs, so renders are reproducible whatever the thread count or order.
#pragma once

#include <cstdint>

namespace obscura {

// SplitMix64 finaliser (Steele et al. 2014): a bijection on 64 bits with full avalanche.
constexpr uint64_t mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// Order-dependent combination. For a fixed `a` it is a bijection in `b` (and vice versa), so
// distinct keys never collide by construction; the golden-ratio constant keeps (0, 0) off zero.
constexpr uint64_t hash_combine(uint64_t a, uint64_t b) { return mix64(a + 0x9e3779b97f4a7c15ull + mix64(b)); }

// Uniform in [0,1): the top 24 bits fill the float mantissa exactly, so 1.0f is impossible.
constexpr float hash_to_float(uint64_t h) { return static_cast<float>(h >> 40) * 0x1p-24f; }

}  // namespace obscura

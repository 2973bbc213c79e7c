#include "sampling/sobol_sampler.h"

#include "sampling/hash.h"
#include "sampling/permutation.h"

namespace obscura {

namespace {

// 32-bit fixed point to a float in [0,1): the top 24 bits, exact.
float fixed_to_float(uint32_t v) { return static_cast<float>(v >> 8) * 0x1p-24f; }

uint32_t ceil_log2(uint32_t n) {
  uint32_t m = 0;
  while (m < 32 && (uint64_t{1} << m) < n) ++m;
  return m;
}

// Keys of the two coordinates and of the index permutation, from one (seed, element, dim) key.
uint64_t x_key(uint64_t key) { return hash_combine(key, 0); }
uint64_t y_key(uint64_t key) { return hash_combine(key, 1); }
uint64_t perm_key(uint64_t key) { return hash_combine(key, 2); }

}  // namespace

uint32_t owen_scramble(uint32_t value, uint64_t key, uint32_t levels) {
  // One SplitMix finaliser per node of the tree: (level, prefix) is injective in the low 38 bits,
  // the key (already a hash) fills the rest, and mix64 is a bijection with full avalanche, so
  // every node gets its own well-mixed bit with one mix instead of hash_combine's two (the
  // scramble is up to 14 node hashes per point, a visible share of an image's time).
  uint32_t out = 0;
  for (uint32_t d = 0; d < levels; ++d) {
    const uint32_t prefix = d == 0 ? 0u : value >> (32 - d);  // the d digits above digit d
    const uint32_t flip = static_cast<uint32_t>(mix64(key ^ ((uint64_t{d} << 32) | prefix)) >> 63);
    out |= (((value >> (31 - d)) & 1u) ^ flip) << (31 - d);
  }
  if (levels < 32) {
    const uint32_t prefix = levels == 0 ? 0u : value >> (32 - levels);
    const uint32_t low = static_cast<uint32_t>(mix64(key ^ ((uint64_t{levels} << 32) | prefix)) >> 32);
    out |= low & (0xffffffffu >> levels);
  }
  return out;
}

uint32_t sobol_dim0(uint32_t index) {
  uint32_t x = index;
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
  x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
  return (x >> 16) | (x << 16);
}

uint32_t sobol_dim1(uint32_t index) {
  // Direction numbers v_0 = 2^31, v_j = v_{j-1} ^ (v_{j-1} >> 1): column j of the generator
  // matrix (Pascal's triangle mod 2), XORed in for every set bit j of the index.
  uint32_t y = 0;
  for (uint32_t v = 0x80000000u; index != 0; index >>= 1, v ^= v >> 1)
    if (index & 1u) y ^= v;
  return y;
}

SobolSampler::SobolSampler(uint32_t count, uint64_t seed)
    : Sampler(count, seed), levels_(ceil_log2(count)), x_(count), y_(count) {
  for (uint32_t i = 0; i < count; ++i) x_[i] = sobol_dim0(i), y_[i] = sobol_dim1(i);
}

Vec2 SobolSampler::point(uint64_t key, uint32_t i) const {
  return {fixed_to_float(owen_scramble(x_[i], x_key(key), levels_)),
          fixed_to_float(owen_scramble(y_[i], y_key(key), levels_))};
}

Vec2 SobolSampler::get_2d(uint64_t element, uint32_t index, uint32_t dim) const {
  const Slot s = slot(element, index, dim, false);
  const uint64_t key = s.round_key();
  return point(key, permute_index(s.local, count(), perm_key(key)));
}

void SobolSampler::get_2d_set(uint64_t element, uint32_t dim, Vec2* out) const {
  const uint64_t key = slot(element, 0, dim, false).round_key();
  const Permutation perm(count(), perm_key(key));
  for (uint32_t i = 0; i < count(); ++i) out[i] = point(key, perm[i]);
}

void SobolSampler::get_2d_unordered_set(uint64_t element, uint32_t dim, Vec2* out) const {
  const uint64_t key = slot(element, 0, dim, false).round_key();
  for (uint32_t i = 0; i < count(); ++i) out[i] = point(key, i);
}

float SobolSampler::sample_1d(uint64_t element, uint32_t index, uint32_t dim) const {
  const Slot s = slot(element, index, dim, true);
  const uint64_t key = s.round_key();
  return fixed_to_float(owen_scramble(x_[permute_index(s.local, count(), perm_key(key))], x_key(key), levels_));
}

}  // namespace obscura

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

namespace {

// The random bits of the scramble tree, 64 per SplitMix finaliser: node (level d, prefix q) flips
// its digit by bit q mod 64 of the hash of (d, q / 64), and the digits below the tree's `levels`
// are the 32-bit half (prefix mod 2) of the hash of (levels, prefix / 2). (level, group) is
// injective in the low 38 bits, the key (already a hash) fills the rest, and mix64 is a
// bijection with full avalanche, so every node and every leaf gets its own uniform bits; a whole
// set's tree then costs about count / 64 hashes instead of levels per point.
uint64_t node_bits(uint64_t key, uint32_t d, uint32_t q) { return mix64(key ^ ((uint64_t{d} << 32) | (q >> 6))); }
uint32_t node_flip(uint64_t bits, uint32_t q) { return static_cast<uint32_t>(bits >> (q & 63)) & 1u; }
uint32_t leaf_low_bits(uint64_t key, uint32_t levels, uint32_t prefix) {
  const uint64_t h = mix64(key ^ ((uint64_t{levels} << 32) | (prefix >> 1)));
  return static_cast<uint32_t>(prefix & 1u ? h >> 32 : h);
}

}  // namespace

uint32_t owen_scramble(uint32_t value, uint64_t key, uint32_t levels) {
  uint32_t out = 0;
  for (uint32_t d = 0; d < levels; ++d) {
    const uint32_t prefix = d == 0 ? 0u : value >> (32 - d);  // the d digits above digit d
    out |= (((value >> (31 - d)) & 1u) ^ node_flip(node_bits(key, d, prefix), prefix)) << (31 - d);
  }
  if (levels < 32) {
    const uint32_t prefix = levels == 0 ? 0u : value >> (32 - levels);
    out |= leaf_low_bits(key, levels, prefix) & (0xffffffffu >> levels);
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

namespace {

// The top-`levels` flip masks of owen_scramble for every leaf of the tree (every `levels`-digit
// prefix), built level by level: each node's flip is drawn once and shared by the leaves below
// it. masks[p] XOR p's digits are the scrambled top digits of any value with prefix p, exactly
// as owen_scramble computes them.
void leaf_flip_masks(uint64_t key, uint32_t levels, std::vector<uint32_t>& masks) {
  masks.assign(size_t{1} << levels, 0u);
  // After level d, masks[q] (q < 2^(d+1)) holds the flips of digits 0..d for prefix q; children
  // are written from the top down so each parent is read before it is overwritten.
  for (uint32_t d = 0; d < levels; ++d) {
    uint64_t bits = 0;
    for (uint32_t q = (1u << d); q-- > 0;) {
      if ((q & 63) == 63 || q == (1u << d) - 1) bits = node_bits(key, d, q);
      const uint32_t parent = masks[q] | (node_flip(bits, q) << (31 - d));
      masks[2 * q] = parent;
      masks[2 * q + 1] = parent;
    }
  }
}

// owen_scramble(value, key, levels) given the leaf masks of (key, levels).
uint32_t scramble_with_masks(uint32_t value, uint64_t key, uint32_t levels, const std::vector<uint32_t>& masks) {
  if (levels == 0) return leaf_low_bits(key, 0, 0);
  const uint32_t prefix = value >> (32 - levels);
  const uint32_t top = (value ^ masks[prefix]) & ~(0xffffffffu >> levels);
  if (levels == 32) return top;
  return top | (leaf_low_bits(key, levels, prefix) & (0xffffffffu >> levels));
}

}  // namespace

void SobolSampler::get_2d_unordered_set(uint64_t element, uint32_t dim, Vec2* out) const {
  const uint64_t key = slot(element, 0, dim, false).round_key();
  if (levels_ > 16) {  // a tree larger than the set is not worth building
    for (uint32_t i = 0; i < count(); ++i) out[i] = point(key, i);
    return;
  }
  thread_local std::vector<uint32_t> x_masks, y_masks;  // kept warm: no allocation per set
  const uint64_t kx = x_key(key), ky = y_key(key);
  leaf_flip_masks(kx, levels_, x_masks);
  leaf_flip_masks(ky, levels_, y_masks);
  for (uint32_t i = 0; i < count(); ++i)
    out[i] = {fixed_to_float(scramble_with_masks(x_[i], kx, levels_, x_masks)),
              fixed_to_float(scramble_with_masks(y_[i], ky, levels_, y_masks))};
}

float SobolSampler::sample_1d(uint64_t element, uint32_t index, uint32_t dim) const {
  const Slot s = slot(element, index, dim, true);
  const uint64_t key = s.round_key();
  return fixed_to_float(owen_scramble(x_[permute_index(s.local, count(), perm_key(key))], x_key(key), levels_));
}

}  // namespace obscura

// "sobol": the first two dimensions of the Sobol' sequence, Owen-scrambled (nested uniform
// scrambling, Owen 1995) per (seed, element, dim), after Burley's "Practical hash-based Owen
// scrambling" (JCGT 2020): the scramble of every binary digit is a hash of the digits above it, so
// the scrambled points are still a (0, m, 2)-net when count = 2^m, yet each point on its own is
// uniform on [0,1)^2 (the estimator stays unbiased for any count).
//
// Scrambling is exact, not an approximation by a few multiplications: for count <= 2^m the first
// count points have distinct m-digit prefixes in each coordinate, so the top m digits are flipped
// by hashed bits of (level, prefix) and the digits below, which in a full Owen tree would be
// flipped independently per point, are replaced by uniform bits hashed from the full prefix. A
// whole set (get_2d_unordered_set) draws each tree node once, 64 nodes per hash.
//
// Index order is scrambled like Halton's (a seeded permutation of [0, count) per key), so index i
// does not pick the same Sobol' point in every dimension. Indices past count start a fresh
// scramble of the same count points (a new key per round), like the stratified sampler.
#pragma once

#include <vector>

#include "sampling/sampler.h"

namespace obscura {

// Owen scramble of a 32-bit fixed-point value in [0,1): the top `levels` digits (0..32) flipped
// by a hash of (key, level, digits above), the rest uniform bits from (key, all `levels` digits).
uint32_t owen_scramble(uint32_t value, uint64_t key, uint32_t levels);

// Unscrambled Sobol' point `index` as 32-bit fixed point: dimension 0 is the base-2 radical
// inverse, dimension 1 uses the direction numbers of the primitive polynomial x + 1.
uint32_t sobol_dim0(uint32_t index);
uint32_t sobol_dim1(uint32_t index);

class SobolSampler final : public Sampler {
 public:
  SobolSampler(uint32_t count, uint64_t seed);
  const char* name() const override { return "sobol"; }
  Vec2 get_2d(uint64_t element, uint32_t index, uint32_t dim) const override;
  void get_2d_set(uint64_t element, uint32_t dim, Vec2* out) const override;
  void get_2d_unordered_set(uint64_t element, uint32_t dim, Vec2* out) const override;

  // Digits scrambled as a tree: ceil(log2(count)).
  uint32_t levels() const { return levels_; }

 private:
  // 1-D: the scrambled base-2 radical inverse of the permuted index, from its own key.
  float sample_1d(uint64_t element, uint32_t index, uint32_t dim) const override;
  Vec2 point(uint64_t key, uint32_t sobol_index) const;

  uint32_t levels_;
  std::vector<uint32_t> x_, y_;  // unscrambled points 0 .. count-1
};

}  // namespace obscura

// "r2": Roberts' R2 sequence (2018), the 2-D generalisation of the golden-ratio sequence:
// point i = frac(offset + i * (1/g, 1/g^2)) with g the plastic constant (the real root of
// x^3 = x + 1), with a Cranley-Patterson rotation (the offset, uniform per (seed, element, dim)).
// A rank-1 lattice-like sequence: every prefix is well spread, for any count (no power of two or
// square needed). Index scrambling and rounds as for Halton: index round * count + local uses
// point round * count + perm(local), so indices past count continue the sequence.
#pragma once

#include "sampling/sampler.h"

namespace obscura {

// 1/g and 1/g^2 for the plastic constant g = 1.32471795724474602596...
inline constexpr double kR2Alpha1 = 0.75487766624669276005;
inline constexpr double kR2Alpha2 = 0.56984029099805326591;

class R2Sampler final : public Sampler {
 public:
  R2Sampler(uint32_t count, uint64_t seed) : Sampler(count, seed) {}
  const char* name() const override { return "r2"; }
  Vec2 get_2d(uint64_t element, uint32_t index, uint32_t dim) const override;
  void get_2d_set(uint64_t element, uint32_t dim, Vec2* out) const override;
  void get_2d_unordered_set(uint64_t element, uint32_t dim, Vec2* out) const override;

  // The rotation for (element, dim), exposed for tests.
  Vec2 rotation(uint64_t element, uint32_t dim) const;

 private:
  // 1-D: the golden-ratio sequence frac(offset + i / phi) of the permuted index.
  float sample_1d(uint64_t element, uint32_t index, uint32_t dim) const override;
};

}  // namespace obscura

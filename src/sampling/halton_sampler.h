// "halton": the 2-D Halton sequence (bases 2, 3) with a Cranley-Patterson rotation, i.e. a random
// offset added mod 1, per (seed, element, dim); pure Halton shows a visible pattern (section 4.5.4).
// Every dimension uses the same bases 2 and 3 with its own rotation, and with the sample index
// scrambled by a seeded permutation of [0, count) per (seed, element, dim): each element still
// gets exactly the first `count` Halton points, but index i no longer picks the same point in
// every dimension. Index round * count + local uses Halton point round * count + perm(local), so
// indices past count continue the sequence (under the same rotation) instead of repeating it.
#pragma once

#include <vector>

#include "sampling/sampler.h"

namespace obscura {

class HaltonSampler final : public Sampler {
 public:
  HaltonSampler(uint32_t count, uint64_t seed);
  const char* name() const override { return "halton"; }
  Vec2 get_2d(uint64_t element, uint32_t index, uint32_t dim) const override;
  void get_2d_set(uint64_t element, uint32_t dim, Vec2* out) const override;
  void get_2d_unordered_set(uint64_t element, uint32_t dim, Vec2* out) const override;

  // The rotation of get_2d for (element, dim), exposed for tests.
  Vec2 rotation(uint64_t element, uint32_t dim) const;

 private:
  // 1-D: the base-2 radical inverse of the scrambled index, rotated by its own offset.
  float sample_1d(uint64_t element, uint32_t index, uint32_t dim) const override;

  // Radical inverses (bases 2, 3) of 0 .. count-1: the points every element's set is made of.
  std::vector<double> base2_, base3_;
};

}  // namespace obscura

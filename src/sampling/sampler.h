// Sampler: a deterministic point set on [0,1)^2 per element (pixel, texel, vertex, path vertex).
// Stateless, so one instance is shared by all threads; a point is a pure function of
// (seed, element, index, dim), never of thread, tile or call order.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/vec.h"

namespace obscura {

// Named dimensions: each is a 2-D pair with its own offsets and index scramble, so the same
// sample index never lines up across uses. Bounce b uses dim + b * kDimsPerBounce.
namespace Dim {
enum : uint32_t {
  PixelFilter = 0,
  LightSelect,
  LightPoint,
  Obscurance,
  BsdfDirection,
  LobeChoice,
  RussianRoulette,
  kDimsPerBounce
};
}  // namespace Dim

class Sampler {
 public:
  virtual ~Sampler() = default;
  virtual const char* name() const = 0;

  // Samples per element the set was built for (grids need it). Indices >= count are allowed and
  // start a fresh set of count points (a new grid; Halton simply continues its sequence).
  uint32_t count() const { return count_; }
  uint64_t seed() const { return seed_; }

  // Point `index` (0 <= index < count) of element `element` in dimension `dim`. Pure function;
  // both coordinates lie in [0,1).
  virtual Vec2 get_2d(uint64_t element, uint32_t index, uint32_t dim) const = 0;

  // One coordinate in [0,1), drawn from a stream separate from get_2d(element, index, dim) (so a
  // dimension may be used both ways) and stratified over all `count` points, not just one axis.
  float get_1d(uint64_t element, uint32_t index, uint32_t dim) const { return sample_1d(element, index, dim); }

  // All count() points of one element and dimension: out[i] == get_2d(element, i, dim), bit for
  // bit. Estimators call this once per point; samplers override it to share the per-element work
  // (keys, offsets, the index permutation) that get_2d repeats for every index.
  virtual void get_2d_set(uint64_t element, uint32_t dim, Vec2* out) const;

  // The same count() points as get_2d_set, in an order of the sampler's choosing: for estimators
  // that only sum over the set (obscurances), which then skip the index permutation.
  virtual void get_2d_unordered_set(uint64_t element, uint32_t dim, Vec2* out) const { get_2d_set(element, dim, out); }

 protected:
  // Throws InputError when count is 0.
  Sampler(uint32_t count, uint64_t seed);

  // Where a sample sits: `key` identifies its (seed, element, dim, stream); index = round * count
  // + local with local < count. round_key() also tells rounds apart, for fresh sets per round.
  struct Slot {
    uint64_t key;
    uint32_t local;
    uint32_t round;
    uint64_t round_key() const;
  };
  Slot slot(uint64_t element, uint32_t index, uint32_t dim, bool one_d) const;

 private:
  virtual float sample_1d(uint64_t element, uint32_t index, uint32_t dim) const = 0;

  uint32_t count_;
  uint64_t seed_;
  uint64_t seed_hash_;  // mix64(seed_), the first link of every key, hashed once
};

// Creates a sampler by registry name; throws InputError for an unknown name or a zero count.
std::unique_ptr<Sampler> make_sampler(const std::string& name, uint32_t count, uint64_t seed);

// Registry order: random, systematic, stratified, halton (the four of section 4.5), sobol, r2.
std::vector<std::string> sampler_names();

}  // namespace obscura

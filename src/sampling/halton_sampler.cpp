#include "sampling/halton_sampler.h"

#include "sampling/hash.h"
#include "sampling/permutation.h"
#include "sampling/radical_inverse.h"
#include "sampling/unit_interval.h"

namespace obscura {

namespace {

uint64_t halton_index(const Sampler& s, uint64_t key, uint32_t local, uint32_t round) {
  return uint64_t{round} * s.count() + permute_index(local, s.count(), hash_combine(key, 2));
}

// The Cranley-Patterson offset of one (seed, element, dim) key.
Vec2 rotation_for_key(uint64_t key) { return {hash_to_float(hash_combine(key, 0)), hash_to_float(hash_combine(key, 1))}; }

}  // namespace

HaltonSampler::HaltonSampler(uint32_t count, uint64_t seed) : Sampler(count, seed), base2_(count), base3_(count) {
  for (uint32_t i = 0; i < count; ++i) base2_[i] = radical_inverse(2, i), base3_[i] = radical_inverse(3, i);
}

void HaltonSampler::get_2d_set(uint64_t element, uint32_t dim, Vec2* out) const {
  const uint64_t key = slot(element, 0, dim, false).key;
  const Vec2 r = rotation_for_key(key);
  const Permutation perm(count(), hash_combine(key, 2));
  for (uint32_t i = 0; i < count(); ++i) out[i] = {rotate_unit(base2_[perm[i]], r.x), rotate_unit(base3_[perm[i]], r.y)};
}

void HaltonSampler::get_2d_unordered_set(uint64_t element, uint32_t dim, Vec2* out) const {
  const Vec2 r = rotation_for_key(slot(element, 0, dim, false).key);
  for (uint32_t i = 0; i < count(); ++i) out[i] = {rotate_unit(base2_[i], r.x), rotate_unit(base3_[i], r.y)};
}

Vec2 HaltonSampler::rotation(uint64_t element, uint32_t dim) const {
  return rotation_for_key(slot(element, 0, dim, false).key);
}

Vec2 HaltonSampler::get_2d(uint64_t element, uint32_t index, uint32_t dim) const {
  const Slot s = slot(element, index, dim, false);
  return halton_point(halton_index(*this, s.key, s.local, s.round), rotation_for_key(s.key));
}

float HaltonSampler::sample_1d(uint64_t element, uint32_t index, uint32_t dim) const {
  const Slot s = slot(element, index, dim, true);
  return rotate_unit(radical_inverse(2, halton_index(*this, s.key, s.local, s.round)),
                     hash_to_float(hash_combine(s.key, 0)));
}

}  // namespace obscura

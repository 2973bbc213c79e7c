#include "sampling/r2_sampler.h"

#include <cmath>

#include "sampling/hash.h"
#include "sampling/permutation.h"
#include "sampling/unit_interval.h"

namespace obscura {

namespace {

constexpr double kGoldenAlpha = 0.61803398874989484820;  // 1/phi

double frac(double v) { return v - std::floor(v); }

Vec2 rotation_for_key(uint64_t key) { return {hash_to_float(hash_combine(key, 0)), hash_to_float(hash_combine(key, 1))}; }

// frac(i * alpha) then rotated: the product is reduced before the offset is added, so both
// terms are in [0,1) and rotate_unit keeps the result below 1.
Vec2 r2_point(uint64_t i, Vec2 r) {
  const double x = frac(static_cast<double>(i) * kR2Alpha1), y = frac(static_cast<double>(i) * kR2Alpha2);
  return {rotate_unit(x, r.x), rotate_unit(y, r.y)};
}

uint64_t r2_index(const Sampler& s, uint64_t key, uint32_t local, uint32_t round) {
  return uint64_t{round} * s.count() + permute_index(local, s.count(), hash_combine(key, 2));
}

}  // namespace

Vec2 R2Sampler::rotation(uint64_t element, uint32_t dim) const { return rotation_for_key(slot(element, 0, dim, false).key); }

Vec2 R2Sampler::get_2d(uint64_t element, uint32_t index, uint32_t dim) const {
  const Slot s = slot(element, index, dim, false);
  return r2_point(r2_index(*this, s.key, s.local, s.round), rotation_for_key(s.key));
}

void R2Sampler::get_2d_set(uint64_t element, uint32_t dim, Vec2* out) const {
  const uint64_t key = slot(element, 0, dim, false).key;
  const Vec2 r = rotation_for_key(key);
  const Permutation perm(count(), hash_combine(key, 2));
  for (uint32_t i = 0; i < count(); ++i) out[i] = r2_point(perm[i], r);
}

void R2Sampler::get_2d_unordered_set(uint64_t element, uint32_t dim, Vec2* out) const {
  const Vec2 r = rotation_for_key(slot(element, 0, dim, false).key);
  for (uint32_t i = 0; i < count(); ++i) out[i] = r2_point(i, r);
}

float R2Sampler::sample_1d(uint64_t element, uint32_t index, uint32_t dim) const {
  const Slot s = slot(element, index, dim, true);
  const double v = frac(static_cast<double>(r2_index(*this, s.key, s.local, s.round)) * kGoldenAlpha);
  return rotate_unit(v, hash_to_float(hash_combine(s.key, 0)));
}

}  // namespace obscura

#include "sampling/sampler.h"

#include "core/error.h"
#include "sampling/halton_sampler.h"
#include "sampling/hash.h"
#include "sampling/r2_sampler.h"
#include "sampling/random_sampler.h"
#include "sampling/sobol_sampler.h"
#include "sampling/stratified_sampler.h"
#include "sampling/systematic_sampler.h"

namespace obscura {

Sampler::Sampler(uint32_t count, uint64_t seed) : count_(count), seed_(seed), seed_hash_(mix64(seed)) {
  if (count == 0) throw InputError("", "sampler", "sample count must be at least 1");
}

Sampler::Slot Sampler::slot(uint64_t element, uint32_t index, uint32_t dim, bool one_d) const {
  // The 1-D stream gets its own tag so get_1d(d) and get_2d(d) are independent.
  const uint64_t key = hash_combine(hash_combine(seed_hash_, element), (uint64_t{dim} << 1) | (one_d ? 1 : 0));
  return {key, index % count_, index / count_};
}

void Sampler::get_2d_set(uint64_t element, uint32_t dim, Vec2* out) const {
  for (uint32_t i = 0; i < count_; ++i) out[i] = get_2d(element, i, dim);
}

uint64_t Sampler::Slot::round_key() const { return round == 0 ? key : hash_combine(key, round); }

namespace {

// The one table of sampler kinds.
struct SamplerKind {
  const char* name;
  std::unique_ptr<Sampler> (*create)(uint32_t count, uint64_t seed);
};

template <class T>
std::unique_ptr<Sampler> create(uint32_t count, uint64_t seed) {
  return std::make_unique<T>(count, seed);
}

constexpr SamplerKind kSamplerKinds[] = {
    {"random", create<RandomSampler>},
    {"systematic", create<SystematicSampler>},
    {"stratified", create<StratifiedSampler>},
    {"halton", create<HaltonSampler>},
    {"sobol", create<SobolSampler>},
    {"r2", create<R2Sampler>},
};

}  // namespace

std::unique_ptr<Sampler> make_sampler(const std::string& name, uint32_t count, uint64_t seed) {
  for (const SamplerKind& kind : kSamplerKinds)
    if (name == kind.name) return kind.create(count, seed);
  std::string choices;
  for (const SamplerKind& kind : kSamplerKinds) choices += (choices.empty() ? "" : ", ") + std::string(kind.name);
  throw InputError("", "sampler", "unknown sampler '" + name + "' (choose " + choices + ")");
}

std::vector<std::string> sampler_names() {
  std::vector<std::string> names;
  for (const SamplerKind& kind : kSamplerKinds) names.emplace_back(kind.name);
  return names;
}

}  // namespace obscura

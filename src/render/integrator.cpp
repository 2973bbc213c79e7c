#include "render/integrator.h"

#include "core/error.h"
#include "render/ao_integrator.h"
#include "render/obscurance_integrator.h"
#include "render/path_tracer.h"

namespace obscura {

namespace {

struct Entry {
  const char* name;
  std::unique_ptr<Integrator> (*make)(const IntegratorInputs&);
  std::vector<std::string> (*aovs)();
  bool casts_obscurance_rays;
};

template <typename T>
std::unique_ptr<Integrator> make(const IntegratorInputs& inputs) {
  return std::make_unique<T>(inputs);
}

const Entry kRegistry[] = {
    {"obscurance", &make<ObscuranceIntegrator>, &ObscuranceIntegrator::aovs, true},
    {"pathtrace", &make<PathTracer>, &PathTracer::aovs, false},
    {"ao", &make<AoIntegrator>, &AoIntegrator::aovs, true},
};

[[noreturn]] void unknown_integrator(const std::string& name) {
  std::string names;
  for (const Entry& e : kRegistry) names += std::string(names.empty() ? "" : ", ") + e.name;
  throw InputError("", "integrator", "unknown integrator '" + name + "' (choose " + names + ")");
}

}  // namespace

void Integrator::trace_many(const CameraSample* samples, size_t count, Rgb* aovs, RayCounts& counts) const {
  const size_t aov_count = aov_names().size();
  for (size_t i = 0; i < count; ++i) trace(samples[i].ray, samples[i].pixel, samples[i].sample, aovs + i * aov_count, counts);
}

std::unique_ptr<Integrator> make_integrator(const std::string& name, const IntegratorInputs& inputs) {
  for (const Entry& e : kRegistry)
    if (name == e.name) return e.make(inputs);
  unknown_integrator(name);
}

std::vector<std::string> integrator_aov_names(const std::string& name) {
  for (const Entry& e : kRegistry)
    if (name == e.name) return e.aovs();
  unknown_integrator(name);
}

bool integrator_casts_obscurance_rays(const std::string& name) {
  for (const Entry& e : kRegistry)
    if (name == e.name) return e.casts_obscurance_rays;
  unknown_integrator(name);
}

std::vector<std::string> integrator_names() {
  std::vector<std::string> names;
  for (const Entry& e : kRegistry) names.push_back(e.name);
  return names;
}

}  // namespace obscura

#include "obscurance/falloff.h"

#include <cmath>

#include "core/error.h"

namespace obscura {

namespace {

class SqrtFalloff final : public Falloff {
 public:
  const char* name() const override { return "sqrt"; }
  float operator()(float d, float dmax) const override { return std::sqrt(d / dmax); }
  void evaluate(const float* d, uint32_t n, float dmax, float* rho) const override {
    for (uint32_t i = 0; i < n; ++i) rho[i] = std::sqrt(d[i] / dmax);
  }
};

// As printed in eq. 4.4: it reaches only 1 - 1/e at dmax and jumps to 1 beyond, which is why the
// dissertation finds it darker than sqrt.
class ExpFalloff final : public Falloff {
 public:
  const char* name() const override { return "exp"; }
  float operator()(float d, float dmax) const override { return 1.0f - std::exp(-d / dmax); }
};

class StepFalloff final : public Falloff {
 public:
  const char* name() const override { return "step"; }
  float operator()(float, float) const override { return 0.0f; }
  bool is_step() const override { return true; }
};

class LinearFalloff final : public Falloff {
 public:
  const char* name() const override { return "linear"; }
  float operator()(float d, float dmax) const override { return d / dmax; }
  void evaluate(const float* d, uint32_t n, float dmax, float* rho) const override {
    for (uint32_t i = 0; i < n; ++i) rho[i] = d[i] / dmax;
  }
};

struct Entry {
  const char* name;
  std::unique_ptr<Falloff> (*make)();
};

template <typename T>
std::unique_ptr<Falloff> make() {
  return std::make_unique<T>();
}

const Entry kRegistry[] = {
    {"sqrt", &make<SqrtFalloff>},
    {"exp", &make<ExpFalloff>},
    {"step", &make<StepFalloff>},
    {"linear", &make<LinearFalloff>},
};

}  // namespace

std::unique_ptr<Falloff> make_falloff(const std::string& name) {
  for (const Entry& e : kRegistry)
    if (name == e.name) return e.make();
  std::string names;
  for (const Entry& e : kRegistry) names += std::string(names.empty() ? "" : ", ") + e.name;
  throw InputError("", "rho", "unknown falloff '" + name + "' (choose " + names + ")");
}

std::vector<std::string> falloff_names() {
  std::vector<std::string> names;
  for (const Entry& e : kRegistry) names.push_back(e.name);
  return names;
}

}  // namespace obscura

// The ρ(d) functions of eq. 3.1: how much ambient light reaches a point from a direction whose
// nearest occluder is at distance d. Each is 0 at d = 0 and 1 at d >= dmax.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace obscura {

class Falloff {
 public:
  virtual ~Falloff() = default;
  virtual const char* name() const = 0;
  // ρ(d) for 0 <= d < dmax; callers use 1 beyond dmax (no hit).
  virtual float operator()(float d, float dmax) const = 0;
  // rho[i] = (*this)(d[i], dmax) for i < n: one virtual call per batch of rays, and a loop each
  // kind's compiler output can vectorise.
  virtual void evaluate(const float* d, uint32_t n, float dmax, float* rho) const {
    for (uint32_t i = 0; i < n; ++i) rho[i] = (*this)(d[i], dmax);
  }
  // True when ρ is 0 for every hit closer than dmax (classic ambient occlusion): an any-hit
  // occlusion query then suffices, which is cheaper than the closest hit.
  virtual bool is_step() const { return false; }
};

// "sqrt" (default, eq. 4.5), "exp" (eq. 4.4, 1 - e^(-d/dmax)), "step" (ambient occlusion, eq. 4.6),
// "linear" (d/dmax). Throws InputError listing the names for anything else.
std::unique_ptr<Falloff> make_falloff(const std::string& name);
std::vector<std::string> falloff_names();

}  // namespace obscura

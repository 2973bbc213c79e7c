// What an obscurance ray does when it meets a surface that is not (only) diffuse (dissertation
// 6.2.2 and 6.2.4). At each hit one lobe of the material is chosen with probability equal to its
// fraction, so the number of rays does not grow with the number of lobes:
// - diffuse: R(Q) rho(d), with d chosen by the policy below;
// - mirror and dielectric (Snell, Fresnel, total internal reflection): follow the reflected or
//   refracted ray to the first diffuse surface;
// - translucent: R(Q) = translucent_occluder x Rave (between black and Rave), rho = 1;
// - the absorbed remainder (1 - sum of fractions): 0.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace obscura {

enum class NonDiffusePolicy {
  kReflectDistance,  // (a) rho of the first segment P-Q; R of the first diffuse surface found
  kReflectSum,       // (b, default) rho of the summed segments; open (Rave) once the sum reaches dmax
  kAmbient,          // (c) R = Rave, rho = 1 at a mirror or dielectric: no extra rays
};

struct NonDiffuseSettings {
  NonDiffusePolicy policy = NonDiffusePolicy::kReflectSum;
  float translucent_occluder = 0.5f;  // R(Q) of a translucent occluder as a fraction of Rave, in [0, 1]
  uint32_t max_events = 8;            // mirror/glass events followed; beyond that the ray counts as open
};

// "reflect-distance", "reflect-sum", "ambient"; throws InputError listing them for other names.
NonDiffusePolicy parse_nondiffuse_policy(const std::string& name);
const char* nondiffuse_policy_name(NonDiffusePolicy policy);
std::vector<std::string> nondiffuse_policy_names();

}  // namespace obscura

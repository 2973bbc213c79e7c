// One lobe of a surface per scattering event, and a smooth dielectric's choice between reflection
// and refraction: the sampling that the obscurance estimator, the obscurance integrator, the path
// tracer and light shooting share, so that all four choose alike from the same numbers.
//
// The numbers come from the sampler dimensions of the bounce (sampling/sampler.h `Dim`, offset by
// bounce x Dim::kDimsPerBounce): the lobe from the 1-D stream of Dim::LobeChoice, the dielectric's
// reflect-or-refract from the 1-D stream of Dim::BsdfDirection (a diffuse lobe's direction is the
// 2-D stream of the same dimension), Russian roulette from Dim::RussianRoulette.
#pragma once

#include <cstdint>

#include "core/vec.h"

namespace obscura {

// A surface's lobe fractions in the order they are chosen; what their sum leaves is absorbed.
// Glossy (geometry/phong_lobe.h) comes last so that materials without it choose as they did
// before it existed.
struct LobeFractions {
  float diffuse = 0, specular = 0, transparent = 0, translucent = 0, glossy = 0;
  float sum() const { return diffuse + specular + transparent + translucent + glossy; }
};

enum class Lobe : uint8_t { kDiffuse, kSpecular, kTransparent, kTranslucent, kGlossy, kAbsorbed };

// The lobe whose interval of [0, 1) holds u: [0, diffuse) diffuse, then specular, transparent,
// translucent and glossy in turn, and past their sum kAbsorbed. With u uniform, each lobe's
// probability is its fraction.
Lobe choose_lobe(const LobeFractions& f, float u);

// The same choice with u scaled to the sum of the fractions: lobe i with probability
// f_i / sum, never kAbsorbed unless every fraction is 0. For integrators that follow one lobe of
// a subset (the obscurance integrator's mirror or glass continuation) and weight it by the sum.
Lobe choose_lobe_scaled(const LobeFractions& f, float u);

struct DielectricSample {
  Vec3 direction;
  bool reflected;  // false: refracted into the other side
};

// Reflection or refraction of `wo` (unit, pointing away from the surface on the side of the unit
// normal `n`) at a smooth dielectric: reflected with the Fresnel probability (always under total
// internal reflection, where the Fresnel reflectance is 1), otherwise refracted by Snell's law.
// `front_face`: wo is on the side the surface faces, so the ray goes from air (1) into the
// material (ior); otherwise from the material into air.
DielectricSample sample_dielectric(Vec3 wo, Vec3 n, bool front_face, float ior, float u);

}  // namespace obscura

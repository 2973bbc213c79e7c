// Surface description shared by every integrator: a mix of lobes plus emission.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "core/rgb.h"
#include "core/vec.h"
#include "geometry/lobes.h"
#include "image/texture.h"

namespace obscura {

// The lobe fractions are probabilities of choosing each lobe at a hit and sum to at most 1
// (what is left is absorbed). All colours are linear RGB in [0, 1]; emission is radiance.
struct Material {
  std::string name;
  Rgb color{0.8f};  // diffuse reflectivity (multiplied by the texture when present)
  std::shared_ptr<const Texture> color_texture;
  float diffuse = 1.0f;      // Lambertian reflection
  float specular = 0.0f;     // ideal mirror
  float transparent = 0.0f;  // smooth dielectric (Fresnel reflection and refraction)
  float translucent = 0.0f;  // Lambertian transmission to the back side
  // Normalised Phong lobe (geometry/phong_lobe.h) of reflectance glossy_color; the path tracer
  // follows it; the obscurance side shades it as a diffuse lobe of glossy_color (an obscurance
  // has no viewing direction to be glossy about).
  float glossy = 0.0f;
  Rgb glossy_color{1.0f};
  float glossy_exponent = 50.0f;  // Phong exponent: higher is sharper; 1 is nearly diffuse
  Rgb specular_color{1.0f};
  Rgb transmission_color{1.0f};
  float ior = 1.5f;
  Rgb emission{0.0f};  // emitted radiance, front side only
  bool two_sided = true;  // false: back faces are black to the renderer (emission is always front only)
  // Inner obscurances (dissertation 6.2.3, eq. 6.1) of a solid translucent material: when
  // inner_dmax > 0 the translucent lobe shows a(P) Rave IA times the mean of
  // gamma(d) = 1 - sqrt(d / inner_dmax) over cosine rays into the object, instead of light
  // transmitted from the back side. `absorption` is a(P).
  Rgb absorption{1.0f};
  float inner_dmax = 0.0f;
  // Leaves and thin cards (6.2.3): the back side's obscurance, times this translucency factor,
  // adds to the front's indirect light. Unset, the factor is the translucent fraction, so the
  // back's indirect light follows the lobe as its direct light does; set, it is separate from
  // the fraction (which keeps governing direct light through the card and the path tracer).
  std::optional<float> translucency;
  // Coverage (alpha): alpha_factor times alpha_texture's alpha channel (it may be color_texture).
  // Mask (leaf cards, glTF MASK): where the coverage is below alpha_cutoff the surface is a hole
  // for every ray. Blend (glTF BLEND): every ray passes through with probability 1 - coverage,
  // decided by a hash of the ray and the triangle, so the same ray always decides alike.
  enum class AlphaMode { kMask, kBlend };
  std::shared_ptr<const Texture> alpha_texture;
  float alpha_factor = 1.0f;
  AlphaMode alpha_mode = AlphaMode::kMask;
  float alpha_cutoff = 0.5f;

  // The surface colour at a texture coordinate: `color` times the texture, before lobe fractions.
  Rgb tint(Vec2 uv) const { return color_texture ? color * color_texture->lookup(uv) : color; }
  // Diffuse reflectivity at a texture coordinate, including the lobe fraction: R(P) of eq. 3.2.
  Rgb diffuse_reflectivity(Vec2 uv) const { return tint(uv) * diffuse; }
  // Area-averaged diffuse reflectivity, for Rave (eq. 3.4).
  Rgb average_diffuse_reflectivity() const {
    return (color_texture ? color * color_texture->average() : color) * diffuse;
  }
  // The factor of the back side's obscurance (times tint and transmission colour).
  float back_obscurance_factor() const { return translucency.value_or(translucent); }
  LobeFractions lobe_fractions() const { return {diffuse, specular, transparent, translucent, glossy}; }
  // What the obscurance side (integrator, estimator, light shooting) reflects as if diffuse:
  // the Lambertian lobe and the glossy lobe's reflectance.
  Rgb glossy_reflectivity() const { return glossy_color * glossy; }
  bool is_emissive() const { return !emission.is_black(); }
  bool is_purely_diffuse() const { return specular == 0 && transparent == 0 && translucent == 0 && glossy == 0; }
  bool has_inner_obscurance() const { return translucent > 0 && inner_dmax > 0; }
  // Some rays may pass through: a coverage texture, or a constant coverage below 1.
  bool is_alpha_cut() const { return alpha_texture != nullptr || alpha_factor < 1; }
};

}  // namespace obscura

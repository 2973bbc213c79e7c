// The ambient term of eq. 3.2: average reflectivity Rave (eq. 3.4) and ambient intensity IA
// (eq. 3.3 without colour bleeding, eq. 4.2 with it), from the scene's areas and emissions, or
// from a given ambient light arriving at open points (scenes that are not enclosures).
#pragma once

#include "core/rgb.h"
#include "scene/scene.h"

namespace obscura {

// Where a term's IA came from, in the order resolve_ambient (render/ambient_term.h) prefers them.
// kLocal: IA varies per point (render/ambient_field.h); the term's IA is then the light-shot one.
enum class AmbientSource { kOverride, kLightShot, kLocal, kOpenAmbient, kAnalytic };
const char* ambient_source_name(AmbientSource source);  // "override", "light shot", "local", "open ambient", "analytic"

struct AmbientTerm {
  Rgb average_reflectivity;  // Rave: area-weighted diffuse reflectivity of every surface
  Rgb ambient_intensity;     // IA, as radiance: indirect light = R(P) * IA * W(P)
  double total_area = 0;     // Atotal
  // Sum of A_i * E_i of eq. 3.3 in radiance units (flux / pi): emissive triangles give A * Le,
  // point lights 4 I, directional lights E * (area facing the light) / pi.
  Rgb emitted;
  bool clamped = false;  // some channel of Rave was >= 1 and was limited so IA stays finite
  AmbientSource source = AmbientSource::kAnalytic;
};

// Eq. 3.3 / 4.2. Directional lights count the whole area facing them as lit (an upper bound:
// occlusion is ignored; light shooting, dissertation 4.6, is the accurate alternative).
AmbientTerm compute_ambient(const Scene& scene, bool color_bleeding);

// IA from a given Rave and emitted sum, for users who override Rave.
Rgb ambient_intensity(Rgb average_reflectivity, Rgb emitted, double total_area, bool color_bleeding);

// IA that gives an open point (every obscurance ray meets nothing within dmax) the indirect light
// R(P) * open_light in either colour-bleeding mode. Indirect light is R(P) * IA * W(P), and an open
// point's W is 1 without colour bleeding (IA = open_light) but Rave with it (eq. 4.1: rays that
// meet nothing see the average reflectivity), so there IA = open_light / Rave; a channel whose
// Rave is 0 has no indirect light at open points in that mode, and gets IA 0.
Rgb ambient_intensity_for_open_light(Rgb open_light, Rgb average_reflectivity, bool color_bleeding);

// IA without the light reflected once, for when that first bounce is added explicitly (the
// virtual point lights of --expand-direct, 4.4). Eq. 4.2 is the geometric series
// (E / A)(1 + Rave + Rave^2 + ...) whose first term, the direct light, is what the VPLs reflect;
// eq. 3.3 is the same series times Rave. Either way the rest is Rave x IA.
Rgb ambient_intensity_after_first_bounce(Rgb average_reflectivity, Rgb ambient_intensity);

}  // namespace obscura

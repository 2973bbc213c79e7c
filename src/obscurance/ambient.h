// The ambient term of eq. 3.2: average reflectivity Rave (eq. 3.4) and ambient intensity IA
// (eq. 3.3 without colour bleeding, eq. 4.2 with it), from the scene's areas and emissions.
#pragma once

#include "core/rgb.h"
#include "scene/scene.h"

namespace obscura {

struct AmbientTerm {
  Rgb average_reflectivity;  // Rave: area-weighted diffuse reflectivity of every surface
  Rgb ambient_intensity;     // IA, as radiance: indirect light = R(P) * IA * W(P)
  double total_area = 0;     // Atotal
  // Sum of A_i * E_i of eq. 3.3 in radiance units (flux / pi): emissive triangles give A * Le,
  // point lights 4 I, directional lights E * (area facing the light) / pi.
  Rgb emitted;
  bool clamped = false;  // some channel of Rave was >= 1 and was limited so IA stays finite
};

// Eq. 3.3 / 4.2. Directional lights count the whole area facing them as lit (an upper bound:
// occlusion is ignored; light shooting, dissertation 4.6, is the accurate alternative).
AmbientTerm compute_ambient(const Scene& scene, bool color_bleeding);

// IA from a given Rave and emitted sum, for users who override Rave.
Rgb ambient_intensity(Rgb average_reflectivity, Rgb emitted, double total_area, bool color_bleeding);

}  // namespace obscura

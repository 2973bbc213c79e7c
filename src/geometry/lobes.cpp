#include "geometry/lobes.h"

#include "geometry/dielectric.h"

namespace obscura {

Lobe choose_lobe(const LobeFractions& f, float u) {
  if ((u -= f.diffuse) < 0) return Lobe::kDiffuse;
  if ((u -= f.specular) < 0) return Lobe::kSpecular;
  if ((u -= f.transparent) < 0) return Lobe::kTransparent;
  if ((u -= f.translucent) < 0) return Lobe::kTranslucent;
  if ((u -= f.glossy) < 0) return Lobe::kGlossy;
  return Lobe::kAbsorbed;
}

Lobe choose_lobe_scaled(const LobeFractions& f, float u) {
  const Lobe lobe = choose_lobe(f, u * f.sum());
  if (lobe != Lobe::kAbsorbed) return lobe;
  // u * sum rounded up to the sum: the last lobe with a fraction.
  if (f.glossy > 0) return Lobe::kGlossy;
  if (f.translucent > 0) return Lobe::kTranslucent;
  if (f.transparent > 0) return Lobe::kTransparent;
  if (f.specular > 0) return Lobe::kSpecular;
  return f.diffuse > 0 ? Lobe::kDiffuse : Lobe::kAbsorbed;
}

DielectricSample sample_dielectric(Vec3 wo, Vec3 n, bool front_face, float ior, float u) {
  const float eta = front_face ? ior : 1.0f / ior;  // n_transmitted / n_incident
  DielectricSample s;
  s.reflected = u < fresnel_dielectric(dot(wo, n), eta) || !refract(wo, n, eta, &s.direction);
  if (s.reflected) s.direction = reflect(wo, n);
  return s;
}

}  // namespace obscura

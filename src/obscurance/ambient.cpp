#include "obscurance/ambient.h"

#include <algorithm>

namespace obscura {

namespace {
constexpr float kMaxReflectivity = 0.999f;  // keeps 1 / (1 - Rave) finite
}

Rgb ambient_intensity(Rgb rave, Rgb emitted, double total_area, bool color_bleeding) {
  if (total_area <= 0) return Rgb(0.0f);
  Rgb ia;
  for (int c = 0; c < 3; ++c) {
    const float r = std::min(rave[c], kMaxReflectivity);
    const float geometric = 1.0f / (1.0f - r);
    // Without colour bleeding W carries no reflectivity, so IA carries Rave itself (eq. 3.3).
    ia[c] = static_cast<float>((color_bleeding ? geometric : r * geometric) * emitted[c] / total_area);
  }
  return ia;
}

const char* ambient_source_name(AmbientSource source) {
  switch (source) {
    case AmbientSource::kOverride: return "override";
    case AmbientSource::kLightShot: return "light shot";
    case AmbientSource::kLocal: return "local";
    case AmbientSource::kOpenAmbient: return "open ambient";
    case AmbientSource::kAnalytic: return "analytic";
  }
  return "analytic";
}

Rgb ambient_intensity_for_open_light(Rgb open_light, Rgb rave, bool color_bleeding) {
  if (!color_bleeding) return open_light;
  Rgb ia;
  for (int c = 0; c < 3; ++c) ia[c] = rave[c] > 0 ? open_light[c] / rave[c] : 0.0f;
  return ia;
}

Rgb ambient_intensity_after_first_bounce(Rgb rave, Rgb ia) {
  Rgb later;
  for (int c = 0; c < 3; ++c) later[c] = std::clamp(rave[c], 0.0f, kMaxReflectivity) * ia[c];
  return later;
}

AmbientTerm compute_ambient(const Scene& scene, bool color_bleeding) {
  AmbientTerm a;
  double reflect[3] = {0, 0, 0}, emit[3] = {0, 0, 0};
  for (const SceneObject& object : scene.objects) {
    const Material& m = scene.materials[object.material];
    const Rgb r = m.average_diffuse_reflectivity() + m.glossy_reflectivity();  // glossy reflects as diffuse here
    const double area = object.mesh.area();
    a.total_area += area;
    for (int c = 0; c < 3; ++c) {
      reflect[c] += area * r[c];
      emit[c] += area * m.emission[c];
    }
    for (const DirectionalLight& light : scene.directional_lights) {
      double facing = 0;
      for (size_t t = 0; t < object.mesh.triangle_count(); ++t) {
        const TriangleMesh& mesh = object.mesh;
        const Vec3 p0 = mesh.positions[mesh.indices[3 * t]], p1 = mesh.positions[mesh.indices[3 * t + 1]],
                   p2 = mesh.positions[mesh.indices[3 * t + 2]];
        // Two-sided surfaces face the light with one side or the other.
        const Vec3 n2a = cross(p1 - p0, p2 - p0);
        facing += 0.5 * std::fabs(dot(n2a, light.direction));
      }
      for (int c = 0; c < 3; ++c) emit[c] += facing * light.irradiance[c] / 3.14159265358979;
    }
  }
  for (const PointLight& light : scene.point_lights)
    for (int c = 0; c < 3; ++c) emit[c] += 4.0 * light.intensity[c];
  for (int c = 0; c < 3; ++c) {
    a.average_reflectivity[c] = a.total_area > 0 ? static_cast<float>(reflect[c] / a.total_area) : 0.0f;
    a.emitted[c] = static_cast<float>(emit[c]);
    if (a.average_reflectivity[c] > kMaxReflectivity) a.clamped = true;
  }
  a.ambient_intensity = ambient_intensity(a.average_reflectivity, a.emitted, a.total_area, color_bleeding);
  return a;
}

}  // namespace obscura

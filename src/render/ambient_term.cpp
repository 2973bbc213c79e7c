#include "render/ambient_term.h"

#include "sampling/hash.h"

namespace obscura {

AmbientTerm resolve_ambient(const Scene& scene, const ObscuranceSettings& settings) {
  AmbientTerm a = compute_ambient(scene, settings.color_bleeding);
  if (settings.average_reflectivity) {
    a.average_reflectivity = *settings.average_reflectivity;
    a.ambient_intensity = ambient_intensity(a.average_reflectivity, a.emitted, a.total_area, settings.color_bleeding);
  }
  if (settings.ambient_intensity) {
    a.ambient_intensity = *settings.ambient_intensity;
    a.source = AmbientSource::kOverride;
  } else if (settings.open_ambient) {
    a.ambient_intensity =
        ambient_intensity_for_open_light(*settings.open_ambient, a.average_reflectivity, settings.color_bleeding);
    a.source = AmbientSource::kOpenAmbient;
  }
  return a;
}

AmbientTerm resolve_ambient(const RayScene& scene, const ObscuranceSettings& settings, uint64_t seed,
                            std::optional<LightShotAmbient>* shot) {
  AmbientTerm a = resolve_ambient(scene.scene(), settings);
  shot->reset();
  if (settings.ambient != "lightshot" && !settings.expand_direct) return a;
  *shot = shoot_from_lights(scene, settings.lightshot_paths, hash_combine(seed, 0x4c53), settings.vpls);
  if (settings.ambient == "lightshot" && (*shot)->valid()) {
    if (!settings.average_reflectivity) a.average_reflectivity = (*shot)->average_reflectivity;
    if (!settings.ambient_intensity) {
      a.ambient_intensity = settings.color_bleeding ? (*shot)->ambient_intensity
                                                    : (*shot)->ambient_intensity_no_color_bleeding;
      a.source = AmbientSource::kLightShot;
    }
  }
  if (!settings.expand_direct) (*shot)->vpls.clear();
  return a;
}

Rgb ambient_beside_vpls(const AmbientTerm& a, const ObscuranceSettings& settings, const LightShotAmbient& shot) {
  if (a.source == AmbientSource::kOverride || a.source == AmbientSource::kOpenAmbient) return a.ambient_intensity;
  if (a.source == AmbientSource::kLightShot && shot.valid())
    return settings.color_bleeding ? shot.later_ambient_intensity : shot.later_ambient_intensity_no_color_bleeding;
  return ambient_intensity_after_first_bounce(a.average_reflectivity, a.ambient_intensity);
}

}  // namespace obscura

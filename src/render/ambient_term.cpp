#include "render/ambient_term.h"

#include <algorithm>
#include <cmath>

#include "obscurance/falloff.h"
#include "render/render_job.h"
#include "sampling/hash.h"
#include "sampling/sampler.h"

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

namespace {

AmbientFieldSettings field_settings(const ObscuranceSettings& settings) {
  AmbientFieldSettings fs;
  fs.cells = settings.ambient_cells;
  fs.min_bounce = settings.expand_direct ? 3 : 2;
  return fs;
}

// The field of `paths` paths: arrivals from the shot, then W at area samples with the shot's Rave.
std::shared_ptr<AmbientField> measure_field(const RayScene& scene, const ObscuranceSettings& settings, uint64_t seed,
                                            uint32_t paths, Rgb average_reflectivity, LightShotAmbient* shot) {
  const AmbientFieldSettings fs = field_settings(settings);
  auto field = std::make_shared<AmbientField>(scene.scene().shared_bounds(), fs);
  *shot = shoot_from_lights(scene, paths, hash_combine(seed, 0x4c53), settings.vpls,
                            [&](const PhotonArrival* a, size_t n) { field->add_arrivals(a, n); });
  const Rgb rave = settings.average_reflectivity ? *settings.average_reflectivity
                   : shot->valid()               ? shot->average_reflectivity
                                                 : average_reflectivity;
  // The render's W: its falloff, dmax, colour bleeding, open value and non-diffuse policy.
  const float dmax = settings.dmax ? *settings.dmax : default_dmax(scene.scene());
  const auto falloff = make_falloff(settings.rho);
  const auto sampler = make_sampler("halton", fs.rays_per_sample, hash_combine(seed, 0x4146));
  const ObscuranceEstimator estimator(scene, *falloff, *sampler, dmax, settings.color_bleeding, rave,
                                      nondiffuse_settings(settings));
  field->add_area_samples(scene, estimator, hash_combine(seed, 0x4153));
  field->finish(shot->paths);
  return field;
}

// Paths for the asked error, from a pilot shot of the first kPilotPaths paths (arrivals only):
// its errors scale as 1 / sqrt(paths). "local" also asks the cells' light for
// kLocalErrorFactor x lightshot_error: interpolation averages about eight cells, and on the
// Cornell box 4x the paths (a 4 % cell error) moved the indirect light's mean relative error
// against path tracing only from 0.063 to 0.046, at 4x the cost.
uint32_t paths_for_error(const RayScene& scene, const ObscuranceSettings& settings, uint64_t seed) {
  AmbientField pilot(scene.scene().shared_bounds(), field_settings(settings));
  shoot_from_lights(scene, kPilotPaths, hash_combine(seed, 0x4c53), 0,
                    [&](const PhotonArrival* a, size_t n) { pilot.add_arrivals(a, n); });
  const AmbientField::LightError e = pilot.light_error();
  double scale = std::pow(e.global / settings.lightshot_error, 2);
  if (settings.ambient == "local") scale = std::max(scale, std::pow(e.local / (kLocalErrorFactor * settings.lightshot_error), 2));
  const double wanted = std::ceil(double(kPilotPaths) * scale);
  return uint32_t(std::clamp(wanted, double(kPilotPaths), double(kMaxAutoPaths)));
}

}  // namespace

AmbientTerm resolve_ambient(const RayScene& scene, const ObscuranceSettings& settings, uint64_t seed,
                            std::optional<LightShotAmbient>* shot, std::shared_ptr<const AmbientField>* field) {
  AmbientTerm a = resolve_ambient(scene.scene(), settings);
  shot->reset();
  if (field) field->reset();
  // An IA override wins over any measurement: shoot only for the VPLs then.
  const bool measured = (settings.ambient == "lightshot" || settings.ambient == "local") && !settings.ambient_intensity;
  if (!measured && !settings.expand_direct) return a;
  LightShotAmbient tallies;
  std::shared_ptr<AmbientField> measured_field;
  if (measured) {
    const uint32_t paths = settings.lightshot_paths ? *settings.lightshot_paths : paths_for_error(scene, settings, seed);
    measured_field = measure_field(scene, settings, seed, paths, a.average_reflectivity, &tallies);
  } else {  // VPLs only
    tallies = shoot_from_lights(scene, settings.lightshot_paths.value_or(kPilotPaths), hash_combine(seed, 0x4c53),
                                settings.vpls);
  }
  *shot = std::move(tallies);
  if (measured && (*shot)->valid()) {
    if (!settings.average_reflectivity) a.average_reflectivity = (*shot)->average_reflectivity;
    if (!settings.ambient_intensity) {
      a.ambient_intensity = measured_field->global();
      a.source = settings.ambient == "local" ? AmbientSource::kLocal : AmbientSource::kLightShot;
    }
  }
  if (field) *field = measured_field;
  if (!settings.expand_direct) (*shot)->vpls.clear();
  return a;
}

Rgb ambient_beside_vpls(const AmbientTerm& a) {
  if (a.source == AmbientSource::kOverride || a.source == AmbientSource::kOpenAmbient ||
      a.source == AmbientSource::kLightShot || a.source == AmbientSource::kLocal)
    return a.ambient_intensity;
  return ambient_intensity_after_first_bounce(a.average_reflectivity, a.ambient_intensity);
}

}  // namespace obscura

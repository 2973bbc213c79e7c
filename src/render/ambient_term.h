// The ambient term (Rave, IA) that render, bake, probe and info all use: one function decides it,
// so what `info` prints is what a render or bake of the same scene and settings multiplies by.
#pragma once

#include <cstdint>
#include <optional>

#include "accel/ray_scene.h"
#include "obscurance/ambient.h"
#include "render/light_shooting.h"
#include "render/settings.h"

namespace obscura {

// Rave and IA without light shooting, first match wins:
//  1. the overrides settings.average_reflectivity / ambient_intensity (Rave overridden alone
//     recomputes the analytic IA from it);
//  2. settings.open_ambient, the light arriving at an open point (mesh files without emitters get
//     0.5: around an isolated model the enclosure formulas overestimate IA several times),
//     converted for the colour-bleeding mode so an open point gets R(P) * open_ambient in both
//     (obscurance/ambient.h, ambient_intensity_for_open_light);
//  3. eq. 3.3 (without colour bleeding) or eq. 4.2 (with it) from the scene's areas and emitters.
AmbientTerm resolve_ambient(const Scene& scene, const ObscuranceSettings& settings);

// The same, with light shooting (4.6) where the settings ask for it: settings.ambient "lightshot"
// takes Rave and IA from `settings.lightshot_paths` paths shot from the lights (before 2 and 3,
// after the overrides); `shot` receives the estimates, and keeps the virtual point lights when
// settings.expand_direct is on. Deterministic for a seed.
AmbientTerm resolve_ambient(const RayScene& scene, const ObscuranceSettings& settings, uint64_t seed,
                            std::optional<LightShotAmbient>* shot);

// IA beside --expand-direct's virtual point lights, which carry the first bounce: only the later
// bounces (analytic: Rave x IA; light shot: the second and later hits). An override or an open
// ambient light is left as given (it is not the lights' bounce).
Rgb ambient_beside_vpls(const AmbientTerm& ambient, const ObscuranceSettings& settings, const LightShotAmbient& shot);

}  // namespace obscura

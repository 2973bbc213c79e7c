// The ambient term (Rave, IA) that render, bake, probe and info all use: one function decides it,
// so what `info` prints is what a render or bake of the same scene and settings multiplies by.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include "accel/ray_scene.h"
#include "obscurance/ambient.h"
#include "render/ambient_field.h"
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
// or "local" (or expand_direct, for its VPLs) shoots light paths; then Rave is the light's, and IA
// the light-shot IA of render/ambient_field.h, measured against the W of these settings (dmax
// resolved as render and bake resolve it). `shot` receives the shooter's tallies (with the VPLs
// when settings.expand_direct is on); `field`, when given, the field itself (what "local" looks IA
// up in, where the term's source is kLocal; without `field` a "local" caller gets the light-shot
// IA). The path
// count is settings.lightshot_paths, or chosen from settings.lightshot_error by a pilot shot.
// Beside the VPLs of expand_direct the field counts the third and later arrivals only.
// Deterministic for a seed.
AmbientTerm resolve_ambient(const RayScene& scene, const ObscuranceSettings& settings, uint64_t seed,
                            std::optional<LightShotAmbient>* shot,
                            std::shared_ptr<const AmbientField>* field = nullptr);

// IA beside --expand-direct's virtual point lights, which carry the first bounce: only the later
// bounces (analytic: Rave x IA; light shot: resolve_ambient already counted the later arrivals
// only). An override or an open ambient light is left as given (it is not the lights' bounce).
Rgb ambient_beside_vpls(const AmbientTerm& ambient);

// The light paths resolve_ambient shoots when the settings give no count: a pilot of kPilotPaths
// paths, scaled by the square of its relative error over settings.lightshot_error (the cells'
// light over kLocalErrorFactor x that too, with "local"), between kPilotPaths and kMaxAutoPaths.
// --expand-direct alone shoots kPilotPaths.
inline constexpr uint32_t kPilotPaths = 16384, kMaxAutoPaths = 1u << 22;
inline constexpr double kLocalErrorFactor = 8;

}  // namespace obscura

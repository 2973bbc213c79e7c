// Scenes built in code, addressed as builtin:NAME: the measured Cornell box and the analytic test
// scenes (a uniform emitting enclosure for furnace tests, an open plane).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace obscura {

// "cornell-box": the Cornell Program of Computer Graphics' measured box in metres (no front wall;
//   walls face inwards, the blocks outwards), its reflectances, the light quad just under the
//   ceiling facing down (material "light", radiance (17, 12, 4)) and the published camera.
// "furnace": the inside of a sphere of radius 1 (64 x 32 segments, closed) with reflectance 0.5
//   and emitted radiance 1, camera at the centre: radiance everywhere is Le / (1 - a) = 2.
// "open-plane": a 20 x 20 quad at y = 0 facing up, reflectance 0.5, a directional light straight
//   down (irradiance 1), camera above looking down at an angle.
// Returns nullopt for an unknown name.
std::optional<Scene> make_builtin_scene(const std::string& name);

// The names make_builtin_scene accepts (also declared in scene/scene_loader.h).
std::vector<std::string> builtin_scene_names();

}  // namespace obscura

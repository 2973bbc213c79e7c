// Built-in demonstration scenes for obscurances in non-diffuse environments (dissertation 6.2 and
// 4.4), addressed as builtin:NAME:
// "kitchen-vase[-mirror|-glass|-wax|-mixed]": a vase on a table in a kitchen-like room (4 x 2.6 x
//   3.5 m, a ceiling lamp, a counter and cabinets, an orange beside the vase), the vase diffuse
//   white, a perfect mirror, glass (ior 1.5), wax (translucent with inner obscurances, 6.2.3) or a
//   mixture of all four lobes (6.2.4). The vase is hollow with 6 mm walls and a solid foot.
// "plant": a potted plant of 40 alpha-cut leaf cards (two-sided, partly translucent; the leaf
//   shape is an alpha texture generated in memory) against a wall, lit by the sun and a lamp.
// "cornell-aimed": the Cornell box with its lamp turned to face the red wall from 0.13 m away, so
//   the red wall is the important secondary reflector of 4.4.
// "cornell-moving": the Cornell box with a striped ball rolling without slipping across the floor
//   in front of the blocks, frames 0 to 72 at 24 fps (an animated scene, scene/animation.h).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace obscura {

std::optional<Scene> make_demo_scene(const std::string& name);
std::vector<std::string> demo_scene_names();

}  // namespace obscura

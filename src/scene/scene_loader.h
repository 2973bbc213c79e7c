// One entry point for every way a user names a scene.
#pragma once

#include <string>
#include <vector>

#include "scene/scene.h"

namespace obscura {

// "builtin:NAME", a JSON scene file (.json), or a mesh file (.obj .ply .gltf .glb .fbx ...) which
// gets a camera framing its bounds and a default light. Throws InputError.
Scene load_scene(const std::string& path_or_builtin);

// Built-in scenes, addressed as builtin:NAME.
std::vector<std::string> builtin_scene_names();

}  // namespace obscura

// One entry point for every way a user names a scene.
#pragma once

#include <string>
#include <vector>

#include "scene/scene.h"

namespace obscura {

// The sky-like light arriving at an open point of a mesh file that has no emitters of its own
// (its obscurance settings' open_ambient, see render/ambient_term.h).
inline constexpr float kMeshFileOpenAmbient = 0.5f;

// "builtin:NAME", a JSON scene file (.json), or a mesh file (.obj .ply .gltf .glb .fbx) which
// gets a camera framing its bounds, a directional light and, without emitters of its own, the
// open ambient light kMeshFileOpenAmbient. An animated scene comes at rest, with its
// animation_bounds set (scene/scene_at_frame.h gives a frame). Throws InputError.
Scene load_scene(const std::string& path_or_builtin);

// Built-in scenes, addressed as builtin:NAME.
std::vector<std::string> builtin_scene_names();

}  // namespace obscura

// The JSON scene format, version 1 (docs/scene-format.md): strict, so that every unknown or
// misspelt key, wrong type, out-of-range value or dangling reference is an InputError naming the
// file and the key path ("key /materials/red/colour") or, for syntax errors, "line L, column C".
#pragma once

#include <string>

#include "scene/scene.h"

namespace obscura {

// The scene format version this build reads and writes.
inline constexpr int kSceneFormatVersion = 1;

// Reads a scene file; relative file names inside it (meshes, textures) are resolved against the
// scene file's directory. Throws InputError.
Scene parse_scene_json(const std::string& path);

// Same, from text already in memory. `name_for_messages` is the file named in errors and
// Scene::source; `base_dir` resolves relative file names ("" = the current directory).
Scene parse_scene_json_text(const std::string& text, const std::string& name_for_messages, const std::string& base_dir);

}  // namespace obscura

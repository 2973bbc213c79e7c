// The JSON scene format, version 1 (docs/scene-format.md): strict, so that every unknown or
// misspelt key, wrong type, out-of-range value or dangling reference is an InputError naming the
// file and the key path ("key /materials/red/colour") or, for syntax errors, "line L, column C".
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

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

// Every field of a material by the scene-format key that sets it (importer-only fields too), with
// its value; texture fields give their size, and the texture itself for its texels. The reader's
// own table, so whatever compares materials (bake checkpoints) sees every field the format has.
struct MaterialFieldValue {
  std::string key;
  nlohmann::json value;
  const Texture* texture = nullptr;
};
std::vector<MaterialFieldValue> material_field_values(const Material& m);

}  // namespace obscura

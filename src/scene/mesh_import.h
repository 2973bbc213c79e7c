// Meshes from files: OBJ+MTL, glTF 2.0 (.gltf/.glb) and FBX through assimp, after the checks of
// mesh_file_checks.h; PLY through our own reader (ply_reader.h). No other format is read.
#pragma once

#include <string>

#include "core/transform.h"
#include "scene/scene.h"

namespace obscura {

struct MeshImportOptions {
  Transform transform;  // applied to every imported mesh
  // When set, every imported mesh uses this material instead of the file's own.
  std::optional<uint32_t> material_override;
};

// The frame rate a mesh file's animation gets when no scene gives one.
inline constexpr double kDefaultFramesPerSecond = 24;

// Appends the file's meshes (transformed to world space) as objects of `scene`, and the file's
// materials (diffuse colour and texture, emission, transparency hints) to scene.materials.
// Degenerate or non-finite geometry is skipped with a warning in scene.warnings. Throws InputError
// naming the file (and line where the importer reports one) when the file cannot be read, is not
// one of the formats above, or declares more than it holds.
// A file with node animations (glTF TRS channels; scene/mesh_animation.h) hangs its objects on
// animation nodes in scene.animation, created (frames 0 to the clip's end at
// kDefaultFramesPerSecond) when absent; its times are converted at scene.animation's fps.
// Returns the number of objects added.
size_t import_mesh_file(const std::string& path, const MeshImportOptions& options, Scene& scene);

}  // namespace obscura

// Meshes from files through assimp: OBJ+MTL, PLY, glTF 2.0 (.gltf/.glb), FBX and more.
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

// Appends the file's meshes (transformed to world space) as objects of `scene`, and the file's
// materials (diffuse colour and texture, emission, transparency hints) to scene.materials.
// Degenerate or non-finite geometry is skipped with a warning in scene.warnings. Throws InputError
// naming the file (and line where the importer reports one) when the file cannot be read.
// Returns the number of objects added.
size_t import_mesh_file(const std::string& path, const MeshImportOptions& options, Scene& scene);

}  // namespace obscura

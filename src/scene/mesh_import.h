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

// Appends the file's meshes (transformed to world space) as objects of `scene`, and the file's
// materials (diffuse colour and texture, emission, transparency hints) to scene.materials.
// Degenerate or non-finite geometry is skipped with a warning in scene.warnings. Throws InputError
// naming the file (and line where the importer reports one) when the file cannot be read, is not
// one of the formats above, or declares more than it holds.
// Returns the number of objects added.
size_t import_mesh_file(const std::string& path, const MeshImportOptions& options, Scene& scene);

}  // namespace obscura

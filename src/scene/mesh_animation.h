// Node animations of mesh files (glTF 2.0 TRS channels) as read by assimp, for mesh_import.cpp.
// Assimp 5.2 keeps each glTF channel's times and values but not its interpolation, and of a
// CUBICSPLINE channel only the values (the middle of each in-tangent, value, out-tangent triple).
// So the interpolation comes from the glTF JSON itself: LINEAR and STEP are exact; CUBICSPLINE
// keys are interpolated linearly, with a warning.
#pragma once

#include <assimp/scene.h>

#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/transform.h"
#include "core/warnings.h"
#include "scene/animation.h"

namespace obscura {

struct ImportedAnimation {
  // A copy of the file's node hierarchy under one node whose rest is the importer's transform
  // (what a JSON scene's object transform and its track act on). Parent indices are in the scene's
  // Animation::nodes, into which these nodes go from index `first_node` on.
  std::vector<AnimationNode> nodes;
  std::unordered_map<const aiNode*, size_t> node_index;  // the same indices
  double seconds = 0;                                    // the last key's time
};

// The first animation of `ai` (later ones are ignored with a warning); nullopt when it has no node
// channels. Times become frames at `fps`. `gltf` is the file's glTF JSON (null for other formats,
// whose keys are taken as linear). Throws InputError naming `path` for non-finite keys, times
// that do not increase, or a zero rotation.
std::optional<ImportedAnimation> import_node_animation(const aiScene& ai, const nlohmann::json& gltf,
                                                       const std::string& path, const Transform& anchor,
                                                       size_t first_node, double fps, Warnings& warnings);

}  // namespace obscura

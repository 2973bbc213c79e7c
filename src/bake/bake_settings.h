// What a bake computes and where it keeps it: the target (vertices, patches or lightmap texels),
// the ray budget, and the atlas layout. Plain data, readable back from the summary JSON.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bake/lightmap_atlas.h"
#include "core/bounds.h"
#include "obscurance/sparse_grid.h"

namespace obscura {

enum class BakeTarget { Vertex, Patch, Atlas };

// "vertex" | "patch" | "atlas"; throws InputError naming `option` and listing the names otherwise.
BakeTarget parse_bake_target(const std::string& name, const std::string& option);
const char* bake_target_name(BakeTarget target);
// Registry order: vertex, patch, atlas.
std::vector<std::string> bake_target_names();

// Bakes cast 64-1024 rays per element, where the Owen-scrambled Sobol' nets give a lower error
// than Halton at the same rays (bench/RESULTS.md, issue 3); renders' few rays per hit favour
// Halton. A bake uses it unless the command line or the scene's render settings name a sampler.
inline constexpr const char* kDefaultBakeSampler = "sobol";
// The atlas size when neither a resolution nor a texel density is given.
inline constexpr int kDefaultAtlasResolution = 1024;

struct BakeSettings {
  BakeTarget target = BakeTarget::Vertex;
  uint32_t rays = 64;        // obscurance rays per element (patches: the mean, distributed by area)
  float patch_size = 0;      // largest patch edge in world units; 0: default_patch_size() of the scene
  bool ao = false;           // also a single-channel ambient occlusion (step rho, no colour, dmax)
  AtlasOptions atlas;        // atlas target only
  std::vector<std::string> objects;  // names of the objects to bake (all others still occlude); empty: all
  uint32_t invalid_probe_rays = 16;
  // Adaptive sampling (8.3.1, vertex and atlas targets): `rays` is the batch size, and batches
  // stop once W's standard error is below target_error, or before max_rays would be passed.
  std::optional<float> target_error;
  uint32_t max_rays = 1024;  // atlas: rays per texel that decide whether it starts inside geometry
  // Sparse sampling (8.3.1, atlas target only, not with target_error or ao): W estimated on a
  // quadtree over the lightmap's texels, interpolated within a chart (bake/sparse_atlas_bake.h).
  std::optional<SparseSettings> sparse;
};

// 1/32 of the largest extent of the scene's bounds (1 for an empty or flat-to-a-point scene).
float default_patch_size(const Bounds3& bounds);

// Limits beyond which a bake is refused: per element, W's rays and the validity probe's rays
// together must fit the 32-bit ray count of BakeValues.
inline constexpr uint32_t kMaxBakeRays = 1u << 20;           // --rays
inline constexpr uint32_t kMaxBakeAdaptiveRays = 1u << 24;   // --max-rays
inline constexpr uint32_t kMaxProbeRays = 1u << 16;          // --invalid-probe-rays

nlohmann::json to_json(const BakeSettings& s);
// Throws InputError naming the option for out-of-range values. An atlas needs its resolution or
// texel density resolved (resolve_bake_defaults); a patch size of 0 stands for the default.
void validate(const BakeSettings& s);

}  // namespace obscura

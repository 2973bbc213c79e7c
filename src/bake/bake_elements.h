// The elements of a bake: the surface points (vertices, texels) or pieces of surface (patches)
// that each receive one obscurance value, in a fixed order. An element's index is its identity:
// it seeds the sampler and addresses the value store, so any subset can be recomputed later
// (a moving object, a GPU pass) and land in the same place.
#pragma once

#include <cstdint>
#include <vector>

#include "bake/bake_settings.h"
#include "bake/lightmap_atlas.h"
#include "core/vec.h"
#include "core/warnings.h"
#include "scene/scene.h"

namespace obscura {

struct BakeElement {
  uint32_t object = 0;
  uint32_t triangle = 0;   // patches and texels: the triangle it lies on; vertices: one that uses it
  Vec3 position;           // vertex, texel point, or patch centroid
  // Where the rays start: `position` moved a hair into its own triangles (1e-3 of the way to
  // their centroid), so a vertex or edge point where another surface meets this one (a floor's
  // corner against a wall) is not on that surface, where every ray would hit it at distance 0.
  Vec3 origin;
  Vec3 normal;             // shading normal: the hemisphere's axis
  Vec3 geometric_normal;   // rays below this plane are blocked by the surface itself
  float area = 0;          // patches: world area (the ray budget follows it); others: 0
  // Patches: the sub-triangle of `triangle` they cover, as barycentric (b1, b2) corners.
  Vec2 corner[3];
  bool usable = true;      // false: no normal (a vertex no triangle uses): baked as 0, reported
};

struct BakeElements {
  BakeTarget target = BakeTarget::Vertex;
  std::vector<BakeElement> elements;
  // Vertex target: element index of each object's first vertex (elements follow mesh vertices).
  // Patch target: element index of each object's first patch; patches of a triangle are contiguous.
  std::vector<size_t> first_of_object;
  std::vector<uint8_t> baked_object;  // per object: 1 when it is baked (settings.objects), else 0
  // Patch target: per object and triangle, the subdivision n (n * n patches per triangle).
  std::vector<std::vector<uint32_t>> subdivision;
  std::vector<std::vector<size_t>> first_patch;  // per object and triangle: its first patch's index
  // Atlas target: the layout and one texel per element.
  LightmapAtlas atlas;
  std::vector<LightmapTexel> texels;
  size_t unusable = 0;
};

// Shading normals of a mesh at its vertices: its own, or (when it has none) the angle-weighted
// mean of the normals of the triangles around each vertex, so that split vertices keep their
// split and shared ones are smooth. Vertices no triangle uses get a zero normal.
std::vector<Vec3> vertex_normals(const TriangleMesh& mesh);

// Builds the elements of `settings.target` for the objects named in `settings.objects` (all when
// empty; an unknown name is an InputError listing the scene's objects). `patch_size` must already be resolved (> 0) for
// patches. Throws InputError when the element count would exceed what memory allows.
BakeElements make_bake_elements(const Scene& scene, const BakeSettings& settings, Warnings& warnings);

// Patch target: the ray count of patch `index`, from the mean budget `rays` distributed by area
// (at least 1 each), the total staying within one ray per patch of rays * patches.
std::vector<uint32_t> patch_ray_budget(const BakeElements& elements, uint32_t rays);

}  // namespace obscura

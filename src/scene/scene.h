// The editable scene: what the parser and importers build and what later compiles into the
// immutable ray-tracing scene (accel/ray_scene.h).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/warnings.h"
#include "geometry/triangle_mesh.h"
#include "scene/animation.h"
#include "scene/camera.h"
#include "scene/light.h"
#include "scene/material.h"

namespace obscura {

struct SceneObject {
  std::string name;
  TriangleMesh mesh;  // world space
  uint32_t material = 0;
};

struct Scene {
  std::string source;  // file name or builtin:NAME, for messages
  std::vector<Material> materials;
  std::vector<SceneObject> objects;
  std::vector<PointLight> point_lights;
  std::vector<DirectionalLight> directional_lights;
  std::optional<Camera> camera;
  // Absent: a static scene. Meshes, camera and lights above are the rest pose; scene_at_frame
  // (scene/scene_at_frame.h) gives a frame's static copy.
  std::optional<Animation> animation;
  // What every frame of an animation must share (set at load with `animation`): the union of the
  // world bounds of the rest pose and of every integer frame, from the transformed vertices.
  std::optional<Bounds3> animation_bounds;
  // The scene file's "render" and "obscurance" blocks, kept as written: the layers that own those
  // settings parse them strictly (the scene layer cannot know their keys).
  nlohmann::json settings = nlohmann::json::object();
  Warnings warnings;  // problems found while loading, reported once each by the caller

  Bounds3 bounds() const {
    Bounds3 b;
    for (const auto& o : objects) b.extend(o.mesh.bounds());
    return b;
  }
  // The bounds that scene-wide defaults derive from (dmax, the light-shooting disc, the ambient
  // grid, the patch size): the animation's, so that they do not change between frames.
  Bounds3 shared_bounds() const { return animation_bounds ? *animation_bounds : bounds(); }
  size_t triangle_count() const {
    size_t n = 0;
    for (const auto& o : objects) n += o.mesh.triangle_count();
    return n;
  }
  uint32_t add_material(Material m) {
    materials.push_back(std::move(m));
    return static_cast<uint32_t>(materials.size() - 1);
  }
};

}  // namespace obscura

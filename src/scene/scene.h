// The editable scene: what the parser and importers build and what later compiles into the
// immutable ray-tracing scene (accel/ray_scene.h).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/warnings.h"
#include "geometry/triangle_mesh.h"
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
  // The scene file's "render" and "obscurance" blocks, kept as written: the layers that own those
  // settings parse them strictly (the scene layer cannot know their keys).
  nlohmann::json settings = nlohmann::json::object();
  Warnings warnings;  // problems found while loading, reported once each by the caller

  Bounds3 bounds() const {
    Bounds3 b;
    for (const auto& o : objects) b.extend(o.mesh.bounds());
    return b;
  }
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

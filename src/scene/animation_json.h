// The scene format's `animation` block (docs/scene-format.md, "Animation"): the frame range and
// the keyframe tracks, read strictly for scene_json.cpp into Scene::animation.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/transform.h"
#include "scene/scene.h"

namespace obscura {

// What tracks can name, collected by the scene reader as it reads objects and lights.
struct AnimationTargets {
  // A JSON object: the scene objects it made (a mesh file makes several), which move together.
  struct Object {
    std::string name;
    std::string path;         // its key path, for messages
    size_t first, count;      // in Scene::objects
    Transform transform;      // what was applied to them
    const nlohmann::json* transform_json;  // its `transform`, or null
  };
  // A light with a `name`.
  struct Light {
    std::string name;
    std::string path;
    enum Kind { kPoint, kDirectional, kArea } kind;
    size_t index;  // in Scene::point_lights, directional_lights, or objects (area)
  };
  std::vector<Object> objects;
  std::vector<Light> lights;
};

// `fps` and `frames` into a new scene.animation; read before the objects, since mesh files with
// animations convert their times at that rate. Throws InputError naming `file` and the key.
void read_animation_frames(const nlohmann::json& block, const std::string& path, const std::string& file,
                           Scene& scene);

// The `tracks`, into scene.animation (made by read_animation_frames). Throws InputError.
void read_animation_tracks(const nlohmann::json& block, const std::string& path, const std::string& file,
                           const AnimationTargets& targets, Scene& scene);

}  // namespace obscura

// A frame of an animated scene as a static scene: what every consumer of a Scene reads.
#pragma once

#include <optional>

#include "scene/scene.h"

namespace obscura {

// A static copy of `scene` at `frame`: moved meshes transformed on the CPU by
// Animation::object_motion (positions as points, normals as normals), camera, lights and area
// light emissions from their tracks. `animation` and `animation_bounds` are kept, so callers
// still know the frame range and every frame shares the same dmax and light-shooting disc.
// Throws InputError naming the scene when it has no animation or `frame` is outside its range.
Scene scene_at_frame(const Scene& scene, double frame);

// The scene's camera at `frame`: from its tracks, else the scene's own (nullopt: none, the
// caller frames the bounds). Throws as scene_at_frame does.
std::optional<Camera> camera_at_frame(const Scene& scene, double frame);

// scene_at_frame's camera, lights and emissions alone, written over `out` (a copy of `scene`, or
// of one of its frames: same lights and materials), its meshes left as they are: what a light
// animation changes per frame without copying the geometry. Throws as scene_at_frame does.
void pose_camera_and_lights(const Scene& scene, double frame, Scene& out);

// The union of the world bounds of the rest pose and of every integer frame of the animation,
// from the transformed vertices (exact, unlike transformed corners of the rest bounds); the
// rest bounds for a static scene. Costs frames x moving vertices.
Bounds3 animation_world_bounds(const Scene& scene);

}  // namespace obscura

#include "scene/scene_at_frame.h"

#include <cmath>

#include "core/error.h"
#include "scene/auto_camera.h"

namespace obscura {
namespace {

Rgb rgb(Vec3 v) { return {v.x, v.y, v.z}; }

std::string frame_text(double frame) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", frame);
  return buf;
}

const Animation& checked_animation(const Scene& scene, double frame) {
  if (!scene.animation) throw InputError(scene.source, "", "--frame needs an animated scene; this one has no animation");
  const Animation& a = *scene.animation;
  if (!std::isfinite(frame) || !a.contains(frame))
    throw InputError(scene.source, "",
                     "frame " + frame_text(frame) + " is outside the animation's frames " + std::to_string(a.first_frame) +
                         " to " + std::to_string(a.last_frame));
  return a;
}

}  // namespace

Scene scene_at_frame(const Scene& scene, double frame) {
  const Animation& a = checked_animation(scene, frame);
  Scene out = scene;
  for (size_t i = 0; i < out.objects.size(); ++i)
    if (a.moves(i)) out.objects[i].mesh.apply(a.object_motion(i, frame));
  pose_camera_and_lights(scene, frame, out);
  return out;
}

std::optional<Camera> camera_at_frame(const Scene& scene, double frame) {
  const Animation& a = checked_animation(scene, frame);
  if (a.camera.empty()) return scene.camera;
  Camera c = scene.camera ? *scene.camera : frame_bounds(scene.bounds());
  if (!a.camera.position.empty()) c.position = a.camera.position.at(frame);
  if (!a.camera.look_at.empty()) c.look_at = a.camera.look_at.at(frame);
  if (!a.camera.up.empty()) c.up = normalize(a.camera.up.at(frame));
  if (!a.camera.fov.empty()) c.fov_degrees = a.camera.fov.at(frame);
  return c;
}

void pose_camera_and_lights(const Scene& scene, double frame, Scene& out) {
  const Animation& a = checked_animation(scene, frame);
  if (!a.camera.empty()) out.camera = camera_at_frame(scene, frame);
  for (const PointLightTracks& t : a.point_lights) {
    PointLight& l = out.point_lights[t.light];
    if (!t.position.empty()) l.position = t.position.at(frame);
    if (!t.intensity.empty()) l.intensity = rgb(max(t.intensity.at(frame), Vec3(0, 0, 0)));
  }
  for (const DirectionalLightTracks& t : a.directional_lights) {
    DirectionalLight& l = out.directional_lights[t.light];
    if (!t.direction.empty()) l.direction = normalize(t.direction.at(frame));
    if (!t.irradiance.empty()) l.irradiance = rgb(max(t.irradiance.at(frame), Vec3(0, 0, 0)));
  }
  for (const EmissionTrack& t : a.emissions)
    out.materials[out.objects[t.object].material].emission = rgb(max(t.emission.at(frame), Vec3(0, 0, 0)));
}

Bounds3 animation_world_bounds(const Scene& scene) {
  Bounds3 b = scene.bounds();
  if (!scene.animation) return b;
  const Animation& a = *scene.animation;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    if (!a.moves(i)) continue;
    for (int f = a.first_frame; f <= a.last_frame; ++f) {
      const Transform motion = a.object_motion(i, f);
      for (const Vec3& p : scene.objects[i].mesh.positions) b.extend(motion.point(p));
    }
  }
  return b;
}

}  // namespace obscura

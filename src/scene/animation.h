// What a scene does over time (docs/scene-format.md, "Animation"): a frame range at a frame rate
// and keyframe tracks for object transforms, the camera and lights. Times are frames (what
// `--frame N` takes); frame N is at N / fps seconds. Objects hang on transform nodes (a JSON
// object's track, or a glTF file's node hierarchy); the scene keeps every mesh in world space at
// rest, so what moves an object is the node's transform at the frame times the inverse of its
// rest transform (`object_motion`).
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "core/quaternion.h"
#include "core/transform.h"
#include "core/vec.h"
#include "scene/keyframe_track.h"

namespace obscura {

// A node of a transform hierarchy. Without tracks its local transform is `rest`; with any, it is
// scale, rotate, translate, each from its track or, for a channel without one, the rest value.
struct AnimationNode {
  std::optional<size_t> parent;  // index in Animation::nodes, always before this node
  Transform rest;                // local transform when nothing is animated
  Vec3 rest_translate;           // `rest` as channels, for the channels without a track
  Quat rest_rotate;
  Vec3 rest_scale{1, 1, 1};
  KeyframeTrack<Vec3> translate;
  KeyframeTrack<Quat> rotate;
  KeyframeTrack<Vec3> scale;

  bool animated() const { return !translate.empty() || !rotate.empty() || !scale.empty(); }
  Transform local(double frame) const;
};

// Channels without keys keep the scene's own value.
struct CameraTracks {
  KeyframeTrack<Vec3> position, look_at, up;
  KeyframeTrack<float> fov;
  bool empty() const { return position.empty() && look_at.empty() && up.empty() && fov.empty(); }
};
struct PointLightTracks {
  size_t light = 0;  // index in Scene::point_lights
  KeyframeTrack<Vec3> position, intensity;
};
struct DirectionalLightTracks {
  size_t light = 0;  // index in Scene::directional_lights
  KeyframeTrack<Vec3> direction, irradiance;  // direction renormalised after mixing
};
// An area light's emission (area lights are objects; their motion is an object's).
struct EmissionTrack {
  size_t object = 0;  // index in Scene::objects; its material is its own
  KeyframeTrack<Vec3> emission;
};

struct Animation {
  double fps = 24;
  int first_frame = 0, last_frame = 0;  // inclusive, last > first
  std::vector<AnimationNode> nodes;
  // The node each object hangs on, by index in Scene::objects (objects keep their index in file
  // order); shorter than the object list, or nullopt: the object does not move.
  std::vector<std::optional<size_t>> object_node;
  CameraTracks camera;
  std::vector<PointLightTracks> point_lights;
  std::vector<DirectionalLightTracks> directional_lights;
  std::vector<EmissionTrack> emissions;

  // Takes the object's mesh as stored in the Scene (its rest pose, world space) to its place at
  // `frame`; the identity for objects that do not move.
  Transform object_motion(size_t object, double frame) const;
  bool moves(size_t object) const;
  bool contains(double frame) const { return frame >= first_frame && frame <= last_frame; }
  double seconds(double frame) const { return frame / fps; }
  size_t frame_count() const { return static_cast<size_t>(last_frame - first_frame) + 1; }

  // The node's object-to-world transform at `frame`, and at rest.
  Transform node_world(size_t node, double frame) const;
  Transform node_rest_world(size_t node) const;
};

}  // namespace obscura

#include "scene/animation_json.h"

#include <cstdlib>
#include <map>
#include <optional>
#include <sstream>

#include "scene/json_reader.h"

namespace obscura {
namespace {

using namespace json_reading;
using Object = AnimationTargets::Object;
using Light = AnimationTargets::Light;

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

class AnimationReader : private JsonReader {
 public:
  AnimationReader(const std::string& file, const AnimationTargets& targets, Scene& scene)
      : JsonReader(file), objects_(targets.objects), lights_(targets.lights), scene_(scene) {}

  void read_frame_range(const json& j, const std::string& path);
  void read_tracks(const json& j, const std::string& path);

 private:
  void read_track(const json& j, const std::string& path);
  void read_object_track(const json& j, const std::string& path, size_t object_entry,
                         std::initializer_list<const char*> extra);
  void read_camera_track(const json& j, const std::string& path);
  void read_light_track(const json& j, const std::string& path);
  template <class T, class ReadValue, class ReadTangent>
  KeyframeTrack<T> read_keys(const json& j, const std::string& path, ReadValue value, ReadTangent tangent) const;
  KeyframeTrack<Vec3> read_vec3_keys(const json& j, const std::string& path) const;
  KeyframeTrack<Vec3> read_color_keys(const json& j, const std::string& path) const;
  KeyframeTrack<Vec3> read_direction_keys(const json& j, const std::string& path) const;
  KeyframeTrack<Vec3> read_scale_keys(const json& j, const std::string& path) const;
  KeyframeTrack<Quat> read_rotation_keys(const json& j, const std::string& path) const;
  Quat read_quaternion(const json& j, const std::string& path) const;
  Vec3 read_scale_value(const json& j, const std::string& path) const;
  void read_rest_channels(const json* transform, const std::string& path, AnimationNode& node) const;

  std::vector<Object> objects_;  // a copy: an area light's track adds itself for a moment
  const std::vector<Light>& lights_;
  Scene& scene_;
  std::map<std::string, std::string> tracked_;  // what has a track -> the track's key path
};

void AnimationReader::read_frame_range(const json& j, const std::string& path) {
  expect_object(j, path);
  check_known_keys(j, path, {"fps", "frames", "tracks"}, file_);
  Animation a;
  if (const json* fps = find(j, "fps")) a.fps = positive(*fps, child(path, "fps"));
  const std::string frames_path = child(path, "frames");
  const json& frames = require(j, path, "frames");
  if (!frames.is_array() || frames.size() != 2) fail(frames_path, "expected [first, last] (two integers)");
  const int64_t first = integer(frames[0], child(frames_path, 0)), last = integer(frames[1], child(frames_path, 1));
  constexpr int64_t kLimit = 1'000'000;  // frames are ints everywhere; a million is hours of film
  if (std::abs(first) > kLimit || std::abs(last) > kLimit) fail(frames_path, "frames must lie in [-1000000, 1000000]");
  if (!(last > first))
    fail(frames_path, "empty frame range: last (" + std::to_string(last) + ") must exceed first (" +
                          std::to_string(first) + ")");
  a.first_frame = static_cast<int>(first);
  a.last_frame = static_cast<int>(last);
  scene_.animation = std::move(a);
}

template <class T, class ReadValue, class ReadTangent>
KeyframeTrack<T> AnimationReader::read_keys(const json& j, const std::string& path, ReadValue value,
                                        ReadTangent tangent) const {
  expect_object(j, path);
  check_known_keys(j, path, {"times", "values", "interpolation", "in_tangents", "out_tangents"}, file_);
  KeyframeTrack<T> track;
  const std::string times_path = child(path, "times");
  const json& times = require(j, path, "times");
  expect_array(times, times_path);
  if (times.empty()) fail(times_path, "empty track: a track needs at least one key");
  for (size_t i = 0; i < times.size(); ++i) {
    const double t = number(times[i], child(times_path, i));
    if (i > 0 && !(t > track.times.back()))
      fail(child(times_path, i), "times must be strictly increasing (" + number_text(t) + " follows " +
                                     number_text(track.times.back()) + ")");
    track.times.push_back(t);
  }
  if (const json* ip = find(j, "interpolation")) {
    const std::string& name = string(*ip, child(path, "interpolation"));
    if (name == "linear") track.interpolation = Interpolation::kLinear;
    else if (name == "step") track.interpolation = Interpolation::kStep;
    else if (name == "cubicspline") track.interpolation = Interpolation::kCubicSpline;
    else fail(child(path, "interpolation"), unknown_name("interpolation", name, {"linear", "step", "cubicspline"}));
  }
  const auto read_list = [&](const char* key, const auto& read, std::vector<T>& out) {
    const std::string list_path = child(path, key);
    const json& list = require(j, path, key);
    expect_array(list, list_path);
    if (list.size() != track.times.size())
      fail(list_path, std::to_string(list.size()) + " " + key + " for " + std::to_string(track.times.size()) +
                          " times (one per time)");
    for (size_t i = 0; i < list.size(); ++i) out.push_back(read(list[i], child(list_path, i)));
  };
  read_list("values", value, track.values);
  if (track.interpolation == Interpolation::kCubicSpline) {
    read_list("in_tangents", tangent, track.in_tangents);
    read_list("out_tangents", tangent, track.out_tangents);
  } else {
    for (const char* key : {"in_tangents", "out_tangents"})
      if (find(j, key)) fail(child(path, key), "tangents apply to interpolation 'cubicspline' only");
  }
  return track;
}

KeyframeTrack<Vec3> AnimationReader::read_vec3_keys(const json& j, const std::string& path) const {
  const auto v = [this](const json& x, const std::string& p) { return vec3(x, p); };
  return read_keys<Vec3>(j, path, v, v);
}
KeyframeTrack<Vec3> AnimationReader::read_color_keys(const json& j, const std::string& path) const {
  return read_keys<Vec3>(
      j, path,
      [this](const json& x, const std::string& p) {
        const Rgb c = color(x, p);
        return Vec3(c.r, c.g, c.b);
      },
      [this](const json& x, const std::string& p) { return vec3(x, p); });
}
KeyframeTrack<Vec3> AnimationReader::read_direction_keys(const json& j, const std::string& path) const {
  return read_keys<Vec3>(
      j, path, [this](const json& x, const std::string& p) { return direction(x, p); },
      [this](const json& x, const std::string& p) { return vec3(x, p); });
}
Vec3 AnimationReader::read_scale_value(const json& j, const std::string& path) const {
  const Vec3 v = j.is_array() ? vec3(j, path) : Vec3(1, 1, 1) * static_cast<float>(number(j, path));
  if (v.x == 0 || v.y == 0 || v.z == 0) fail(path, "scale must not be zero");
  return v;
}
KeyframeTrack<Vec3> AnimationReader::read_scale_keys(const json& j, const std::string& path) const {
  return read_keys<Vec3>(
      j, path, [this](const json& x, const std::string& p) { return read_scale_value(x, p); },
      [this](const json& x, const std::string& p) { return vec3(x, p); });
}

// [x, y, z, w] (glTF's order; normalised) or {"angle": degrees, "axis": direction}.
Quat AnimationReader::read_quaternion(const json& j, const std::string& path) const {
  if (j.is_object()) {
    check_known_keys(j, path, {"angle", "axis"}, file_);
    const float angle = static_cast<float>(number(require(j, path, "angle"), child(path, "angle")));
    return Quat::from_axis_angle(angle, direction(require(j, path, "axis"), child(path, "axis")));
  }
  const auto v = numbers(j, path, {4});
  const Quat q{static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]), static_cast<float>(v[3])};
  if (!(length(q) > 1e-12f)) fail(path, "zero quaternion (not a rotation)");
  return normalize(q);
}
KeyframeTrack<Quat> AnimationReader::read_rotation_keys(const json& j, const std::string& path) const {
  return read_keys<Quat>(
      j, path, [this](const json& x, const std::string& p) { return read_quaternion(x, p); },
      [this](const json& x, const std::string& p) {
        const auto v = numbers(x, p, {4});
        return Quat{static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]),
                    static_cast<float>(v[3])};
      });
}

// The channels a track replaces come from the object's own `transform`, which must therefore be
// one step of scale, rotate and translate.
void AnimationReader::read_rest_channels(const json* transform, const std::string& path, AnimationNode& node) const {
  if (!transform) return;
  const json* step = transform;
  if (transform->is_array()) {
    if (transform->size() != 1)
      fail(path, "an animated object's transform must be one step of scale, rotate and translate (not a list): "
                 "its track replaces those channels");
    step = &(*transform)[0];
  }
  if (find(*step, "matrix"))
    fail(path, "an animated object's transform cannot be a matrix: its track replaces scale, rotate and translate");
  const std::string step_path = transform->is_array() ? child(path, 0) : path;
  if (const json* sc = find(*step, "scale")) node.rest_scale = read_scale_value(*sc, child(step_path, "scale"));
  if (const json* r = find(*step, "rotate")) {
    const std::string key = child(step_path, "rotate");
    if (r->is_array()) {
      for (size_t i = 0; i < r->size(); ++i) node.rest_rotate = read_quaternion((*r)[i], child(key, i)) * node.rest_rotate;
    } else {
      node.rest_rotate = read_quaternion(*r, key);
    }
  }
  if (const json* t = find(*step, "translate")) node.rest_translate = vec3(*t, child(step_path, "translate"));
}

void AnimationReader::read_tracks(const json& j, const std::string& path) {
  const json* tracks = find(j, "tracks");
  if (!tracks) return;
  const std::string tracks_path = child(path, "tracks");
  expect_array(*tracks, tracks_path);
  if (tracks->empty()) fail(tracks_path, "empty list of tracks (leave 'tracks' out for none)");
  for (size_t i = 0; i < tracks->size(); ++i) read_track((*tracks)[i], child(tracks_path, i));
}

void AnimationReader::read_track(const json& j, const std::string& path) {
  expect_object(j, path);
  std::vector<std::string> targets;
  for (const char* k : {"object", "light", "camera"})
    if (find(j, k)) targets.push_back(k);
  if (targets.size() != 1)
    fail(path, targets.empty() ? "a track needs one of the keys object, light, camera"
                               : "a track has both '" + targets[0] + "' and '" + targets[1] + "' (one target per track)");
  const auto once = [&](const std::string& what) {
    const auto [it, fresh] = tracked_.emplace(what, path);
    if (!fresh) fail(path, "a second track for " + what + " (the first is " + it->second + "): one track per target");
  };
  if (targets[0] == "camera") {
    once("the camera");
    read_camera_track(j, path);
    return;
  }
  if (targets[0] == "light") {
    read_light_track(j, path);
    return;
  }
  const std::string& name = string(j["object"], child(path, "object"));
  std::vector<size_t> matches;
  std::vector<std::string> names;
  for (size_t i = 0; i < objects_.size(); ++i) {
    if (objects_[i].name == name) matches.push_back(i);
    names.push_back(objects_[i].name);
  }
  if (matches.empty()) fail(child(path, "object"), unknown_name("object", name, names));
  if (matches.size() > 1)
    fail(child(path, "object"), "object name '" + name + "' is used by " + objects_[matches[0]].path + " and " +
                                    objects_[matches[1]].path + ": give animated objects distinct names");
  once("object '" + name + "'");
  read_object_track(j, path, matches[0], {"object"});
}

void AnimationReader::read_object_track(const json& j, const std::string& path, size_t entry,
                                    std::initializer_list<const char*> extra) {
  std::vector<std::string> keys(extra.begin(), extra.end());
  for (const char* k : {"translate", "rotate", "scale"}) keys.push_back(k);
  check_known_keys(j, path, keys, file_);
  const Object& o = objects_[entry];
  Animation& a = *scene_.animation;
  if (a.object_node.size() < scene_.objects.size()) a.object_node.resize(scene_.objects.size());
  // Objects from a mesh file with animations of its own already hang on a node holding their
  // JSON transform (mesh_import.cpp); the track animates that node. Others get a node here.
  std::optional<size_t> node = a.object_node[o.first];
  if (node)
    while (a.nodes[*node].parent) node = a.nodes[*node].parent;
  else {
    node = a.nodes.size();
    a.nodes.push_back({});
    a.nodes.back().rest = o.transform;
    for (size_t i = o.first; i < o.first + o.count; ++i) a.object_node[i] = node;
  }
  AnimationNode& n = a.nodes[*node];
  read_rest_channels(o.transform_json, child(o.path, "transform"), n);
  bool any = false;
  if (const json* t = find(j, "translate")) n.translate = read_vec3_keys(*t, child(path, "translate")), any = true;
  if (const json* r = find(j, "rotate")) n.rotate = read_rotation_keys(*r, child(path, "rotate")), any = true;
  if (const json* s = find(j, "scale")) n.scale = read_scale_keys(*s, child(path, "scale")), any = true;
  if (!any && keys.size() == 4) fail(path, "empty track: give at least one of translate, rotate, scale");
}

void AnimationReader::read_camera_track(const json& j, const std::string& path) {
  check_known_keys(j, path, {"camera"}, file_);
  const std::string cpath = child(path, "camera");
  const json& c = j["camera"];
  expect_object(c, cpath);
  check_known_keys(c, cpath, {"position", "look_at", "up", "fov"}, file_);
  if (c.empty()) fail(cpath, "empty track: give at least one of position, look_at, up, fov");
  CameraTracks& t = scene_.animation->camera;
  if (const json* k = find(c, "position")) t.position = read_vec3_keys(*k, child(cpath, "position"));
  if (const json* k = find(c, "look_at")) t.look_at = read_vec3_keys(*k, child(cpath, "look_at"));
  if (const json* k = find(c, "up")) t.up = read_direction_keys(*k, child(cpath, "up"));
  if (const json* k = find(c, "fov")) {
    t.fov = read_keys<float>(
        *k, child(cpath, "fov"),
        [this](const json& x, const std::string& p) { return number_in(x, p, 0, 180, true, true); },
        [this](const json& x, const std::string& p) { return static_cast<float>(number(x, p)); });
  }
}

void AnimationReader::read_light_track(const json& j, const std::string& path) {
  const std::string& name = string(j["light"], child(path, "light"));
  const Light* light = nullptr;
  std::vector<std::string> names;
  for (const Light& l : lights_) {
    if (l.name == name) light = &l;
    names.push_back(l.name);
  }
  if (!light) fail(child(path, "light"), unknown_name("light", name, names) + " (lights need a 'name' to be animated)");
  const auto [it, fresh] = tracked_.emplace("light '" + name + "'", path);
  if (!fresh) fail(path, "a second track for light '" + name + "' (the first is " + it->second + "): one track per target");
  Animation& a = *scene_.animation;
  if (light->kind == Light::kPoint) {
    check_known_keys(j, path, {"light", "position", "intensity"}, file_);
    PointLightTracks t;
    t.light = light->index;
    if (const json* k = find(j, "position")) t.position = read_vec3_keys(*k, child(path, "position"));
    if (const json* k = find(j, "intensity")) t.intensity = read_color_keys(*k, child(path, "intensity"));
    if (t.position.empty() && t.intensity.empty()) fail(path, "empty track: give position or intensity");
    a.point_lights.push_back(std::move(t));
  } else if (light->kind == Light::kDirectional) {
    check_known_keys(j, path, {"light", "direction", "irradiance"}, file_);
    DirectionalLightTracks t;
    t.light = light->index;
    if (const json* k = find(j, "direction")) t.direction = read_direction_keys(*k, child(path, "direction"));
    if (const json* k = find(j, "irradiance")) t.irradiance = read_color_keys(*k, child(path, "irradiance"));
    if (t.direction.empty() && t.irradiance.empty()) fail(path, "empty track: give direction or irradiance");
    a.directional_lights.push_back(std::move(t));
  } else {
    // An area light is an emissive quad object: its transform channels as an object's.
    objects_.push_back({name, light->path, light->index, 1, Transform(), nullptr});
    check_known_keys(j, path, {"light", "emission", "translate", "rotate", "scale"}, file_);
    if (const json* k = find(j, "emission")) a.emissions.push_back({light->index, read_color_keys(*k, child(path, "emission"))});
    const bool moves = find(j, "translate") || find(j, "rotate") || find(j, "scale");
    if (!moves && !find(j, "emission")) fail(path, "empty track: give emission, translate, rotate or scale");
    if (moves) read_object_track(j, path, objects_.size() - 1, {"light", "emission"});
    objects_.pop_back();
  }
}

}  // namespace

void read_animation_frames(const json& block, const std::string& path, const std::string& file, Scene& scene) {
  AnimationReader(file, {}, scene).read_frame_range(block, path);
}

void read_animation_tracks(const json& block, const std::string& path, const std::string& file,
                           const AnimationTargets& targets, Scene& scene) {
  AnimationReader(file, targets, scene).read_tracks(block, path);
}

}  // namespace obscura

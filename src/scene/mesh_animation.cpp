#include "scene/mesh_animation.h"

#include <cmath>
#include <map>

#include "core/error.h"

namespace obscura {
namespace {

Transform to_transform(const aiMatrix4x4& m) {
  return Transform::from_rows({{{m.a1, m.a2, m.a3, m.a4}, {m.b1, m.b2, m.b3, m.b4}, {m.c1, m.c2, m.c3, m.c4}}});
}

// glTF interpolation by node name and channel path ("translation", "rotation", "scale") of the
// first animation; absent entries are LINEAR, glTF's default.
std::map<std::pair<std::string, std::string>, std::string> gltf_interpolations(const nlohmann::json& gltf) {
  std::map<std::pair<std::string, std::string>, std::string> out;
  if (!gltf.is_object() || !gltf.contains("animations") || !gltf["animations"].is_array() || gltf["animations"].empty())
    return out;
  const nlohmann::json& nodes = gltf.contains("nodes") ? gltf["nodes"] : nlohmann::json::array();
  const nlohmann::json& a = gltf["animations"][0];
  if (!a.is_object() || !a.contains("channels") || !a.contains("samplers")) return out;
  const nlohmann::json &channels = a["channels"], &samplers = a["samplers"];
  if (!channels.is_array() || !samplers.is_array() || !nodes.is_array()) return out;
  for (const nlohmann::json& c : channels) {
    if (!c.is_object() || !c.contains("sampler") || !c["sampler"].is_number_unsigned() || !c.contains("target")) continue;
    const nlohmann::json& target = c["target"];
    if (!target.is_object() || !target.contains("node") || !target["node"].is_number_unsigned() ||
        !target.contains("path") || !target["path"].is_string())
      continue;
    const size_t node = target["node"].get<size_t>(), sampler = c["sampler"].get<size_t>();
    if (node >= nodes.size() || sampler >= samplers.size() || !nodes[node].is_object()) continue;
    const nlohmann::json& n = nodes[node];
    if (!n.contains("name") || !n["name"].is_string()) continue;  // assimp names it by id: unknown here
    const nlohmann::json& s = samplers[sampler];
    const std::string mode = s.is_object() && s.contains("interpolation") && s["interpolation"].is_string()
                                 ? s["interpolation"].get<std::string>()
                                 : "LINEAR";
    out[{n["name"].get<std::string>(), target["path"].get<std::string>()}] = mode;
  }
  return out;
}

class ChannelReader {
 public:
  ChannelReader(const std::string& path, const std::string& node, double ticks_per_frame,
                const std::map<std::pair<std::string, std::string>, std::string>& modes, Warnings& warnings)
      : path_(path), node_(node), ticks_per_frame_(ticks_per_frame), modes_(modes), warnings_(warnings) {}

  template <class T, class Key, class Convert>
  KeyframeTrack<T> read(const Key* keys, unsigned count, const char* channel, Convert convert) const {
    KeyframeTrack<T> track;
    const auto it = modes_.find({node_, channel});
    const std::string mode = it == modes_.end() ? "LINEAR" : it->second;
    if (mode == "STEP") track.interpolation = Interpolation::kStep;
    if (mode == "CUBICSPLINE")
      warnings_.add("glTF CUBICSPLINE channels interpolated linearly (assimp keeps their keys, not their tangents)",
                    path_ + " node '" + node_ + "' " + channel);
    for (unsigned i = 0; i < count; ++i) {
      const double frame = keys[i].mTime / ticks_per_frame_;
      if (!std::isfinite(frame)) fail(channel, i, "time is not finite");
      if (i > 0 && !(frame > track.times.back())) fail(channel, i, "times must be strictly increasing");
      track.times.push_back(frame);
      track.values.push_back(convert(keys[i].mValue, channel, i));
    }
    return track;
  }

  [[noreturn]] void fail(const char* channel, unsigned key, const std::string& message) const {
    throw InputError(path_, "", "animation of node '" + node_ + "', " + channel + " key " + std::to_string(key) + ": " + message);
  }

 private:
  const std::string& path_;
  std::string node_;
  double ticks_per_frame_;
  const std::map<std::pair<std::string, std::string>, std::string>& modes_;
  Warnings& warnings_;
};

}  // namespace

std::optional<ImportedAnimation> import_node_animation(const aiScene& ai, const nlohmann::json& gltf,
                                                       const std::string& path, const Transform& anchor,
                                                       size_t first_node, double fps, Warnings& warnings) {
  if (ai.mNumAnimations == 0 || !ai.mRootNode) return std::nullopt;
  const aiAnimation& clip = *ai.mAnimations[0];
  if (clip.mNumChannels == 0) return std::nullopt;
  if (ai.mNumAnimations > 1) warnings.add("mesh file animations after the first ignored", path, ai.mNumAnimations - 1);
  std::map<std::string, const aiNodeAnim*> channels;
  for (unsigned c = 0; c < clip.mNumChannels; ++c)
    if (clip.mChannels[c]) channels.emplace(clip.mChannels[c]->mNodeName.C_Str(), clip.mChannels[c]);
  // glTF's times are seconds, which assimp stores as milliseconds (1000 ticks per second).
  const double ticks_per_second = clip.mTicksPerSecond > 0 ? clip.mTicksPerSecond : 1000.0;
  const double ticks_per_frame = ticks_per_second / fps;
  const auto modes = gltf_interpolations(gltf);

  ImportedAnimation out;
  AnimationNode root;
  root.rest = anchor;
  out.nodes.push_back(root);
  std::vector<std::pair<const aiNode*, size_t>> stack{{ai.mRootNode, first_node}};
  while (!stack.empty()) {
    const auto [node, parent] = stack.back();
    stack.pop_back();
    AnimationNode n;
    n.parent = parent;
    n.rest = to_transform(node->mTransformation);
    if (const auto it = channels.find(node->mName.C_Str()); it != channels.end()) {
      const aiNodeAnim& ch = *it->second;
      aiVector3D s, t;
      aiQuaternion r;
      node->mTransformation.Decompose(s, r, t);
      n.rest_translate = {t.x, t.y, t.z};
      n.rest_rotate = normalize(Quat(r.x, r.y, r.z, r.w));
      n.rest_scale = {s.x, s.y, s.z};
      const ChannelReader reader(path, node->mName.C_Str(), ticks_per_frame, modes, warnings);
      const auto vec = [&](const aiVector3D& v, const char* channel, unsigned i) {
        const Vec3 out_v(v.x, v.y, v.z);
        if (!is_finite(out_v)) reader.fail(channel, i, "value is not finite");
        return out_v;
      };
      const auto quat = [&](const aiQuaternion& q, const char* channel, unsigned i) {
        const Quat out_q(q.x, q.y, q.z, q.w);
        if (!std::isfinite(dot(out_q, out_q))) reader.fail(channel, i, "value is not finite");
        if (!(length(out_q) > 1e-12f)) reader.fail(channel, i, "zero quaternion (not a rotation)");
        return normalize(out_q);
      };
      n.translate = reader.read<Vec3>(ch.mPositionKeys, ch.mNumPositionKeys, "translation", vec);
      n.rotate = reader.read<Quat>(ch.mRotationKeys, ch.mNumRotationKeys, "rotation", quat);
      n.scale = reader.read<Vec3>(ch.mScalingKeys, ch.mNumScalingKeys, "scale", vec);
      for (const auto* track : {&n.translate.times, &n.rotate.times, &n.scale.times})
        if (!track->empty()) out.seconds = std::max(out.seconds, track->back() / fps);
    }
    const size_t index = first_node + out.nodes.size();
    out.node_index[node] = index;
    out.nodes.push_back(std::move(n));
    for (unsigned c = node->mNumChildren; c-- > 0;) stack.emplace_back(node->mChildren[c], index);
  }
  return out;
}

}  // namespace obscura

#include "scene/animation.h"

namespace obscura {

Transform AnimationNode::local(double frame) const {
  if (!animated()) return rest;
  return trs_transform(translate.empty() ? rest_translate : translate.at(frame),
                       rotate.empty() ? rest_rotate : rotate.at(frame), scale.empty() ? rest_scale : scale.at(frame));
}

Transform Animation::node_world(size_t node, double frame) const {
  Transform world = nodes[node].local(frame);
  for (std::optional<size_t> p = nodes[node].parent; p; p = nodes[*p].parent) world = nodes[*p].local(frame) * world;
  return world;
}

Transform Animation::node_rest_world(size_t node) const {
  Transform world = nodes[node].rest;
  for (std::optional<size_t> p = nodes[node].parent; p; p = nodes[*p].parent) world = nodes[*p].rest * world;
  return world;
}

bool Animation::moves(size_t object) const {
  if (object >= object_node.size() || !object_node[object]) return false;
  for (std::optional<size_t> n = object_node[object]; n; n = nodes[*n].parent)
    if (nodes[*n].animated()) return true;
  return false;
}

Transform Animation::object_motion(size_t object, double frame) const {
  if (!moves(object)) return Transform();
  const size_t node = *object_node[object];
  return node_world(node, frame) * node_rest_world(node).inverse();
}

}  // namespace obscura

#include "scene/demo_scenes.h"

#include <cmath>
#include <memory>

#include "geometry/primitives.h"
#include "scene/builtin_scenes.h"

namespace obscura {
namespace {

constexpr float kPi = 3.14159265358979f;

Material diffuse(const std::string& name, Rgb color) {
  Material m;
  m.name = name;
  m.color = color;
  return m;
}

void add(Scene& s, const std::string& name, TriangleMesh mesh, uint32_t material) {
  s.objects.push_back({name, std::move(mesh), material});
}

// An axis-aligned room seen from inside: every face turned inwards.
TriangleMesh room_face(Vec3 corner, Vec3 u, Vec3 v) { return make_quad(corner, u, v); }

// The vase's profile (radius, height) in metres: a solid foot, a round belly, a narrow neck and a
// flared lip; up the outside, over the lip and down the inside to a bottom 2 cm up.
std::vector<Vec2> vase_profile() {
  std::vector<Vec2> outside;
  outside.push_back({0.0f, 0.0f});
  const int n = 40;
  for (int i = 0; i <= n; ++i) {
    const float y = 0.005f + 0.295f * i / n;
    const float belly = 0.075f * std::exp(-std::pow((y - 0.1f) / 0.075f, 2.0f));
    const float lip = 0.02f * std::exp(-std::pow((y - 0.3f) / 0.03f, 2.0f));
    outside.push_back({0.032f + belly + lip, y});
  }
  std::vector<Vec2> p = outside;
  const float wall = 0.006f;
  for (int i = n; i >= 0; --i) {
    const Vec2 o = outside[i + 1];
    if (o.y < 0.02f) break;
    p.push_back({o.x - wall, o.y});
  }
  p.push_back({0.0f, 0.02f});
  return p;
}

Material vase_material(const std::string& variant) {
  Material m = diffuse("vase", {0.85f, 0.84f, 0.8f});
  if (variant == "mirror") {
    m.diffuse = 0;
    m.specular = 1;
    m.specular_color = {0.95f, 0.95f, 0.95f};
  } else if (variant == "glass") {
    m.diffuse = 0;
    m.transparent = 1;
    m.ior = 1.5f;
  } else if (variant == "wax") {
    m.color = {0.9f, 0.75f, 0.5f};
    m.diffuse = 0.15f;
    m.translucent = 0.85f;
    m.absorption = {1.0f, 0.8f, 0.5f};
    m.inner_dmax = 0.08f;
  } else if (variant == "mixed") {
    m.color = {0.3f, 0.45f, 0.8f};
    m.diffuse = 0.3f;
    m.specular = 0.2f;
    m.transparent = 0.3f;
    m.translucent = 0.2f;
    m.inner_dmax = 0.08f;
    m.absorption = {0.6f, 0.7f, 1.0f};
  }
  m.name = "vase-" + (variant.empty() ? std::string("diffuse") : variant);
  return m;
}

Scene kitchen(const std::string& variant) {
  Scene s;
  const float x0 = -2, x1 = 2, y1 = 2.6f, z0 = -1.5f, z1 = 2.0f;
  const uint32_t wall = s.add_material(diffuse("wall", {0.78f, 0.74f, 0.64f}));
  const uint32_t tiles = s.add_material(diffuse("tiles", {0.45f, 0.6f, 0.55f}));
  const uint32_t floor = s.add_material(diffuse("floor", {0.45f, 0.3f, 0.18f}));
  const uint32_t ceiling = s.add_material(diffuse("ceiling", Rgb(0.8f)));
  const uint32_t wood = s.add_material(diffuse("table", {0.55f, 0.36f, 0.2f}));
  const uint32_t cabinet = s.add_material(diffuse("cabinet", {0.75f, 0.72f, 0.68f}));
  const uint32_t worktop = s.add_material(diffuse("worktop", {0.2f, 0.2f, 0.22f}));
  const uint32_t orange = s.add_material(diffuse("orange", {0.8f, 0.3f, 0.03f}));
  const uint32_t vase = s.add_material(vase_material(variant));
  Material lamp = diffuse("lamp", Rgb(0.8f));
  lamp.emission = Rgb(9.0f, 8.5f, 7.5f);
  const uint32_t light = s.add_material(lamp);

  add(s, "floor", room_face({x0, 0, z0}, {0, 0, z1 - z0}, {x1 - x0, 0, 0}), floor);
  add(s, "ceiling", room_face({x0, y1, z0}, {x1 - x0, 0, 0}, {0, 0, z1 - z0}), ceiling);
  add(s, "back_wall", room_face({x0, 0, z1}, {x1 - x0, 0, 0}, {0, y1, 0}), tiles);
  add(s, "front_wall", room_face({x0, 0, z0}, {0, y1, 0}, {x1 - x0, 0, 0}), wall);
  add(s, "left_wall", room_face({x0, 0, z0}, {0, 0, z1 - z0}, {0, y1, 0}), wall);
  add(s, "right_wall", room_face({x1, 0, z0}, {0, y1, 0}, {0, 0, z1 - z0}), wall);
  add(s, "counter", make_box({-1.8f, 0, 1.4f}, {1.8f, 0.86f, z1}), cabinet);
  add(s, "worktop", make_box({-1.82f, 0.86f, 1.37f}, {1.82f, 0.9f, z1}), worktop);
  add(s, "wall_cabinets", make_box({-1.8f, 1.5f, 1.65f}, {0.4f, 2.2f, z1}), cabinet);

  TriangleMesh table = make_box({-0.6f, 0.72f, 0.2f}, {0.6f, 0.76f, 1.0f});
  for (float lx : {-0.55f, 0.5f})
    for (float lz : {0.25f, 0.9f}) table.append(make_box({lx, 0, lz}, {lx + 0.05f, 0.72f, lz + 0.05f}));
  add(s, "table", std::move(table), wood);
  add(s, "vase", make_lathe({-0.1f, 0.7605f, 0.6f}, vase_profile(), 96), vase);
  add(s, "orange", make_sphere({0.14f, 0.81f, 0.5f}, 0.05f, 48, 24), orange);
  // The lamp just under the ceiling, facing down.
  add(s, "lamp", make_quad({-0.4f, y1 - 0.001f, 0.2f}, {0.8f, 0, 0}, {0, 0, 0.8f}), light);

  s.camera = Camera{{0.55f, 1.2f, -0.35f}, {-0.07f, 0.88f, 0.6f}, {0, 1, 0}, 42.0f};
  return s;
}

// A leaf card's colour and coverage, 64 x 128 texels: an almond-shaped leaf along v with a pale
// midrib and side veins; coverage is 1 inside the outline and 0 outside.
std::shared_ptr<const Texture> leaf_texture() {
  const int w = 64, h = 128;
  std::vector<Rgb> texels(size_t(w) * h);
  std::vector<float> alpha(size_t(w) * h);
  for (int row = 0; row < h; ++row) {
    const float v = 1.0f - (row + 0.5f) / h;  // row 0 is the top of the image: v = 1
    const float half = 0.46f * std::pow(std::sin(kPi * v), 0.7f);
    for (int col = 0; col < w; ++col) {
      const float u = (col + 0.5f) / w;
      const float x = std::fabs(u - 0.5f);
      const bool inside = x < half;
      const bool midrib = x < 0.025f;
      const bool vein = std::fabs(std::fmod(v * 9.0f + x * 6.0f, 1.0f) - 0.5f) < 0.06f && x < half * 0.85f;
      Rgb c(0.10f, 0.32f, 0.05f);
      if (vein) c = {0.16f, 0.40f, 0.08f};
      if (midrib) c = {0.35f, 0.5f, 0.15f};
      texels[size_t(row) * w + col] = c;
      alpha[size_t(row) * w + col] = inside ? 1.0f : 0.0f;
    }
  }
  return std::make_shared<const Texture>(w, h, std::move(texels), std::move(alpha));
}

Scene plant() {
  Scene s;
  const uint32_t floor = s.add_material(diffuse("floor", {0.6f, 0.55f, 0.5f}));
  const uint32_t wall = s.add_material(diffuse("wall", {0.8f, 0.78f, 0.72f}));
  const uint32_t pot = s.add_material(diffuse("pot", {0.6f, 0.28f, 0.14f}));
  const uint32_t soil = s.add_material(diffuse("soil", {0.12f, 0.08f, 0.05f}));
  const uint32_t stem = s.add_material(diffuse("stem", {0.25f, 0.35f, 0.1f}));
  Material leaf = diffuse("leaf", Rgb(1.0f));
  leaf.color_texture = leaf_texture();
  leaf.alpha_texture = leaf.color_texture;
  leaf.alpha_cutoff = 0.5f;
  leaf.diffuse = 0.7f;
  leaf.translucent = 0.3f;
  leaf.transmission_color = {0.8f, 1.0f, 0.5f};
  const uint32_t leaves = s.add_material(leaf);
  Material lamp = diffuse("lamp", Rgb(0.8f));
  lamp.emission = Rgb(6.0f);
  const uint32_t light = s.add_material(lamp);

  add(s, "floor", make_quad({-3, 0, -3}, {0, 0, 6}, {6, 0, 0}), floor);
  add(s, "wall", make_quad({-3, 0, 1}, {6, 0, 0}, {0, 3, 0}), wall);
  const std::vector<Vec2> pot_profile = {{0, 0}, {0.12f, 0}, {0.16f, 0.3f}, {0.17f, 0.32f}, {0.15f, 0.32f},
                                         {0.15f, 0.29f}, {0, 0.29f}};
  add(s, "pot", make_lathe({0, 0, 0}, pot_profile, 64), pot);
  add(s, "soil", make_quad({-0.1f, 0.28f, -0.1f}, {0, 0, 0.2f}, {0.2f, 0, 0}), soil);
  add(s, "stem", make_box({-0.012f, 0.28f, -0.012f}, {0.012f, 1.05f, 0.012f}), stem);

  // Leaves on a golden-angle spiral up the stem, each a card from the stem outwards and drooping.
  TriangleMesh cards;
  const int count = 40;
  for (int i = 0; i < count; ++i) {
    const float t = (i + 0.5f) / count;
    const float angle = i * 2.39996f;
    const float y = 0.4f + 0.62f * t;
    const float length = 0.34f - 0.16f * t, width = length * 0.45f;
    const Vec3 out(std::cos(angle), 0, std::sin(angle));
    const Vec3 side(-out.z, 0, out.x);
    const float droop = 0.25f + 0.5f * (1 - t);  // lower leaves hang further
    const Vec3 along = normalize(out * std::cos(droop) + Vec3(0, -std::sin(droop) * 0.6f + 0.3f, 0)) * length;
    const Vec3 base = Vec3(0, y, 0) + out * 0.01f - side * (width / 2);
    // uv: u across the leaf (edge_u = side), v along it (edge_v = along).
    cards.append(make_quad(base, side * width, along));
  }
  add(s, "leaves", std::move(cards), leaves);
  add(s, "lamp", make_quad({-1.2f, 2.2f, -1.0f}, {0, 0, 0.6f}, {0.6f, 0, 0}), light);
  s.directional_lights.push_back({normalize(Vec3(0.4f, -1.0f, 0.5f)), Rgb(1.5f, 1.45f, 1.3f)});
  s.camera = Camera{{0.3f, 1.0f, -2.0f}, {0, 0.62f, 0}, {0, 1, 0}, 38.0f};
  return s;
}

// The Cornell box with the lamp 0.1 m from the red wall (x ~ 0.55), facing it, beside the tall block.
Scene cornell_aimed() {
  Scene s = *make_builtin_scene("cornell-box");
  for (SceneObject& o : s.objects) {
    if (o.name != "light") continue;
    // cross(edge_u, edge_v) = +x: towards the red wall.
    o.mesh = make_quad({0.45f, 0.2f, 0.1f}, {0, 0.13f, 0}, {0, 0, 0.105f});
  }
  return s;
}

// A beach ball's texture: eight segments around its axis, alternately blue and white (linear values), so that its
// rolling shows.
std::shared_ptr<const Texture> ball_texture() {
  std::vector<Rgb> texels;
  for (int row = 0; row < 2; ++row)
    for (int col = 0; col < 8; ++col) texels.push_back(col % 2 ? Rgb(0.9f) : Rgb(0.1f, 0.3f, 0.9f));
  return std::make_shared<const Texture>(8, 2, std::move(texels));
}

// The Cornell box with a ball (radius 3 cm) rolling without slipping across the floor, in front
// of the blocks from near the red wall to near the green one, in 3 s at 24 fps: frames 0 to 72.
// Its path at z = 3 cm passes the short block's front corner 5 mm away. Rolling along -x on a
// floor facing +y turns it about +z by distance / radius; keys every 6 frames keep each slerp
// under 180 degrees (70 here), so the turn is uniform.
Scene cornell_moving() {
  Scene s = *make_builtin_scene("cornell-box");
  const float radius = 0.03f, start_x = 0.50f, end_x = 0.06f;
  const Vec3 start(start_x, radius, 0.03f);
  Material ball = diffuse("ball", Rgb(1.0f));
  ball.color_texture = ball_texture();
  const uint32_t material = s.add_material(ball);
  add(s, "ball", make_sphere(start, radius, 32, 16), material);

  Animation a;
  a.fps = 24;
  a.first_frame = 0;
  a.last_frame = 72;
  AnimationNode node;
  node.rest = Transform::translate(start);  // the sphere was made at `start`, its centre
  node.rest_translate = start;
  node.translate.times = {0, 72};
  node.translate.values = {start, {end_x, radius, start.z}};
  const double turn_degrees = (start_x - end_x) / radius * 180 / kPi;
  for (int f = 0; f <= 72; f += 6) {
    node.rotate.times.push_back(f);
    node.rotate.values.push_back(Quat::from_axis_angle(static_cast<float>(turn_degrees * f / 72), {0, 0, 1}));
  }
  a.nodes.push_back(std::move(node));
  a.object_node.resize(s.objects.size());
  a.object_node.back() = 0;
  s.animation = std::move(a);
  return s;
}

// A light animation (camera and objects still, dissertation 7.3) in the mixed kitchen: a small
// point lamp circles the vase above the table once in 2 s at 24 fps (frames 0 to 48), while the
// ceiling lamp dims to a third. Mirrors, glass and wax show that specular paths and inner
// obscurances are relit too.
Scene kitchen_lamp() {
  Scene s = kitchen("mixed");
  s.point_lights.push_back({{0.35f, 1.15f, 0.6f}, Rgb(0.6f, 0.5f, 0.35f), "candle"});
  Animation a;
  a.fps = 24;
  a.first_frame = 0;
  a.last_frame = 48;
  PointLightTracks candle;
  candle.light = 0;
  for (int f = 0; f <= 48; f += 4) {
    const double angle = 2 * kPi * f / 48;
    candle.position.times.push_back(f);
    candle.position.values.push_back({static_cast<float>(-0.1 + 0.45 * std::cos(angle)), 1.15f,
                                      static_cast<float>(0.6 + 0.3 * std::sin(angle))});
  }
  a.point_lights.push_back(std::move(candle));
  EmissionTrack dim;
  for (size_t o = 0; o < s.objects.size(); ++o)
    if (s.objects[o].name == "lamp") dim.object = o;
  const Rgb full = s.materials[s.objects[dim.object].material].emission;
  dim.emission.times = {0, 48};
  dim.emission.values = {{full.r, full.g, full.b}, {full.r / 3, full.g / 3, full.b / 3}};
  a.emissions.push_back(std::move(dim));
  a.object_node.resize(s.objects.size());
  s.animation = std::move(a);
  return s;
}

}  // namespace

std::vector<std::string> demo_scene_names() {
  return {"kitchen-vase", "kitchen-vase-mirror", "kitchen-vase-glass", "kitchen-vase-wax", "kitchen-vase-mixed",
          "plant",        "cornell-aimed",       "cornell-moving", "kitchen-vase-lamp"};
}

std::optional<Scene> make_demo_scene(const std::string& name) {
  std::optional<Scene> scene;
  if (name == "kitchen-vase") scene = kitchen("");
  else if (name == "kitchen-vase-lamp") scene = kitchen_lamp();
  else if (name.rfind("kitchen-vase-", 0) == 0) {
    const std::string variant = name.substr(13);
    if (variant == "mirror" || variant == "glass" || variant == "wax" || variant == "mixed") scene = kitchen(variant);
  } else if (name == "plant") scene = plant();
  else if (name == "cornell-aimed") scene = cornell_aimed();
  else if (name == "cornell-moving") scene = cornell_moving();
  if (scene) scene->source = "builtin:" + name;
  return scene;
}

}  // namespace obscura

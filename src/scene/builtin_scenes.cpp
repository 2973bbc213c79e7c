#include "scene/builtin_scenes.h"

#include "geometry/primitives.h"
#include "scene/demo_scenes.h"

namespace obscura {
namespace {

// Published millimetres to metres, rounded once to the nearest float.
Vec3 mm(double x, double y, double z) {
  return {static_cast<float>(x / 1000), static_cast<float>(y / 1000), static_cast<float>(z / 1000)};
}

// Appends the planar (or nearly planar) quadrilateral a b c d, counter-clockwise seen from the
// front, as two flat-shaded triangles.
void add_quad(TriangleMesh& mesh, Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
  const uint32_t base = static_cast<uint32_t>(mesh.positions.size());
  mesh.positions.insert(mesh.positions.end(), {a, b, c, d});
  mesh.indices.insert(mesh.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
}

Material diffuse_material(const std::string& name, Rgb color) {
  Material m;
  m.name = name;
  m.color = color;
  return m;
}

void add_object(Scene& scene, const std::string& name, TriangleMesh mesh, uint32_t material) {
  scene.objects.push_back({name, std::move(mesh), material});
}

// Vertex data from the Cornell Program of Computer Graphics' published measurements (mm), in the
// order of the published data, which winds every wall towards the inside of the box and every
// block face outwards. The floor footprints of the blocks in some distributions are left out
// (they lie in the floor plane and can never be seen).
Scene cornell_box() {
  Scene scene;
  const uint32_t white = scene.add_material(diffuse_material("white", {0.725f, 0.71f, 0.68f}));
  const uint32_t red = scene.add_material(diffuse_material("red", {0.63f, 0.065f, 0.05f}));
  const uint32_t green = scene.add_material(diffuse_material("green", {0.14f, 0.45f, 0.091f}));
  Material light_material = diffuse_material("light", Rgb(0.78f));
  light_material.emission = {17, 12, 4};
  const uint32_t light = scene.add_material(light_material);

  TriangleMesh floor, ceiling, back, left, right, short_block, tall_block, lamp;
  add_quad(floor, mm(552.8, 0, 0), mm(0, 0, 0), mm(0, 0, 559.2), mm(549.6, 0, 559.2));
  add_quad(ceiling, mm(556, 548.8, 0), mm(556, 548.8, 559.2), mm(0, 548.8, 559.2), mm(0, 548.8, 0));
  add_quad(back, mm(549.6, 0, 559.2), mm(0, 0, 559.2), mm(0, 548.8, 559.2), mm(556, 548.8, 559.2));
  add_quad(right, mm(0, 0, 559.2), mm(0, 0, 0), mm(0, 548.8, 0), mm(0, 548.8, 559.2));
  add_quad(left, mm(552.8, 0, 0), mm(549.6, 0, 559.2), mm(556, 548.8, 559.2), mm(556, 548.8, 0));

  add_quad(short_block, mm(130, 165, 65), mm(82, 165, 225), mm(240, 165, 272), mm(290, 165, 114));
  add_quad(short_block, mm(290, 0, 114), mm(290, 165, 114), mm(240, 165, 272), mm(240, 0, 272));
  add_quad(short_block, mm(130, 0, 65), mm(130, 165, 65), mm(290, 165, 114), mm(290, 0, 114));
  add_quad(short_block, mm(82, 0, 225), mm(82, 165, 225), mm(130, 165, 65), mm(130, 0, 65));
  add_quad(short_block, mm(240, 0, 272), mm(240, 165, 272), mm(82, 165, 225), mm(82, 0, 225));

  add_quad(tall_block, mm(423, 330, 247), mm(265, 330, 296), mm(314, 330, 456), mm(472, 330, 406));
  add_quad(tall_block, mm(423, 0, 247), mm(423, 330, 247), mm(472, 330, 406), mm(472, 0, 406));
  add_quad(tall_block, mm(472, 0, 406), mm(472, 330, 406), mm(314, 330, 456), mm(314, 0, 456));
  add_quad(tall_block, mm(314, 0, 456), mm(314, 330, 456), mm(265, 330, 296), mm(265, 0, 296));
  add_quad(tall_block, mm(265, 0, 296), mm(265, 330, 296), mm(423, 330, 247), mm(423, 0, 247));

  // The light, 0.1 mm under the ceiling so that it does not coincide with it, facing down.
  const double y = 548.8 - 0.1;
  add_quad(lamp, mm(343, y, 227), mm(343, y, 332), mm(213, y, 332), mm(213, y, 227));

  add_object(scene, "floor", std::move(floor), white);
  add_object(scene, "ceiling", std::move(ceiling), white);
  add_object(scene, "back_wall", std::move(back), white);
  add_object(scene, "red_wall", std::move(left), red);
  add_object(scene, "green_wall", std::move(right), green);
  add_object(scene, "short_block", std::move(short_block), white);
  add_object(scene, "tall_block", std::move(tall_block), white);
  add_object(scene, "light", std::move(lamp), light);

  scene.camera = Camera{{0.278f, 0.273f, -0.800f}, {0.278f, 0.273f, 0.0f}, {0, 1, 0}, 39.3f};
  return scene;
}

Scene furnace() {
  Scene scene;
  Material m = diffuse_material("furnace", Rgb(0.5f));
  m.emission = Rgb(1.0f);
  const uint32_t material = scene.add_material(m);
  add_object(scene, "enclosure", make_sphere({0, 0, 0}, 1.0f, 64, 32, /*inward=*/true), material);
  scene.camera = Camera{{0, 0, 0}, {0, 0, 1}, {0, 1, 0}, 60.0f};
  return scene;
}

Scene open_plane() {
  Scene scene;
  const uint32_t white = scene.add_material(diffuse_material("white", Rgb(0.5f)));
  add_object(scene, "plane", make_quad({-10, 0, -10}, {0, 0, 20}, {20, 0, 0}), white);
  scene.directional_lights.push_back({{0, -1, 0}, Rgb(1.0f)});
  scene.camera = Camera{{0, 4, -8}, {0, 0, 0}, {0, 1, 0}, 40.0f};
  return scene;
}

}  // namespace

std::vector<std::string> builtin_scene_names() {
  std::vector<std::string> names = {"cornell-box", "furnace", "open-plane"};
  for (const std::string& n : demo_scene_names()) names.push_back(n);
  return names;
}

std::optional<Scene> make_builtin_scene(const std::string& name) {
  std::optional<Scene> scene;
  if (name == "cornell-box") scene = cornell_box();
  else if (name == "furnace") scene = furnace();
  else if (name == "open-plane") scene = open_plane();
  else return make_demo_scene(name);  // the demonstration scenes of 6.2 and 4.4
  if (scene) scene->source = "builtin:" + name;
  return scene;
}

}  // namespace obscura

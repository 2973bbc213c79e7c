// obscura info SCENE: geometry, materials, lights and the ambient term of a scene.
#include <cstdio>

#include "cli/commands.h"
#include "cli/number_options.h"
#include "cli/scene_setup.h"
#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "core/json_values.h"
#include "render/light_shooting.h"
#include "obscurance/ambient.h"
#include "render/render_job.h"

namespace obscura::cli {

namespace {

struct InfoOptions {
  std::string scene;
  bool json = false;
  uint32_t lightshot_paths = 100000;
};

int run_info(const InfoOptions& o) {
  ObscuranceSettings shooting;  // render's --lightshot-paths, with the same check
  shooting.lightshot_paths = o.lightshot_paths;
  validate(shooting);
  const LoadedScene loaded = load_for_command(o.scene);
  const Scene& scene = loaded.scene;
  const Bounds3 bounds = scene.bounds();
  size_t emissive_triangles = 0;
  double emissive_area = 0;
  nlohmann::json materials = nlohmann::json::array();
  std::vector<size_t> use(scene.materials.size(), 0);
  for (const SceneObject& obj : scene.objects) {
    use[obj.material] += obj.mesh.triangle_count();
    if (scene.materials[obj.material].is_emissive()) {
      emissive_triangles += obj.mesh.triangle_count();
      emissive_area += obj.mesh.area();
    }
  }
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    const Material& m = scene.materials[i];
    materials.push_back({{"name", m.name}, {"color", to_json_array(m.color)}, {"texture", bool(m.color_texture)},
                         {"diffuse", m.diffuse}, {"specular", m.specular}, {"transparent", m.transparent},
                         {"translucent", m.translucent}, {"translucency", m.back_obscurance_factor()}, {"ior", m.ior}, {"emission", to_json_array(m.emission)},
                         {"triangles", use[i]}});
  }
  const AmbientTerm with_cb = compute_ambient(scene, true), without_cb = compute_ambient(scene, false);
  // Light shooting (4.6) beside the analytic eq. 3.3 / 4.2 estimate.
  EmbreeDevice device;
  const RayScene ray_scene(device, scene);
  const LightShotAmbient shot = shoot_from_lights(ray_scene, o.lightshot_paths, 0, 0);
  nlohmann::json info = {
      {"scene", scene.source},
      {"objects", scene.objects.size()},
      {"triangles", scene.triangle_count()},
      {"bounds", {{"min", to_json_array(bounds.lo)}, {"max", to_json_array(bounds.hi)}}},
      {"materials", materials},
      {"lights",
       {{"area_triangles", emissive_triangles}, {"area", emissive_area}, {"point", scene.point_lights.size()},
        {"directional", scene.directional_lights.size()}}},
      {"total_area", with_cb.total_area},
      {"Rave", to_json_array(with_cb.average_reflectivity)},
      {"IA", {{"color_bleeding", to_json_array(with_cb.ambient_intensity)},
              {"no_color_bleeding", to_json_array(without_cb.ambient_intensity)}}},
      {"default_dmax", default_dmax(bounds)},
      {"lightshot", to_json(shot)},
      {"warnings", scene.warnings.summary()}};
  if (o.json) {
    std::printf("%s\n", info.dump(2).c_str());
    return 0;
  }
  std::printf("scene        %s\n", scene.source.c_str());
  std::printf("objects      %zu\ntriangles    %zu\n", scene.objects.size(), scene.triangle_count());
  std::printf("bounds       (%g, %g, %g) .. (%g, %g, %g)\n", bounds.lo.x, bounds.lo.y, bounds.lo.z, bounds.hi.x,
              bounds.hi.y, bounds.hi.z);
  std::printf("materials    %zu\n", scene.materials.size());
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    const Material& m = scene.materials[i];
    std::printf("  %-24s color (%.3g %.3g %.3g)%s  diffuse %.2g specular %.2g transparent %.2g translucent %.2g",
                m.name.c_str(), m.color.r, m.color.g, m.color.b, m.color_texture ? " x texture" : "", m.diffuse,
                m.specular, m.transparent, m.translucent);
    if (m.is_emissive()) std::printf("  emission (%.3g %.3g %.3g)", m.emission.r, m.emission.g, m.emission.b);
    std::printf("  [%zu triangles]\n", use[i]);
  }
  std::printf("lights       %zu emissive triangles (area %.4g), %zu point, %zu directional\n", emissive_triangles,
              emissive_area, scene.point_lights.size(), scene.directional_lights.size());
  std::printf("total area   %.6g\n", with_cb.total_area);
  std::printf("Rave         (%.4f %.4f %.4f)\n", with_cb.average_reflectivity.r, with_cb.average_reflectivity.g,
              with_cb.average_reflectivity.b);
  std::printf("IA           (%.4f %.4f %.4f) with colour bleeding, (%.4f %.4f %.4f) without\n",
              with_cb.ambient_intensity.r, with_cb.ambient_intensity.g, with_cb.ambient_intensity.b,
              without_cb.ambient_intensity.r, without_cb.ambient_intensity.g, without_cb.ambient_intensity.b);
  if (shot.valid()) {
    std::printf("light shot   %u paths: Rave (%.4f %.4f %.4f), IA (%.4f %.4f %.4f) with colour bleeding, "
                "(%.4f %.4f %.4f) without; area reached %.6g of %.6g\n",
                shot.paths, shot.average_reflectivity.r, shot.average_reflectivity.g, shot.average_reflectivity.b,
                shot.ambient_intensity.r, shot.ambient_intensity.g, shot.ambient_intensity.b,
                shot.ambient_intensity_no_color_bleeding.r, shot.ambient_intensity_no_color_bleeding.g,
                shot.ambient_intensity_no_color_bleeding.b, shot.area_reached, shot.total_area);
  } else {
    std::printf("light shot   no light reached any surface\n");
  }
  std::printf("default dmax %.4g\n", default_dmax(bounds));
  return 0;
}

}  // namespace

Command add_info_command(CLI::App& app) {
  auto o = std::make_shared<InfoOptions>();
  CLI::App* c = app.add_subcommand("info", "Print a scene's triangles, bounds, materials, lights, Rave and IA");
  c->add_option("scene", o->scene, "Scene: builtin:NAME, a .json scene, or a mesh file")->required();
  c->add_flag("--json", o->json, "Print JSON");
  add_number(*c, "--lightshot-paths", o->lightshot_paths, "Light paths for the light-shot ambient term (default 100000)");
  return [o] { return run_info(*o); };
}

}  // namespace obscura::cli

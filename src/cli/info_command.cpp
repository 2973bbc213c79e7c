// obscura info SCENE: geometry, materials, lights and the ambient term of a scene.
#include <cstdio>

#include "cli/commands.h"
#include "cli/format.h"
#include "cli/number_options.h"
#include "cli/scene_setup.h"
#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "core/json_values.h"
#include "render/light_shooting.h"
#include "obscurance/ambient.h"
#include "render/ambient_term.h"
#include "render/render_job.h"

namespace obscura::cli {

namespace {

struct InfoOptions {
  std::string scene;
  std::optional<int> frame;
  bool json = false;
  std::optional<uint32_t> lightshot_paths, ambient_cells;
  std::optional<float> lightshot_error;
};

// The animation's frame range and what its tracks animate; null for a static scene.
nlohmann::json animation_json(const Scene& scene) {
  if (!scene.animation) return nullptr;
  const Animation& a = *scene.animation;
  nlohmann::json moving = nlohmann::json::array(), camera = nlohmann::json::array(), lights = nlohmann::json::array();
  for (size_t i = 0; i < scene.objects.size(); ++i)
    if (a.moves(i)) moving.push_back(scene.objects[i].name);
  for (const auto& [name, empty] : {std::pair<const char*, bool>{"position", a.camera.position.empty()},
                                    {"look_at", a.camera.look_at.empty()}, {"up", a.camera.up.empty()},
                                    {"fov", a.camera.fov.empty()}})
    if (!empty) camera.push_back(name);
  for (const PointLightTracks& t : a.point_lights) lights.push_back(scene.point_lights[t.light].name);
  for (const DirectionalLightTracks& t : a.directional_lights) lights.push_back(scene.directional_lights[t.light].name);
  for (const EmissionTrack& t : a.emissions) lights.push_back(scene.objects[t.object].name);
  return {{"fps", a.fps},
          {"frames", {a.first_frame, a.last_frame}},
          {"seconds", (a.last_frame - a.first_frame) / a.fps},
          {"moving_objects", moving},
          {"camera_tracks", camera},
          {"light_tracks", lights}};
}

void print_animation(const Scene& scene) {
  const nlohmann::json a = animation_json(scene);
  if (a.is_null()) return;
  const auto list = [](const nlohmann::json& names) {
    std::string s;
    for (const auto& n : names) s += (s.empty() ? "" : ", ") + n.get<std::string>();
    return s.empty() ? std::string("none") : s;
  };
  std::printf("animation    frames %d .. %d at %g fps (%.3g s)\n", a["frames"][0].get<int>(), a["frames"][1].get<int>(),
              a["fps"].get<double>(), a["seconds"].get<double>());
  std::printf("  moving     %s\n", list(a["moving_objects"]).c_str());
  std::printf("  camera     %s\n", list(a["camera_tracks"]).c_str());
  std::printf("  lights     %s\n", list(a["light_tracks"]).c_str());
}

int run_info(const InfoOptions& o) {
  ObscuranceSettings shooting;  // render's --lightshot-paths etc., with the same checks
  shooting.lightshot_paths = o.lightshot_paths;
  if (o.lightshot_error) shooting.lightshot_error = *o.lightshot_error;
  if (o.ambient_cells) shooting.ambient_cells = *o.ambient_cells;
  validate(shooting);
  const LoadedScene loaded = load_for_command(o.scene, o.frame);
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
  EmbreeDevice device;
  const RayScene ray_scene(device, scene);
  // The light-shot and local terms (4.6, 8.3.2), with the scene's estimator settings and this
  // command's shooting options, in both colour-bleeding modes.
  struct Measured {
    AmbientTerm term;
    ObscuranceSettings settings;
    std::optional<LightShotAmbient> shot;
    std::shared_ptr<const AmbientField> field;
  } measured[2];
  for (int cb = 0; cb < 2; ++cb) {
    ObscuranceSettings& settings = measured[cb].settings;
    settings = loaded.obscurance;
    settings.color_bleeding = cb == 1;
    settings.ambient = "local";
    settings.ambient_intensity.reset();
    settings.lightshot_paths = o.lightshot_paths ? o.lightshot_paths : loaded.obscurance.lightshot_paths;
    if (o.lightshot_error) settings.lightshot_error = *o.lightshot_error;
    if (o.ambient_cells) settings.ambient_cells = *o.ambient_cells;
    measured[cb].term = resolve_ambient(ray_scene, settings, loaded.render.seed, &measured[cb].shot, &measured[cb].field);
  }
  // The ambient term render and bake use with the scene's settings, in each colour-bleeding mode:
  // the measurement above when those settings are the same (the default), so it is not shot twice.
  const auto ambient_used = [&](bool color_bleeding) {
    ObscuranceSettings settings = loaded.obscurance;
    settings.color_bleeding = color_bleeding;
    const Measured& m = measured[color_bleeding ? 1 : 0];
    if (to_json(settings) == to_json(m.settings)) return m.term;
    std::optional<LightShotAmbient> unused;
    return resolve_ambient(ray_scene, settings, loaded.render.seed, &unused);
  };
  const AmbientTerm with_cb = ambient_used(true), without_cb = ambient_used(false);
  const LightShotAmbient& shot = *measured[1].shot;
  const AmbientField& field_cb = *measured[1].field, &field_no_cb = *measured[0].field;
  nlohmann::json lightshot = to_json(shot);
  lightshot["color_bleeding"] = field_cb.to_json();
  lightshot["no_color_bleeding"] = field_no_cb.to_json();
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
      {"IA_source", ambient_source_name(with_cb.source)},
      {"default_dmax", default_dmax(scene)},
      {"animation", animation_json(scene)},
      {"lightshot", lightshot},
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
  std::printf("IA           (%.4f %.4f %.4f) with colour bleeding, (%.4f %.4f %.4f) without (%s)\n",
              with_cb.ambient_intensity.r, with_cb.ambient_intensity.g, with_cb.ambient_intensity.b,
              without_cb.ambient_intensity.r, without_cb.ambient_intensity.g, without_cb.ambient_intensity.b,
              ambient_source_name(with_cb.source));
  if (shot.valid()) {
    std::printf("light shot   %u paths (%llu arrivals after a bounce), Rave (%.4f %.4f %.4f)\n", shot.paths,
                static_cast<unsigned long long>(field_cb.arrivals()), shot.average_reflectivity.r,
                shot.average_reflectivity.g, shot.average_reflectivity.b);
    for (const auto& [name, f] : {std::pair<const char*, const AmbientField*>{"with colour bleeding", &field_cb},
                                  {"without", &field_no_cb}}) {
      const Rgb ia = f->global(), se = f->global_error();
      std::printf("  IA         (%.4f %.4f %.4f) +- (%.4f %.4f %.4f) %s; local IA %.4f .. %.4f (5-95 %%: %.4f .. %.4f)\n",
                  ia.r, ia.g, ia.b, se.r, se.g, se.b, name, (f->range().min.r + f->range().min.g + f->range().min.b) / 3,
                  (f->range().max.r + f->range().max.g + f->range().max.b) / 3, f->range().p05, f->range().p95);
    }
    const std::array<uint32_t, 3> cells = field_cb.dimensions();
    std::printf("  reached    %.6g +- %.2g of %.6g (surface sides, %llu area samples); local cells %u x %u x %u of %.4g, "
                "cell light error %.1f %%\n",
                field_cb.area_reached(), field_cb.area_reached_error(), field_cb.total_area(),
                static_cast<unsigned long long>(field_cb.area_samples()), cells[0], cells[1], cells[2],
                field_cb.cell_size(), 100 * field_cb.local_error());
  } else {
    std::printf("light shot   no light reached any surface\n");
  }
  std::printf("default dmax %.4g%s\n", default_dmax(scene), scene.animation ? " (from the bounds over every frame)" : "");
  print_animation(scene);
  return 0;
}

}  // namespace

Command add_info_command(CLI::App& app) {
  auto o = std::make_shared<InfoOptions>();
  CLI::App* c = app.add_subcommand("info", "Print a scene's triangles, bounds, materials, lights, Rave and IA");
  c->add_option("scene", o->scene, "Scene: builtin:NAME, a .json scene, or a mesh file")->required();
  add_frame_option(*c, o->frame);
  c->add_flag("--json", o->json, "Print JSON");
  const ObscuranceSettings d;
  add_number(*c, "--lightshot-paths", o->lightshot_paths,
             "Light paths for the light-shot and local ambient terms (default: as many as --lightshot-error asks)");
  add_number(*c, "--lightshot-error", o->lightshot_error,
             "Relative standard error the light-shot path count aims at (default " + format_number(d.lightshot_error) + ")");
  add_number(*c, "--ambient-cells", o->ambient_cells,
             "Local ambient term: grid cells along the scene's largest extent (default " + std::to_string(d.ambient_cells) + ")");
  return [o] { return run_info(*o); };
}

}  // namespace obscura::cli

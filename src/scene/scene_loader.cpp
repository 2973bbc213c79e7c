#include "scene/scene_loader.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "core/error.h"
#include "core/file_extension.h"
#include "scene/auto_camera.h"
#include "scene/builtin_scenes.h"
#include "scene/mesh_import.h"
#include "scene/scene_at_frame.h"
#include "scene/scene_json.h"

namespace obscura {
namespace {

Scene load_rest_pose(const std::string& path_or_builtin) {
  const std::string prefix = "builtin:";
  if (path_or_builtin.rfind(prefix, 0) == 0) {
    std::optional<Scene> scene = make_builtin_scene(path_or_builtin.substr(prefix.size()));
    if (!scene) {
      std::string names;
      for (const std::string& n : builtin_scene_names()) names += (names.empty() ? "" : ", ") + n;
      throw InputError(path_or_builtin, "", "unknown built-in scene (available: " + names + ")");
    }
    return std::move(*scene);
  }

  const std::filesystem::path path(path_or_builtin);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path_or_builtin, "", "no such file");
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path_or_builtin, "", "not a regular file");

  if (lower_extension(path) == ".json") {
    Scene scene = parse_scene_json(path_or_builtin);
    if (!scene.camera) scene.camera = frame_bounds(scene.bounds());
    return scene;
  }

  // A bare mesh file: the file's own materials, a camera framing it and one directional light.
  Scene scene;
  scene.source = path_or_builtin;
  import_mesh_file(path_or_builtin, MeshImportOptions{}, scene);
  if (scene.triangle_count() == 0) throw InputError(path_or_builtin, "", "scene has no geometry");
  if (scene.materials.empty()) {
    Material m;
    m.name = "default";
    scene.add_material(std::move(m));
  }
  scene.camera = frame_bounds(scene.bounds());
  scene.directional_lights.push_back({normalize(Vec3(-0.4f, -1.0f, -0.3f)), Rgb(2.0f)});
  // Eq. 3.3/4.2 describe light bouncing inside an enclosure; around an isolated model almost all
  // of it escapes and the formula overestimates IA several times (a white image). Without
  // emitters of its own, a bare model gets a fixed sky-like light instead: 0.5 arriving at every
  // open point, which render/ambient_term.h turns into the IA of each colour-bleeding mode (an
  // IA of 0.5 in both made colour-bled models 1 / Rave times darker), and the ambient mode that
  // uses it rather than measuring the added directional light's bounces (which around a lone
  // model are almost none). Not an IA override, so --ambient lightshot or local still replaces
  // it with the directional light's own bounce light.
  bool emits = false;
  for (const SceneObject& o : scene.objects) emits = emits || scene.materials[o.material].is_emissive();
  if (!emits) {
    scene.settings["obscurance"]["open_ambient"] = kMeshFileOpenAmbient;
    scene.settings["obscurance"]["ambient"] = "analytic";
  }
  return scene;
}

}  // namespace

Scene load_scene(const std::string& path_or_builtin) {
  Scene scene = load_rest_pose(path_or_builtin);
  if (scene.animation) scene.animation_bounds = animation_world_bounds(scene);
  return scene;
}

}  // namespace obscura

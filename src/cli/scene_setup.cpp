#include "cli/scene_setup.h"

#include <cstdio>

#include "core/json_keys.h"
#include "cli/number_options.h"
#include "scene/auto_camera.h"
#include "scene/scene_at_frame.h"
#include "scene/scene_loader.h"

namespace obscura::cli {

LoadedScene load_for_command(const std::string& path, std::optional<int> frame) {
  LoadedScene loaded{load_scene(path), {}, {}, {}};
  if (frame) loaded.scene = scene_at_frame(loaded.scene, *frame);
  const nlohmann::json& settings = loaded.scene.settings;
  check_known_keys(settings, "", {"render", "obscurance"}, loaded.scene.source);
  const std::string& file = loaded.scene.source;
  if (settings.contains("render")) read_settings(settings["render"], "/render", file, loaded.render);
  if (settings.contains("obscurance")) read_settings(settings["obscurance"], "/obscurance", file, loaded.obscurance);
  // The blocks' ranges, with the very checks the options get, naming the file and key.
  validate(loaded.render, SettingOrigin{file, "/render"});
  validate(loaded.obscurance, SettingOrigin{file, "/obscurance"});
  // Framed on the bounds every frame shares, so an animation's auto camera does not follow the motion.
  loaded.camera = loaded.scene.camera ? *loaded.scene.camera : frame_bounds(loaded.scene.shared_bounds());
  print_warnings(loaded.scene);
  print_warnings(doubtful_settings(loaded.obscurance, SettingOrigin{file, "/obscurance"}));
  return loaded;
}

CLI::Option* add_frame_option(CLI::App& command, std::optional<int>& frame) {
  return add_number(command, "--frame", frame, "The scene at this frame of its animation (see `obscura info` for the range)");
}

void print_warnings(const std::vector<std::string>& lines) {
  for (const std::string& line : lines) std::fprintf(stderr, "obscura: warning: %s\n", line.c_str());
}

void print_warnings(const Scene& scene) {
  for (const std::string& line : scene.warnings.summary())
    std::fprintf(stderr, "obscura: warning: %s: %s\n", scene.source.c_str(), line.c_str());
}

}  // namespace obscura::cli

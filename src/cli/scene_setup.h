// Loading a scene for a command: the scene, its settings blocks read strictly, warnings printed.
#pragma once

#include <string>
#include <vector>

#include "render/settings.h"
#include "scene/scene.h"

namespace obscura::cli {

struct LoadedScene {
  Scene scene;
  RenderSettings render;
  ObscuranceSettings obscurance;
  Camera camera;  // the scene's own, or one framing its bounds
};

// Throws InputError naming the file and key for a settings block out of range.
LoadedScene load_for_command(const std::string& path);

// One "obscura: warning:" line each on stderr.
void print_warnings(const std::vector<std::string>& lines);

// One line per warning category on stderr.
void print_warnings(const Scene& scene);

}  // namespace obscura::cli

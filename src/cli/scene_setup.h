// Loading a scene for a command: the scene, its settings blocks read strictly, warnings printed.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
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

// Throws InputError naming the file and key for a settings block out of range. With `frame`, the
// scene at that frame of its animation (scene/scene_at_frame.h; an InputError naming the frame
// range when it is outside it or the scene has no animation).
LoadedScene load_for_command(const std::string& path, std::optional<int> frame = std::nullopt);

// `--frame N` for the commands that take a scene at one frame (render, bake, probe, info).
CLI::Option* add_frame_option(CLI::App& command, std::optional<int>& frame);

// One "obscura: warning:" line each on stderr.
void print_warnings(const std::vector<std::string>& lines);

// One line per warning category on stderr.
void print_warnings(const Scene& scene);

}  // namespace obscura::cli

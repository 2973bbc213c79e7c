// Each subcommand registers its options on the CLI11 app and returns the function that runs it.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace obscura::cli {

using Command = std::function<int()>;

Command add_render_command(CLI::App& app);
Command add_bake_command(CLI::App& app);
Command add_probe_command(CLI::App& app);
Command add_diff_command(CLI::App& app);
Command add_info_command(CLI::App& app);
Command add_study_command(CLI::App& app);
Command add_animate_command(CLI::App& app);

}  // namespace obscura::cli

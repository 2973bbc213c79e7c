// obscura: obscurance rendering from the command line. Only this layer prints and exits.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <map>

#include "cli/commands.h"
#include "core/error.h"

int main(int argc, char** argv) {
  using namespace obscura;
  CLI::App app{"obscura: obscurances (ambient light with colour bleeding) for fast global illumination"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "obscura 0.1.0");
  std::map<std::string, cli::Command> commands = {
      {"render", cli::add_render_command(app)},
      {"bake", cli::add_bake_command(app)},
      {"probe", cli::add_probe_command(app)},
      {"diff", cli::add_diff_command(app)},
      {"info", cli::add_info_command(app)},
      {"study", cli::add_study_command(app)},
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints the message (and --help / --version, which exit 0); every usage error is 2.
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    for (CLI::App* sub : app.get_subcommands()) return commands.at(sub->get_name())();
  } catch (const InputError& e) {
    std::fprintf(stderr, "obscura: error: %s\n", e.what());
    return 1;
  } catch (const Cancelled&) {
    std::fprintf(stderr, "\nobscura: interrupted; nothing was written\n");
    return 130;
  } catch (const SystemError& e) {
    std::fprintf(stderr, "obscura: error: %s\n", e.what());
    return 3;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "obscura: error: out of memory\n");
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "obscura: internal error: %s\n", e.what());
    return 3;
  }
  return 0;
}

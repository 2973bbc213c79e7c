// obscura: obscurance rendering from the command line. Only this layer prints and exits.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <map>
#include <optional>

#include "cli/commands.h"
#include "cli/progress_bar.h"
#include "cli/format.h"
#include "core/error.h"
#include "core/json_keys.h"

namespace {

// For "obscura rendr ...": the message naming the closest command, when the word where a command
// belongs names none. CLI11 only says "A subcommand is required".
std::optional<std::string> unknown_command(const CLI::App& app, int argc, char** argv) {
  const CLI::App* level = &app;
  std::string prefix;  // the commands above this level: "" or "study "
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') return std::nullopt;  // an option: CLI11 judges it
    if (level->get_require_subcommand_min() == 0) return std::nullopt;  // a command's own arguments
    std::vector<std::string> names;
    const CLI::App* found = nullptr;
    for (const CLI::App* sub : level->get_subcommands([](const CLI::App*) { return true; })) {
      names.push_back(prefix + sub->get_name());
      if (sub->get_name() == word) found = sub;
    }
    if (found) {
      level = found;
      prefix += word + " ";
      continue;
    }
    std::string best;
    size_t best_distance = 3;  // suggest only close matches
    for (const std::string& name : names) {
      const size_t d = obscura::edit_distance(prefix + word, name);
      if (d < best_distance) best_distance = d, best = name;
    }
    return "unknown command '" + prefix + word + "'" + (best.empty() ? "" : " (did you mean '" + best + "'?)") +
           "; the commands are " + obscura::cli::join(names);
  }
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace obscura;
  cli::exit_on_interrupt();
  CLI::App app{"obscura: obscurances (ambient light with colour bleeding) for fast global illumination"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "obscura 0.1.0");
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return "obscura: error: " + std::string(e.what()) + "\nRun with --help for more information.\n";
  });
  std::map<std::string, cli::Command> commands = {
      {"render", cli::add_render_command(app)},
      {"bake", cli::add_bake_command(app)},
      {"animate", cli::add_animate_command(app)},
      {"probe", cli::add_probe_command(app)},
      {"diff", cli::add_diff_command(app)},
      {"info", cli::add_info_command(app)},
      {"study", cli::add_study_command(app)},
  };
  if (const std::optional<std::string> message = unknown_command(app, argc, argv)) {
    std::fprintf(stderr, "obscura: error: %s\n", message->c_str());
    return 2;
  }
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

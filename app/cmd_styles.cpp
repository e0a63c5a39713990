// `stipple styles`: lists the bundled presets; `stipple styles show NAME|PATH [--set k=v]...`
// prints the effective preset (inheritance and overrides resolved) as TOML that loads back to
// the same style.

#include <algorithm>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "stipple/styles/load.hpp"

namespace stipple::app {
namespace {

// Mistakes on the command line (a --set, an unknown name) are usage errors; mistakes inside a
// preset file are input errors.
int exit_code_for(const styles::StyleError& error) {
  if (error.file() == "--set") return exit_usage;
  if (error.kind() == styles::StyleError::Kind::not_found && error.line() == 0) {
    return exit_usage;
  }
  return exit_input;
}

CommandRun setup_styles(CLI::App& sub) {
  struct Options {
    std::string reference;
    std::vector<std::string> assignments;
    bool comments = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* show = sub.add_subcommand(
      "show", "Print the effective preset as TOML (inheritance and --set resolved)");
  show->add_option("style", options->reference,
                   "A bundled style name, or a preset file (a path with '/' or ending in .toml)")
      ->required();
  show->add_option("--set", options->assignments,
                   "Override one key, e.g. --set dots.color=#ff0000 (repeatable)")
      ->allow_extra_args(false);
  show->add_flag("--comments", options->comments, "Annotate each key with its unit and range");
  sub.footer("Default style: " + std::string(styles::default_style_name) +
             ". Use a style with: stipple render --style NAME|PATH [--set key=value]...");

  return [options, show]() -> int {
    try {
      if (show->parsed()) {
        styles::Style style = styles::load_style(options->reference);
        styles::apply_overrides(style, options->assignments);
        std::cout << styles::to_toml(style, {.standalone = false, .comments = options->comments});
        return exit_ok;
      }
      std::size_t width = 0;
      for (const auto& preset : styles::bundled_presets()) {
        width = std::max(width, preset.name.size());
      }
      for (const auto& preset : styles::bundled_presets()) {
        // The description as the preset resolves it, so a broken bundled preset shows up
        // here rather than only at render time.
        const styles::Style style = styles::load_style(preset.name);
        std::string name(preset.name);
        name.resize(width, ' ');
        std::cout << name << "  " << style.description
                  << (preset.name == styles::default_style_name ? " (default)" : "") << "\n";
      }
      return exit_ok;
    } catch (const styles::StyleError& error) {
      throw CommandError(exit_code_for(error), error.what());
    }
  };
}

const CommandRegistration registration{{
    .name = "styles",
    .summary = "List the style presets, or show one as TOML",
    .order = 50,
    .setup = setup_styles,
}};

}  // namespace
}  // namespace stipple::app

#include "render_style.hpp"

#include "command.hpp"
#include "stipple/styles/load.hpp"

namespace stipple::app {
namespace {

// Mistakes on the command line (a --set, an unknown name) are usage errors; mistakes inside a
// preset file are input errors (as `stipple styles`).
int exit_code_for(const styles::StyleError& error) {
  if (error.file() == "--set") return exit_usage;
  if (error.kind() == styles::StyleError::Kind::not_found && error.line() == 0) return exit_usage;
  return exit_input;
}

}  // namespace

styles::Style resolve_style(const std::string& reference, const std::vector<std::string>& sets) {
  try {
    styles::Style style =
        styles::load_style(reference.empty() ? styles::default_style_name : reference);
    styles::apply_overrides(style, sets);
    return style;
  } catch (const styles::StyleError& error) {
    throw CommandError(exit_code_for(error), error.what());
  }
}

}  // namespace stipple::app

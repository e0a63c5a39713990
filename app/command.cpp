#include "command.hpp"

namespace stipple::app {

std::vector<Command>& command_registry() {
  static std::vector<Command> registry;
  return registry;
}

}  // namespace stipple::app

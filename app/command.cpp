#include "command.hpp"

#include <new>

#include "stipple/renderer/atomic_output.hpp"
#include "stipple/sampling/types.hpp"

namespace stipple::app {

std::vector<Command>& command_registry() {
  static std::vector<Command> registry;
  return registry;
}

Failure describe_failure(const std::exception_ptr& error) {
  const std::string prefix = "stipple: error: ";
  try {
    std::rethrow_exception(error);
  } catch (const CommandError& e) {
    return {e.code(), prefix + e.what()};
  } catch (const renderer::OutputError& e) {
    return {exit_output, prefix + e.what()};
  } catch (const InvalidArgument& e) {
    return {exit_usage, prefix + e.what()};
  } catch (const std::bad_alloc&) {
    return {exit_internal, prefix + "out of memory"};
  } catch (const std::exception& e) {
    return {exit_internal, std::string("stipple: internal error: ") + e.what()};
  }
}

}  // namespace stipple::app

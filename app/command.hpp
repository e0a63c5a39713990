#pragma once
// Self-registering subcommands: each cmd_*.cpp defines one `CommandRegistration` at namespace
// scope, so adding a command never touches main.cpp.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace stipple::app {

/// Runs the parsed command; returns the process exit code.
using CommandRun = std::function<int()>;

struct Command {
  std::string name;
  std::string summary;
  int order;  // position in --help
  /// Adds options to `sub` and returns what runs once it is parsed.
  std::function<CommandRun(CLI::App& sub)> setup;
};

std::vector<Command>& command_registry();

struct CommandRegistration {
  explicit CommandRegistration(Command command) {
    command_registry().push_back(std::move(command));
  }
};

/// Exit codes, one meaning each.
enum ExitCode : int {
  exit_ok = 0,
  exit_check_failed = 1,  // the command ran, and what it checked is not valid
  exit_usage = 2,         // bad command line or option value
  exit_input = 3,         // unreadable or malformed input file
  exit_output = 4,        // output could not be written
  exit_internal = 70,     // a bug: an internal invariant failed
};

/// A user-facing failure: printed as one line `stipple: error: <what>`, exit with `code`.
class CommandError : public std::runtime_error {
 public:
  CommandError(int code, const std::string& what) : std::runtime_error(what), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

}  // namespace stipple::app

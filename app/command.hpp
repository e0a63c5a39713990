#pragma once
// Self-registering subcommands: each cmd_*.cpp defines one `CommandRegistration` at namespace
// scope, so adding a command never touches main.cpp.

#include <CLI/CLI.hpp>
#include <exception>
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
  exit_batch_failed = 5,  // several photos: some failed (each reported), the others written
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

/// A failure as the user sees it: its exit code and its one line (without a newline).
struct Failure {
  int code = exit_internal;
  std::string line;  // "stipple: error: <what>" (or "stipple: internal error: <what>")
};

/// The exit code and line of an exception thrown by a command: CommandError carries its
/// own code, renderer::OutputError is exit_output, stipple::InvalidArgument exit_usage,
/// std::bad_alloc and anything else exit_internal.
Failure describe_failure(const std::exception_ptr& error);

}  // namespace stipple::app

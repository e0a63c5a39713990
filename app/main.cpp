// stipple: photographs to stipple art. Parses the command line, runs one command, and turns
// every error into one line on stderr and an exit code.

#include <algorithm>
#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>

#include "command.hpp"
#include "stipple/sampling/types.hpp"

int main(int argc, char** argv) {
  using namespace stipple::app;
  CLI::App app{"stipple: turns photographs into stipple art (sifted maximal Poisson disks)",
               "stipple"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "stipple 0.1.0");

  auto& commands = command_registry();
  std::sort(commands.begin(), commands.end(),
            [](const Command& a, const Command& b) { return a.order < b.order; });
  std::vector<std::pair<CLI::App*, CommandRun>> runs;
  for (auto& command : commands) {
    CLI::App* sub = app.add_subcommand(command.name, command.summary);
    runs.emplace_back(sub, command.setup(*sub));
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "stipple: error: " << e.what() << "\n";
    return exit_usage;
  }

  try {
    for (auto& [sub, run] : runs) {
      if (sub->parsed()) return run();
    }
    return exit_usage;
  } catch (const CommandError& e) {
    std::cerr << "stipple: error: " << e.what() << "\n";
    return e.code();
  } catch (const stipple::InvalidArgument& e) {
    std::cerr << "stipple: error: " << e.what() << "\n";
    return exit_usage;
  } catch (const std::bad_alloc&) {
    std::cerr << "stipple: error: out of memory\n";
    return exit_internal;
  } catch (const std::exception& e) {
    std::cerr << "stipple: internal error: " << e.what() << "\n";
    return exit_internal;
  }
}

// stipple: photographs to stipple art. Parses the command line, runs one command, and turns
// every error into one line on stderr and an exit code.

#include <algorithm>
#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>
#include <optional>

#include <tbb/global_control.h>

#include "command.hpp"
#include "memory_policy.hpp"
#include "stipple/pipeline/version.hpp"

int main(int argc, char** argv) {
  using namespace stipple::app;
  use_fast_heap(256ul << 20);
  CLI::App app{"stipple: turns photographs into stipple art (sifted maximal Poisson disks)",
               "stipple"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "stipple " + std::string(stipple::pipeline::version()));
  // Before or after the command's name. The output does not depend on it.
  app.fallthrough();
  unsigned threads = 0;
  app.add_option("--threads", threads,
                 "Threads to use (default: one per core); the output is the same for any count")
      ->check(CLI::Range(1u, 4096u));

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

  std::optional<tbb::global_control> thread_limit;
  if (threads > 0) thread_limit.emplace(tbb::global_control::max_allowed_parallelism, threads);
  try {
    for (auto& [sub, run] : runs) {
      if (sub->parsed()) return run();
    }
    return exit_usage;
  } catch (...) {
    const Failure failure = describe_failure(std::current_exception());
    std::cerr << failure.line << "\n";
    return failure.code;
  }
}

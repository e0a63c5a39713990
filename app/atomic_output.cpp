#include "atomic_output.hpp"

#include <unistd.h>

#include <atomic>
#include <string>
#include <system_error>

#include "command.hpp"

namespace stipple::app {

namespace fs = std::filesystem;

void write_atomically(const fs::path& target,
                      const std::function<void(const fs::path& temporary)>& write) {
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw CommandError(exit_output, target.string() + ": folder " + folder.string() +
                                        " does not exist");
  }
  if (fs::is_directory(target, ec)) {
    throw CommandError(exit_output, target.string() + ": is a folder");
  }
  static std::atomic<unsigned> counter{0};
  // Keep the extension last: some writers pick their format from the name.
  const fs::path temporary =
      folder / ("." + target.stem().string() + ".tmp" + std::to_string(::getpid()) + "-" +
                std::to_string(counter++) + target.extension().string());
  try {
    write(temporary);
  } catch (const CommandError&) {
    fs::remove(temporary, ec);
    throw;
  } catch (const std::exception& e) {
    fs::remove(temporary, ec);
    throw CommandError(exit_output, target.string() + ": " + e.what());
  }
  fs::rename(temporary, target, ec);
  if (ec) {
    fs::remove(temporary, ec);
    throw CommandError(exit_output, target.string() + ": cannot write: " + ec.message());
  }
}

}  // namespace stipple::app

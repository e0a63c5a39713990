#pragma once
// Outputs appear whole or not at all: every writer writes a temporary file beside the target,
// which is renamed over the target only when the writer returned normally.

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>

namespace stipple::renderer {

/// A file that could not be written. what() is one line, "PATH: problem".
class OutputError : public std::runtime_error {
 public:
  OutputError(const std::filesystem::path& path, const std::string& problem)
      : std::runtime_error(path.string() + ": " + problem) {}
};

/// Calls `write(temporary_path)`, then renames the temporary file to `target`. The temporary
/// file sits in the target's folder and keeps its extension (some writers pick their format
/// from the name). If `write` throws, or the rename fails, the temporary file is removed and
/// an OutputError naming `target` is thrown: the writer's own OutputError passes through
/// unchanged, any other std::exception becomes "TARGET: what()". Fails before calling
/// `write`, with OutputError, when the target's folder does not exist or the target is a
/// folder. Safe to call from several threads at once.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path& temporary)>& write);

}  // namespace stipple::renderer

#pragma once
// Outputs appear whole or not at all: every writer writes a temporary file beside the target,
// which is renamed over the target only when the writer returned normally.

#include <filesystem>
#include <functional>

namespace stipple::app {

/// Calls `write(temporary_path)`, then renames the temporary file to `target`. If `write`
/// throws, or the rename fails, the temporary file is removed and a CommandError(exit_output)
/// naming `target` is thrown (the writer's own CommandError passes through unchanged).
/// Fails early, with the same error, when the target's folder does not exist or is not a
/// folder.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path& temporary)>& write);

}  // namespace stipple::app

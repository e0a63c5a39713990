#include "stipple/renderer/atomic_output.hpp"

#include <unistd.h>

#include <atomic>
#include <string>
#include <system_error>

namespace stipple::renderer {

namespace fs = std::filesystem;

void write_atomically(const fs::path& target,
                      const std::function<void(const fs::path& temporary)>& write) {
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw OutputError(target, "folder " + folder.string() + " does not exist");
  }
  if (fs::is_directory(target, ec)) throw OutputError(target, "is a folder");
  static std::atomic<unsigned> counter{0};
  // ".STEM.tmpPID-N.EXT", appended piece by piece (GCC 12 warns, wrongly, about "." + a
  // temporary string).
  std::string name = ".";
  name += target.stem().string();
  name += ".tmp" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  name += target.extension().string();
  const fs::path temporary = folder / name;
  try {
    write(temporary);
  } catch (const OutputError&) {
    fs::remove(temporary, ec);
    throw;
  } catch (const std::exception& e) {
    fs::remove(temporary, ec);
    throw OutputError(target, e.what());
  } catch (...) {
    fs::remove(temporary, ec);
    throw;
  }
  fs::rename(temporary, target, ec);
  if (ec) {
    fs::remove(temporary, ec);
    throw OutputError(target, "cannot write: " + ec.message());
  }
}

}  // namespace stipple::renderer

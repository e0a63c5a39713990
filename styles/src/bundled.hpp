#pragma once
// The preset files, compiled in by CMake (cmake/embed_presets.cmake writes the definitions)
// so the binary finds its presets from any folder.

#include <cstddef>

namespace stipple::styles::detail {

struct EmbeddedPreset {
  const char* name;  // the file's stem
  const char* file;  // "styles/presets/<name>.toml", the name errors use
  const char* data;  // the file's bytes, not NUL-terminated
  std::size_t size;
};

extern const EmbeddedPreset embedded_presets[];
extern const std::size_t embedded_preset_count;

}  // namespace stipple::styles::detail

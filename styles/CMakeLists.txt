# stipple::styles — preset files (*.toml) and the loader that turns one into a typed Style.
# toml++ stays PRIVATE: nothing that links this library sees a TOML type.
find_package(tomlplusplus REQUIRED)

file(GLOB styles_presets CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/presets/*.toml)
list(SORT styles_presets)
string(REPLACE ";" "|" styles_presets_arg "${styles_presets}")
set(styles_embedded ${CMAKE_CURRENT_BINARY_DIR}/bundled_presets.cpp)
add_custom_command(
  OUTPUT ${styles_embedded}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${styles_embedded} "-DPRESETS=${styles_presets_arg}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_presets.cmake
  DEPENDS ${styles_presets} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_presets.cmake
  COMMENT "Embedding the style presets"
  VERBATIM)

add_library(stipple_styles STATIC src/style.cpp src/keys.cpp src/load.cpp ${styles_embedded})
add_library(stipple::styles ALIAS stipple_styles)
target_include_directories(stipple_styles PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(stipple_styles PRIVATE tomlplusplus::tomlplusplus stipple_warnings)

# For the libFuzzer target in tests/styles (clang only): the same sources with coverage
# instrumentation, toml++ compiled in header-only so its parser is instrumented too.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_library(stipple_styles_fuzzing STATIC src/style.cpp src/keys.cpp src/load.cpp
                                           ${styles_embedded})
  target_include_directories(stipple_styles_fuzzing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                                    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  get_target_property(toml_includes tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
  target_include_directories(stipple_styles_fuzzing SYSTEM PRIVATE ${toml_includes})
  target_compile_definitions(stipple_styles_fuzzing PRIVATE TOML_HEADER_ONLY=1)
  target_compile_options(stipple_styles_fuzzing PUBLIC -fsanitize=fuzzer-no-link,address,undefined)
  target_link_options(stipple_styles_fuzzing PUBLIC -fsanitize=address,undefined)
  target_link_libraries(stipple_styles_fuzzing PRIVATE stipple_warnings)
endif()

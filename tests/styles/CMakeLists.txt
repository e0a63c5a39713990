# Tests of stipple::styles: presets, inheritance, overrides, exact error positions, a seeded
# mutation fuzzer with its regression inputs, and `stipple styles` through the real binary.
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(test ${tests})
  stipple_add_gtest(${test} LIBS stipple::styles)
  get_filename_component(name ${test} NAME_WE)
  target_compile_definitions(styles_${name} PRIVATE
    STIPPLE_STYLES_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endforeach()

# A coverage-guided libFuzzer target, only when the compiler is clang:
#   cmake -DCMAKE_CXX_COMPILER=clang++ ...; ./styles_loader_fuzzer -dict=<src>/tests/styles/toml.dict
#   CORPUS <src>/styles/presets <src>/tests/styles/regressions
# Crashes it finds belong in regressions/ (see regressions_test.cpp).
# (styles/CMakeLists.txt defines stipple_styles_fuzzing under the same condition.)
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_executable(styles_loader_fuzzer loader_fuzzer.cpp)
  target_compile_options(styles_loader_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_options(styles_loader_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_libraries(styles_loader_fuzzer PRIVATE stipple_styles_fuzzing stipple_warnings)
endif()

# libFuzzer targets for the readers stipple runs in-process (PNG, JPEG, TIFF, WebP), built by
# the `fuzz` preset with clang, AddressSanitizer and UndefinedBehaviorSanitizer; run them with
# scripts/fuzz.sh. The readers' sources are compiled here again with the fuzzer's coverage
# instrumentation. The inputs kept in regressions/ and the seeds in corpus/ are also replayed
# by the normal test suite (tests/imageio/fuzz_regressions_test.cpp).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzzers need clang with libFuzzer: cmake --preset fuzz")
endif()
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(TIFF REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FUZZ_WEBP REQUIRED IMPORTED_TARGET libwebp libwebpdemux libwebpmux)

set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined
               -fno-omit-frame-pointer)
set(imageio ${CMAKE_SOURCE_DIR}/imageio)
add_library(stipple_fuzz_readers STATIC
            ${imageio}/src/exif.cpp ${imageio}/src/png_reader.cpp ${imageio}/src/jpeg_reader.cpp
            ${imageio}/src/tiff_reader.cpp ${imageio}/src/webp_reader.cpp)
target_include_directories(stipple_fuzz_readers PUBLIC ${imageio}/include ${imageio}/src)
target_compile_options(stipple_fuzz_readers PUBLIC -g -O1 ${sanitizers}
                       PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(stipple_fuzz_readers PUBLIC -fsanitize=address,undefined)
target_link_libraries(stipple_fuzz_readers PUBLIC PNG::PNG JPEG::JPEG TIFF::TIFF
                                                  PkgConfig::FUZZ_WEBP stipple_warnings)

add_custom_target(fuzzers)
foreach(format png jpeg tiff webp)
  add_executable(fuzz_${format} fuzz_reader.cpp)
  target_compile_definitions(fuzz_${format} PRIVATE STIPPLE_FUZZ_READER=open_${format})
  target_compile_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${format} PRIVATE stipple_fuzz_readers)
  add_dependencies(fuzzers fuzz_${format})
endforeach()

# The seed corpora's writer (its output is committed in corpus/).
add_executable(make_seeds make_seeds.cpp)
target_include_directories(make_seeds PRIVATE ${CMAKE_SOURCE_DIR}/tests/imageio)
target_link_libraries(make_seeds PRIVATE stipple_fuzz_readers)
add_dependencies(fuzzers make_seeds)

# Every tests/<module>/<name>_test.cpp is one GoogleTest executable, registered with CTest.
# Folders may add more (fixtures, end-to-end scripts) in their own CMakeLists.txt.
find_package(GTest REQUIRED)
include(GoogleTest)

set(STIPPLE_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "The read-only shared folder")
set(STIPPLE_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

# stipple_add_gtest(<cpp file> [E2E] [LIBS <targets...>])
# E2E: the test runs the real `stipple` binary (STIPPLE_BINARY), so it is built first.
function(stipple_add_gtest source)
  cmake_parse_arguments(ARG "E2E" "" "LIBS" ${ARGN})
  get_filename_component(name ${source} NAME_WE)
  get_filename_component(folder ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  set(target ${folder}_${name})
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE GTest::gtest GTest::gtest_main stipple_warnings
                                          ${ARG_LIBS})
  target_include_directories(${target} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_compile_definitions(${target} PRIVATE
    STIPPLE_SHARED_DIR="${STIPPLE_SHARED_DIR}"
    STIPPLE_TEST_DATA_DIR="${STIPPLE_TEST_DATA_DIR}"
    STIPPLE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    STIPPLE_VERSION="${PROJECT_VERSION}"
    STIPPLE_BINARY="$<TARGET_FILE:stipple>")
  if(ARG_E2E)
    add_dependencies(${target} stipple)
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

# One folder per module; every one is required (a missing folder fails the configure).
foreach(folder sampling imageio sizing renderer styles pipeline render metrics app gallery)
  add_subdirectory(${folder})
endforeach()

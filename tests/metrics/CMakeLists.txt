# Unit tests of stipple::metrics; inputs are made in the tests, image files with OpenImageIO.
find_package(OpenImageIO CONFIG REQUIRED)
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(test ${tests})
  stipple_add_gtest(${test} LIBS stipple::metrics OpenImageIO::OpenImageIO)
endforeach()

# Tests of stipple::imageio: the in-process PNG reader against OpenImageIO's, and the lazy
# loading of the OpenImageIO plugin. Test images are written here with libpng and OpenImageIO.
find_package(OpenImageIO CONFIG REQUIRED)
find_package(PNG REQUIRED)
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(test ${tests})
  stipple_add_gtest(${test} LIBS stipple::imageio OpenImageIO::OpenImageIO PNG::PNG)
endforeach()

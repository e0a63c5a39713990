# Unit tests of stipple::sizing; inputs are generated in the tests with OpenImageIO.
find_package(OpenImageIO CONFIG REQUIRED)
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(test ${tests})
  stipple_add_gtest(${test} LIBS stipple::sizing stipple::sampling OpenImageIO::OpenImageIO
                                 TBB::tbb)
endforeach()

# Tests of stipple::imageio: the in-process PNG, JPEG, TIFF and WebP readers against
# OpenImageIO's, their errors on damaged files, the lazy loading of the OpenImageIO plugin, and
# the replay of the fuzzers' kept inputs. Test images are written here with the reference
# libraries (libpng, libjpeg, libtiff, libwebp) and OpenImageIO.
find_package(OpenImageIO CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(TIFF REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(WEBP_ENCODE REQUIRED IMPORTED_TARGET libwebp libwebpmux)
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(test ${tests})
  stipple_add_gtest(${test} LIBS stipple::imageio OpenImageIO::OpenImageIO PNG::PNG JPEG::JPEG
                    TIFF::TIFF PkgConfig::WEBP_ENCODE)
endforeach()

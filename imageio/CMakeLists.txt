# stipple::imageio — raster files in and out, without paying for OpenImageIO when it is not
# needed. OpenImageIO 2.4 on Debian pulls in about 260 shared libraries (FFmpeg, OpenCV's
# videoio, GStreamer, ...), whose loading and symbol binding cost 0.2-0.3 s at every start of
# the program. So it lives in a plugin (stipple_oiio, a MODULE) that is loaded on first use,
# and the formats photos come in (PNG, JPEG, TIFF, WebP) are read in-process with their
# reference libraries, which cost a few milliseconds to load.
find_package(OpenImageIO CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(TIFF REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(WEBP REQUIRED IMPORTED_TARGET libwebp libwebpdemux)

add_library(stipple_oiio MODULE src/oiio_backend.cpp)
target_include_directories(stipple_oiio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include
                                                ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(stipple_oiio PRIVATE OpenImageIO::OpenImageIO stipple_warnings)
# Beside the executables' folder as ../lib/stipple, in the build tree and when installed.
set_target_properties(stipple_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY
                                              ${CMAKE_BINARY_DIR}/lib/stipple)

add_library(stipple_imageio STATIC src/image_io.cpp src/orientation.cpp src/exif.cpp
                                   src/png_reader.cpp src/jpeg_reader.cpp src/tiff_reader.cpp
                                   src/webp_reader.cpp)
add_library(stipple::imageio ALIAS stipple_imageio)
target_include_directories(stipple_imageio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(stipple_imageio PRIVATE PNG::PNG JPEG::JPEG TIFF::TIFF PkgConfig::WEBP
                                              ${CMAKE_DL_LIBS} stipple_warnings)
# The last place the plugin is looked for: where this build put it (tests, benchmarks).
target_compile_definitions(stipple_imageio PRIVATE
                           STIPPLE_OIIO_PLUGIN_BUILT="$<TARGET_FILE:stipple_oiio>")
add_dependencies(stipple_imageio stipple_oiio)

install(TARGETS stipple_oiio LIBRARY DESTINATION lib/stipple)

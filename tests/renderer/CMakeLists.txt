# Unit tests of the writers (renderer/src/writers.cpp); PNGs are read back with OpenImageIO.
find_package(OpenImageIO CONFIG REQUIRED)
stipple_add_gtest(writers_test.cpp LIBS stipple::renderer stipple::sampling OpenImageIO::OpenImageIO)
# The rasterizer is internal to the renderer: its header lives in renderer/src.
stipple_add_gtest(raster_test.cpp)
target_include_directories(renderer_raster_test PRIVATE ${CMAKE_SOURCE_DIR}/renderer/src)
# The PDF writer's pieces (renderer/src/pdf.hpp), internal too.
stipple_add_gtest(pdf_test.cpp LIBS stipple::renderer)
target_include_directories(renderer_pdf_test PRIVATE ${CMAKE_SOURCE_DIR}/renderer/src)
# The G-code writer (renderer/src/gcode.cpp), parsed back.
stipple_add_gtest(gcode_test.cpp LIBS stipple::renderer)
# Inkscape reads the per-ink layers of the SVG (skipped without inkscape).
stipple_add_gtest(inkscape_test.cpp LIBS stipple::renderer)
# The raster writer's bands (renderer/src/writer_common.hpp): the same bytes as a page drawn
# whole, bounded memory, and PNG bands deflated side by side (renderer/src/png.hpp).
find_package(ZLIB REQUIRED)
stipple_add_gtest(banded_raster_test.cpp LIBS stipple::renderer OpenImageIO::OpenImageIO TBB::tbb
                                            ZLIB::ZLIB)
target_include_directories(renderer_banded_raster_test PRIVATE ${CMAKE_SOURCE_DIR}/renderer/src)

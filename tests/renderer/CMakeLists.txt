# Unit tests of the writers (renderer/src/writers.cpp); PNGs are read back with OpenImageIO.
find_package(OpenImageIO CONFIG REQUIRED)
stipple_add_gtest(writers_test.cpp LIBS stipple::renderer stipple::sampling OpenImageIO::OpenImageIO)

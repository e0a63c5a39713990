# The gallery command end to end: a small gallery in a temporary folder, opened in headless
# Chromium (scripts/setup.sh --test), every image must load, the sheet must fit a 1400 px
# window and its thumbnails keep their aspect on their paper colour (read with OpenImageIO).
find_package(OpenImageIO CONFIG REQUIRED)
stipple_add_gtest(${CMAKE_CURRENT_SOURCE_DIR}/gallery_test.cpp E2E LIBS OpenImageIO::OpenImageIO)

# The gallery command end to end: a small gallery in a temporary folder, opened in headless
# Chromium (scripts/setup.sh --test), every image must load.
stipple_add_gtest(${CMAKE_CURRENT_SOURCE_DIR}/gallery_test.cpp E2E)

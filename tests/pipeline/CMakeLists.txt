# Unit tests of stipple::pipeline, called directly (no binary): render_photo on a bundled photo.
stipple_add_gtest(pipeline_test.cpp LIBS stipple::pipeline stipple::sampling)

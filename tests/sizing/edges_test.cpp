#include "stipple/sizing/edges.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace stipple::sizing {
namespace {

TEST(Edges, AOnePixelLineIsTracedOnceNotAroundBothSides) {
  const int w = 40, h = 10;
  std::vector<unsigned char> mask(w * h, 0);
  for (int x = 5; x < 35; ++x) mask[5 * w + x] = 255;
  const auto strokes = trace_edge_pixels(mask, w, h);
  ASSERT_EQ(strokes.size(), 1u);
  EXPECT_EQ(strokes[0].size(), 30u);  // every pixel once
}

TEST(Edges, EveryEdgePixelIsInSomeStroke) {
  const int w = 30, h = 30;
  std::vector<unsigned char> mask(w * h, 0);
  // A closed square ring, a staircase diagonal and a T junction.
  for (int i = 2; i < 12; ++i) {
    mask[2 * w + i] = mask[11 * w + i] = mask[i * w + 2] = mask[i * w + 11] = 1;
  }
  for (int i = 0; i < 10; ++i) {
    mask[(15 + i) * w + 15 + i] = 1;
    mask[(15 + i) * w + 16 + i] = 1;
  }
  for (int x = 2; x < 28; ++x) mask[27 * w + x] = 1;
  for (int y = 20; y < 27; ++y) mask[y * w + 8] = 1;
  const auto strokes = trace_edge_pixels(mask, w, h);
  std::vector<int> hits(w * h, 0);
  for (const auto& s : strokes)
    for (const auto& p : s) hits[int(p.y) * w + int(p.x)]++;
  std::size_t pixels = 0, repeated = 0;
  for (int i = 0; i < w * h; ++i) {
    if (mask[i]) {
      EXPECT_GE(hits[i], 1) << i % w << "," << i / w;
      ++pixels;
      repeated += hits[i] > 1;
    } else {
      EXPECT_EQ(hits[i], 0);
    }
  }
  EXPECT_LE(repeated, 6u) << "only junction pixels are shared, of " << pixels;
}

TEST(Edges, ADiskHasOneClosedOutlineAndAFlatImageNone) {
  GrayImage image;
  image.width = image.height = 200;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 200; ++x)
      image.values.push_back(std::hypot(x + 0.5 - 100, y + 0.5 - 100) < 60 ? 0.05f : 0.9f);
  const auto strokes = detect_edges(image);
  ASSERT_GE(strokes.size(), 1u);
  double length = 0;
  for (const auto& s : strokes) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      EXPECT_NEAR(std::hypot(s[i].x - 100, s[i].y - 100), 60, 2.5);
      if (i) length += std::hypot(s[i].x - s[i - 1].x, s[i].y - s[i - 1].y);
    }
  }
  // One pass around the circle (not two, as both sides of a contour would give).
  EXPECT_NEAR(length, 2 * M_PI * 60, 0.1 * 2 * M_PI * 60);

  GrayImage flat;
  flat.width = flat.height = 64;
  flat.values.assign(64 * 64, 0.5f);
  EXPECT_TRUE(detect_edges(flat).empty());
}

TEST(Edges, LargePhotosAreTracedAtTheWorkingSizeButInPhotoCoordinates) {
  GrayImage image;
  image.width = 3000;
  image.height = 1000;
  for (int y = 0; y < 1000; ++y)
    for (int x = 0; x < 3000; ++x) image.values.push_back(x < 1500 ? 0.1f : 0.8f);
  const auto strokes = detect_edges(image);
  ASSERT_EQ(strokes.size(), 1u);
  for (const auto& p : strokes[0]) {
    EXPECT_NEAR(p.x, 1500, 6);
    EXPECT_GE(p.y, 0);
    EXPECT_LE(p.y, 1000);
  }
}

}  // namespace
}  // namespace stipple::sizing

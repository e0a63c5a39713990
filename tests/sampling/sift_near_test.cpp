// The pairs' lists of N (sampling/src/sift_near.hpp): the branch-free fill, the overflow flag
// that sends a sifter to its slow path, and the counters SiftStats reports, on the grid path
// (sized never to overflow) and the block path (a large disk among small ones overflows the
// first capacity: the list grows and the pair is gathered again).

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "../../sampling/src/sift_near.hpp"
#include "stipple/sampling/maximal_poisson_disk_sample.hpp"
#include "stipple/sampling/sift.hpp"

namespace stipple::sift_detail {
namespace {

struct Item {
  int value;
};

TEST(NearDisks, KeepsTheTakenInOrderAndFlagsAnOverflow) {
  NearDisks<Item> near(3);
  EXPECT_EQ(near.capacity(), 3u);
  near.clear();
  near.offer({1}, true);
  near.offer({2}, false);  // written, then overwritten by the next one
  near.offer({3}, true);
  ASSERT_EQ(near.size(), 2u);
  EXPECT_EQ(near[0].value, 1);
  EXPECT_EQ(near[1].value, 3);
  EXPECT_FALSE(near.overflow());
  near.offer({4}, true);
  near.offer({5}, true);  // the fourth taken: past the capacity
  EXPECT_TRUE(near.overflow());
  EXPECT_EQ(near.size(), 3u);
  near.offer({6}, true);  // still one overflow of this gather
  EXPECT_EQ(near.overflows(), 1u);
  near.reserve(8);
  near.clear();
  EXPECT_FALSE(near.overflow());
  EXPECT_TRUE(near.empty());
  for (int i = 0; i < 8; ++i) near.offer({i}, true);
  EXPECT_FALSE(near.overflow());
  EXPECT_EQ(near.size(), 8u);
  EXPECT_EQ(near.gathers(), 2u);
  EXPECT_EQ(near.overflows(), 1u);
}

TEST(NearDisks, TheGridPathNeverOverflows) {
  ConstantSizing field(Domain{120, 90}, 1.0);
  const std::vector<Sample> input = maximal_poisson_disk_sample(field, {});
  SiftStats stats;
  sift(input, field, {}, &stats);
  ASSERT_EQ(stats.method, SiftMethod::grid);
  EXPECT_GT(stats.near_list_gathers, input.size() / 4);
  EXPECT_EQ(stats.near_list_overflows, 0u);
}

// Samples of radius r_small on a lattice of side r_small, and one disk of radius 16 r_small in
// the middle: N of a pair beside it holds hundreds of disks.
TEST(NearDisks, TheBlockPathGrowsItsListAndGathersAgain) {
  const double small = 0.5, big = 16 * small, side = 60;
  std::vector<Sample> input;
  for (double y = 0.25; y < side; y += small) {
    for (double x = 0.25; x < side; x += small) input.push_back({x, y, small});
  }
  input.push_back({side / 2, side / 2, big});
  ConstantSizing narrow(Domain{side, side}, small);
  SiftOptions options;
  options.force_method = SiftMethod::blocks;
  SiftStats stats;
  const std::vector<Sample> out = sift(input, narrow, options, &stats);
  ASSERT_EQ(stats.method, SiftMethod::blocks);
  EXPECT_GT(stats.near_list_gathers, 0u);
  EXPECT_GT(stats.near_list_overflows, 0u);
  EXPECT_LT(stats.near_list_overflows, 8u);  // the capacity doubles: a few overflows at most
  EXPECT_LT(out.size(), input.size());
}

}  // namespace
}  // namespace stipple::sift_detail

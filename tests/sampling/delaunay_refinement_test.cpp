// One test per guarantee of delaunay_refinement_sample (DR and ODR).

#include "stipple/sampling/delaunay_refinement.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "stipple/sampling/checks.hpp"

namespace stipple {
namespace {

struct Case {
  std::string name;
  Domain domain;
  double r;
};

std::vector<Case> cases() {
  return {{"square", {20, 20}, 1},         {"non_integer", {13.7, 9.31}, 0.83},
          {"barely_r", {1.3, 1.1}, 1},     {"exactly_r", {1, 1}, 1},
          {"thin_strip", {40, 1.2}, 1},    {"tall_strip", {1.7, 30}, 1},
          {"large_radius", {50, 35}, 7.5}, {"tiny_radius", {1, 1}, 0.02}};
}

class DelaunayRefinement : public ::testing::TestWithParam<bool> {};

TEST_P(DelaunayRefinement, ConflictFree) {
  for (const Case& c : cases()) {
    DelaunayRefinementOptions options;
    options.off_centers = GetParam();
    const auto samples = delaunay_refinement_sample(c.domain, c.r, options);
    EXPECT_TRUE(find_conflicts(samples).empty()) << c.name;
  }
}

TEST_P(DelaunayRefinement, MaximalByTheExactCheck) {
  for (const Case& c : cases()) {
    DelaunayRefinementOptions options;
    options.off_centers = GetParam();
    const auto samples = delaunay_refinement_sample(c.domain, c.r, options);
    const CoverageReport report = uncovered_power_vertices(samples, c.domain);
    EXPECT_TRUE(report.covered()) << c.name << ": " << report.uncovered << " uncovered";
  }
}

TEST_P(DelaunayRefinement, MaximalByDenseProbing) {
  for (const Case& c : cases()) {
    if (c.domain.area() / (c.r * c.r) > 2000) continue;  // probing is quadratic
    DelaunayRefinementOptions options;
    options.off_centers = GetParam();
    const auto samples = delaunay_refinement_sample(c.domain, c.r, options);
    EXPECT_EQ(uncovered_probe_points(samples, c.domain, 200), 0u) << c.name;
  }
}

TEST_P(DelaunayRefinement, InsideTheDomainWithTheGivenRadius) {
  for (const Case& c : cases()) {
    DelaunayRefinementOptions options;
    options.off_centers = GetParam();
    for (const Sample& s : delaunay_refinement_sample(c.domain, c.r, options)) {
      EXPECT_TRUE(c.domain.contains(s.x, s.y)) << c.name << " " << s.x << "," << s.y;
      EXPECT_EQ(s.r, c.r);
    }
  }
}

TEST_P(DelaunayRefinement, Reproducible) {
  DelaunayRefinementOptions options;
  options.off_centers = GetParam();
  options.seed = 7;
  const auto a = delaunay_refinement_sample({17, 11}, 0.9, options);
  const auto b = delaunay_refinement_sample({17, 11}, 0.9, options);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x, b[i].x);
    EXPECT_EQ(a[i].y, b[i].y);
  }
}

TEST_P(DelaunayRefinement, ReportsProgressUpToOne) {
  DelaunayRefinementOptions options;
  options.off_centers = GetParam();
  double last = -1;
  bool monotone = true;
  options.progress = [&](double f) {
    monotone = monotone && f >= last && f <= 1;
    last = f;
  };
  delaunay_refinement_sample({100, 100}, 1, options);
  EXPECT_TRUE(monotone);
  EXPECT_EQ(last, 1.0);
}

INSTANTIATE_TEST_SUITE_P(CircumcentersAndOffCenters, DelaunayRefinement, ::testing::Bool(),
                         [](const auto& info) {
                           return std::string(info.param ? "OffCenters" : "Circumcenters");
                         });

TEST(DelaunayRefinementOrders, EveryOrderIsConflictFreeAndMaximal) {
  for (RefinementOrder order :
       {RefinementOrder::fifo, RefinementOrder::lifo, RefinementOrder::largest_first,
        RefinementOrder::smallest_first, RefinementOrder::random}) {
    for (bool off : {false, true}) {
      DelaunayRefinementOptions options;
      options.order = order;
      options.off_centers = off;
      const Domain domain{23.5, 17.25};
      const auto samples = delaunay_refinement_sample(domain, 1.1, options);
      EXPECT_TRUE(find_conflicts(samples).empty()) << int(order) << off;
      EXPECT_TRUE(uncovered_power_vertices(samples, domain).covered()) << int(order) << off;
    }
  }
}

TEST(DelaunayRefinementOrders, RandomOrderDependsOnTheSeed) {
  DelaunayRefinementOptions a, b;
  a.order = b.order = RefinementOrder::random;
  b.seed = 2;
  const auto sa = delaunay_refinement_sample({30, 30}, 1, a);
  const auto sb = delaunay_refinement_sample({30, 30}, 1, b);
  bool differ = sa.size() != sb.size();
  for (std::size_t i = 0; !differ && i < sa.size(); ++i) differ = sa[i].x != sb[i].x;
  EXPECT_TRUE(differ);
}

TEST(DelaunayRefinementDensity, OffCentersAreSparserThanCircumcenters) {
  // The paper's ordering (Table 1): DR 0.75 > ODR 0.64 points per r^2.
  DelaunayRefinementOptions dr, odr;
  odr.off_centers = true;
  const double n_dr = delaunay_refinement_sample({60, 60}, 1, dr).size();
  const double n_odr = delaunay_refinement_sample({60, 60}, 1, odr).size();
  EXPECT_LT(n_odr, 0.95 * n_dr);
}

TEST(DelaunayRefinementArguments, RejectsBadInput) {
  EXPECT_THROW(delaunay_refinement_sample({10, 10}, 0), InvalidArgument);
  EXPECT_THROW(delaunay_refinement_sample({10, 10}, -1), InvalidArgument);
  EXPECT_THROW(delaunay_refinement_sample({10, 10}, NAN), InvalidArgument);
  EXPECT_THROW(delaunay_refinement_sample({0, 10}, 1), InvalidArgument);
  EXPECT_THROW(delaunay_refinement_sample({INFINITY, 10}, 1), InvalidArgument);
  EXPECT_THROW(delaunay_refinement_sample({10, 0.5}, 1), InvalidArgument);
}

}  // namespace
}  // namespace stipple

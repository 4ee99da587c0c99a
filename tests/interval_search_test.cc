#include "adrcert/numerics/interval_search.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace adrcert {
namespace {

TEST(IntervalSearch, FindsAUnionOfIntervals) {
  // {x : 0.0123 < x < 0.456} ∪ {x : 7.89 < x < 12.3} ∪ {x > 4.56e4}, on [1e-4, 1e6].
  auto pred = [](double x) {
    return (x > 0.0123 && x < 0.456) || (x > 7.89 && x < 12.3) || x > 4.56e4;
  };
  LogScanOptions opt;
  const IntervalSet set = FindIntervalsLog(pred, opt);
  ASSERT_EQ(set.intervals.size(), 3u);
  const double lo[3] = {0.0123, 7.89, 4.56e4};
  const double hi[2] = {0.456, 12.3};
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(set.intervals[i].lo / lo[i], 1.0, 2e-10);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(*set.intervals[i].hi / hi[i], 1.0, 2e-10);
  EXPECT_FALSE(set.intervals[2].hi.has_value());
  EXPECT_FALSE(set.intervals[0].lo_at_range_start);
  // Reported ends are on the true side of the boundary.
  for (const Interval& iv : set.intervals) {
    EXPECT_TRUE(pred(iv.lo));
    if (iv.hi) {
      EXPECT_TRUE(pred(*iv.hi));
    }
  }
  EXPECT_FALSE(set.sup().has_value());
}

TEST(IntervalSearch, RangeStartAndEmptySet) {
  LogScanOptions opt;
  opt.lo = 1.0;
  opt.hi = 100.0;
  const IntervalSet a = FindIntervalsLog([](double x) { return x < 5.0; }, opt);
  ASSERT_EQ(a.intervals.size(), 1u);
  EXPECT_TRUE(a.intervals[0].lo_at_range_start);
  EXPECT_EQ(a.intervals[0].lo, 1.0);
  EXPECT_NEAR(*a.sup() / 5.0, 1.0, 2e-10);
  const IntervalSet b = FindIntervalsLog([](double) { return false; }, opt);
  EXPECT_TRUE(b.empty());
  EXPECT_EQ(b.range_lo, 1.0);
  EXPECT_EQ(b.range_hi, 100.0);
}

TEST(IntervalSearch, BisectLog) {
  EXPECT_NEAR(BisectLog([](double x) { return x < 3.0; }, 1.0, 10.0, 1e-12) / 3.0, 1.0, 2e-12);
}

TEST(IntervalSearch, ValidatesOptions) {
  LogScanOptions opt;
  opt.lo = 0.0;
  EXPECT_NE(opt.Validate().find("lo = 0"), std::string::npos) << opt.Validate();
  EXPECT_THROW(FindIntervalsLog([](double) { return true; }, opt), std::invalid_argument);
  opt = LogScanOptions{};
  opt.hi = opt.lo;
  EXPECT_NE(opt.Validate().find("hi"), std::string::npos);
  opt = LogScanOptions{};
  opt.points_per_decade = 0;
  EXPECT_NE(opt.Validate().find("points_per_decade"), std::string::npos);
  opt = LogScanOptions{};
  opt.relative_tolerance = 0.5;
  EXPECT_NE(opt.Validate().find("relative_tolerance"), std::string::npos);
  EXPECT_TRUE(LogScanOptions{}.Validate().empty());
}

}  // namespace
}  // namespace adrcert

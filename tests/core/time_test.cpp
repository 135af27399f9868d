#include "core/time.hpp"

#include <vector>

#include <gtest/gtest.h>

namespace rgbdlab {
namespace {

// the nearest stamp by brute force over every stamp (of two equally near, the later)
std::optional<NearestStamp> BruteForceNearest(const std::vector<TimestampNs>& stamps,
                                              TimestampNs t) {
  std::optional<NearestStamp> best;
  for (size_t i = 0; i < stamps.size(); ++i) {
    const TimestampNs d = stamps[i] > t ? stamps[i] - t : t - stamps[i];
    if (!best || d <= best->difference_ns) best = NearestStamp{i, d};
  }
  return best;
}

TEST(NearestInTime, FindsNothingInNoStamps) {
  EXPECT_FALSE(NearestInTime({}, 5).has_value());
}

TEST(NearestInTime, FindsTheExactStampWithNoDifference) {
  const auto nearest = NearestInTime({10, 20, 30}, 20);
  ASSERT_TRUE(nearest.has_value());
  EXPECT_EQ(nearest->index, 1u);
  EXPECT_EQ(nearest->difference_ns, 0);
}

TEST(NearestInTime, TakesTheLaterOfTwoEquallyNearStamps) {
  const auto nearest = NearestInTime({10, 20}, 15);
  ASSERT_TRUE(nearest.has_value());
  EXPECT_EQ(nearest->index, 1u);
  EXPECT_EQ(nearest->difference_ns, 5);
}

TEST(NearestInTime, AgreesWithABruteForceSearchBeforeBetweenAndAfterTheStamps) {
  const std::vector<TimestampNs> stamps = {-7, 0, 3, 3, 10, 33'333'333, 66'666'667};
  for (TimestampNs t = -20; t <= 70'000'000; t += t < 100 ? 1 : 1'234'567) {
    const auto expected = BruteForceNearest(stamps, t);
    const auto nearest = NearestInTime(stamps, t);
    ASSERT_TRUE(nearest.has_value());
    EXPECT_EQ(nearest->difference_ns, expected->difference_ns) << "t = " << t;
    EXPECT_EQ(stamps[nearest->index], stamps[expected->index]) << "t = " << t;
  }
}

}  // namespace
}  // namespace rgbdlab

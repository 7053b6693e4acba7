// ParamCheck: every rule refuses NaN and the infinities, and its message names the parameter,
// the value and the allowed range (expectations written by hand).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <middleway_common/param_check.h>
#include <middleway_common/units.h>

using middleway::ParamCheck;

TEST(ParamCheck, RangeRefusesNanInfAndOutside) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {nan, inf, -inf, -3.6, 0.1}) {
    ParamCheck c;
    c.range("min_accel_mps2", bad, -3.5, 0.0);
    EXPECT_FALSE(c.ok()) << bad;
  }
  ParamCheck good;
  good.range("min_accel_mps2", -3.5, -3.5, 0.0).range("x", 0.0, -3.5, 0.0);
  EXPECT_TRUE(good.ok());
}

TEST(ParamCheck, MessageNamesParameterValueAndRange) {
  ParamCheck c;
  c.range("min_accel_mps2", std::numeric_limits<double>::quiet_NaN(), -3.5, 0.0);
  EXPECT_EQ(c.message(), "parameter 'min_accel_mps2' = nan: must be a finite number in [-3.5, 0]");
}

TEST(ParamCheck, AboveExcludesTheLowerBound) {
  ParamCheck c;
  c.above("total_timeout_s", 0.0, 0.0, 60.0);
  EXPECT_EQ(c.message(), "parameter 'total_timeout_s' = 0: must be a finite number in (0, 60]");
  ParamCheck ok;
  ok.above("total_timeout_s", 0.5, 0.0, 60.0);
  EXPECT_TRUE(ok.ok());
}

TEST(ParamCheck, IntegerRequireAndMergeCollectEverything) {
  ParamCheck a;
  a.integer("bus", 2, 0, 1).require(false, "min_accel_mps2 must be below max_accel_mps2");
  ParamCheck b;
  b.finite("k", -std::numeric_limits<double>::infinity());
  a.merge(b);
  ASSERT_EQ(a.errors().size(), 3u);
  EXPECT_EQ(a.errors()[0], "parameter 'bus' = 2: must be a whole number in [0, 1]");
  EXPECT_EQ(a.errors()[2], "parameter 'k' = -inf: must be a finite number");
}

TEST(Units, ExactDefinitions) {
  // 1 mile = 1609.344 m exactly; 1 mph = 1609.344 / 3600 m/s = 0.44704 m/s exactly.
  EXPECT_DOUBLE_EQ(middleway::units::kMpsPerMph, 0.44704);
  EXPECT_DOUBLE_EQ(middleway::units::kMphPerMps * 0.44704, 1.0);
  EXPECT_DOUBLE_EQ(middleway::units::kMpsPerKph * 3.6, 1.0);
}

// The primitive predicates are written once over the number type; these tests
// run the same expectations for every number type csgen computes with.

#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "csgen/kernel/interval.h"
#include "csgen/kernel/mpfi_interval.h"
#include "csgen/kernel/point.h"

namespace csgen {
namespace {

template <class NT>
struct Num;
template <>
struct Num<Rational> {
  static Rational make(const Rational& q) { return q; }
};
template <>
struct Num<Interval> {
  static Interval make(const Rational& q) { return to_interval(q); }
};
template <>
struct Num<MpfiInterval> {
  static MpfiInterval make(const Rational& q) { return MpfiInterval(q, 128); }
};

template <class NT>
Point2<NT> P(long x, long y, long den = 1) {
  return {Num<NT>::make(ratio(x, den)), Num<NT>::make(ratio(y, den))};
}

template <class NT>
class PrimitiveTest : public ::testing::Test {
 protected:
  RoundingGuard guard_;  // interval arithmetic needs rounding towards +inf
};
using NumberTypes = ::testing::Types<Rational, Interval, MpfiInterval>;
TYPED_TEST_SUITE(PrimitiveTest, NumberTypes);

TYPED_TEST(PrimitiveTest, OrientationSigns) {
  using NT = TypeParam;
  // (0,0) -> (1,0) -> (0,1) turns left: cross((1,0),(0,1)) = 1.
  EXPECT_EQ(sign_of(orientation_det(P<NT>(0, 0), P<NT>(1, 0), P<NT>(0, 1))), Sign::Positive);
  EXPECT_EQ(sign_of(orientation_det(P<NT>(0, 0), P<NT>(0, 1), P<NT>(1, 0))), Sign::Negative);
  // Collinear points with exactly representable coordinates: certainly zero.
  EXPECT_EQ(sign_of(orientation_det(P<NT>(0, 0), P<NT>(1, 1), P<NT>(3, 3))), Sign::Zero);
}

TYPED_TEST(PrimitiveTest, DotSignsTellBetweenness) {
  using NT = TypeParam;
  // (2,0) lies strictly between (0,0) and (4,0): (0-2)(4-2) = -4 < 0.
  EXPECT_EQ(sign_of(dot_det(P<NT>(2, 0), P<NT>(0, 0), P<NT>(4, 0))), Sign::Negative);
  // (5,0) is beyond (4,0): (0-5)(4-5) = 5 > 0.
  EXPECT_EQ(sign_of(dot_det(P<NT>(5, 0), P<NT>(0, 0), P<NT>(4, 0))), Sign::Positive);
  // At an endpoint the product is exactly 0.
  EXPECT_EQ(sign_of(dot_det(P<NT>(4, 0), P<NT>(0, 0), P<NT>(4, 0))), Sign::Zero);
}

TYPED_TEST(PrimitiveTest, RaySide) {
  using NT = TypeParam;
  // Direction (1, 0) from the origin: (3, 2) is on its left, (3, -2) on its right.
  EXPECT_EQ(sign_of(ray_side_det(P<NT>(0, 0), 1, 0, P<NT>(3, 2))), Sign::Positive);
  EXPECT_EQ(sign_of(ray_side_det(P<NT>(0, 0), 1, 0, P<NT>(3, -2))), Sign::Negative);
  // Direction (1, 2): (1, 2) lies on the line.
  EXPECT_EQ(sign_of(ray_side_det(P<NT>(0, 0), 1, 2, P<NT>(1, 2))), Sign::Zero);
}

TEST(IntervalFilter, NearDegenerateOrientationIsUncertainInDoublesExactInRationals) {
  RoundingGuard guard;
  // (0,0), (1,0), (1/3, 10^-40): the orientation is 10^-40 > 0; the double
  // enclosure of 10^-40 is tiny but positive, so doubles already decide.
  Rational tiny("1/10000000000000000000000000000000000000000");
  Point2<Rational> a{0, 0}, b{1, 0}, c{ratio(1, 3), tiny};
  EXPECT_EQ(sign_of(orientation_det(a, b, c)), Sign::Positive);
  // Three exactly collinear points whose coordinates are not doubles: the
  // double enclosure of the zero determinant straddles 0 (Uncertain) and only
  // exact rationals can say Zero.
  Point2<Rational> p{ratio(1, 3), ratio(1, 7)}, q{ratio(2, 3), ratio(2, 7)}, r{Rational(1), ratio(3, 7)};
  EXPECT_EQ(sign_of(orientation_det(p, q, r)), Sign::Zero);  // exactly collinear
  auto I = [](const Point2<Rational>& x) { return Point2<Interval>{to_interval(x.x), to_interval(x.y)}; };
  EXPECT_EQ(sign_of(orientation_det(I(p), I(q), I(r))), Sign::Uncertain);
}

TEST(Intervals, ToIntervalEnclosesTheRationalTightly) {
  const Rational tenth(1, 10);
  Interval i = to_interval(tenth);
  EXPECT_LE(rational_from_double(i.inf()), tenth);
  EXPECT_GE(rational_from_double(i.sup()), tenth);
  EXPECT_EQ(std::nextafter(i.inf(), 1.0), i.sup());  // one ulp wide: 1/10 is not a double
  Interval exact = to_interval(ratio(3, 4));      // 3/4 is a double
  EXPECT_EQ(exact.inf(), exact.sup());
}

TEST(Mpfi, EnclosuresAndSigns) {
  MpfiInterval third(ratio(1, 3), 128);
  EXPECT_TRUE(third.contains(ratio(1, 3)));
  EXPECT_LT(third.width(), 1e-37);  // 128 bits: width about 2^-129
  EXPECT_EQ(sign_of(third), Sign::Positive);
  MpfiInterval straddle(-1.0, 1.0, 64);
  EXPECT_EQ(sign_of(straddle), Sign::Uncertain);
  EXPECT_EQ(sign_of(MpfiInterval(Rational(0), 64)), Sign::Zero);
  // (1/3) * 3 - 1 contains 0 but is not [0, 0]: uncertain.
  MpfiInterval r = third * MpfiInterval(Rational(3), 128) - MpfiInterval(Rational(1), 128);
  EXPECT_TRUE(r.contains(Rational(0)));
  EXPECT_EQ(sign_of(r), Sign::Uncertain);
  // Results take the larger precision.
  EXPECT_EQ((MpfiInterval(Rational(1), 64) + MpfiInterval(Rational(1), 256)).precision(), 256);
  // Exact endpoints enclose the value.
  EXPECT_LE(third.lower_exact(), ratio(1, 3));
  EXPECT_GE(third.upper_exact(), ratio(1, 3));
}

TEST(Mpfi, PiAndAtan2) {
  MpfiInterval pi = MpfiInterval::pi(128);
  // M_PI is the double nearest pi, which lies below pi.
  EXPECT_EQ(pi.lower(), M_PI);
  EXPECT_EQ(pi.upper(), std::nextafter(M_PI, 4.0));
  EXPECT_LT(pi.width(), 1e-37);
  // atan2(1, 1) = pi / 4.
  MpfiInterval quarter = atan2(MpfiInterval(Rational(1), 128), MpfiInterval(Rational(1), 128));
  MpfiInterval diff = quarter * MpfiInterval(Rational(4), 128) - pi;
  EXPECT_LT(diff.upper() - diff.lower(), 1e-30);
  EXPECT_TRUE(diff.contains(Rational(0)));
}

TEST(MpfiInterval, AWorkerThreadLeavesNoCacheBehind) {
  // `make sanitize` found MPFR's per-thread cache of pi (which atan2 needs)
  // leaking from every worker thread of the generator: LeakSanitizer
  // reports it when such a thread ends without release_thread_caches().
  // Under the sanitizer builds (CI's `make sanitize-quick` runs this test)
  // this thread's cache is checked at exit; everywhere its result is.
  MpfiInterval quarter(Rational(0), 128);
  std::thread worker([&] {
    quarter = atan2(MpfiInterval(Rational(1), 200), MpfiInterval(Rational(1), 200));
    release_thread_caches();
  });
  worker.join();
  // atan2(1, 1) = pi / 4, at the worker's 200 bits.
  EXPECT_NEAR(quarter.lower(), M_PI / 4, 1e-15);
  EXPECT_LT(quarter.width(), 1e-55);
}

}  // namespace
}  // namespace csgen

// The primitive predicates are written once over the number type; these tests
// run the same expectations for every number type csgen computes with.

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <CGAL/gmpxx.h>
#include <mpfr.h>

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

// to_interval and to_double take a double-only path when the numerator and
// denominator are doubles (at most 2^53). It must give what the MPFR path
// gives: CGAL's tightest enclosure [round down, round up], and the nearest
// double (ties to even) - inside an interval RoundingGuard (rounding up) as
// well as outside it. Numerators and denominators are drawn on both sides
// of 2^53 (so both paths run), with powers of two (exact quotients) mixed in.
namespace {
Rational drawn_rational() {
  auto part = [](bool denominator) {
    const int chunks = *rc::gen::inRange(1, 6);  // 16 to 80 bits
    mpz_class v = 0;
    for (int c = 0; c < chunks; ++c) v = v * 65536 + *rc::gen::inRange(0, 65536);
    if (*rc::gen::inRange(0, 4) == 0) v = mpz_class(1) << *rc::gen::inRange(0, 60);  // a power of two
    if (denominator && v == 0) v = 1;
    return v;
  };
  mpz_class n = part(false), d = part(true);
  if (*rc::gen::arbitrary<bool>()) n = -n;
  Rational q(n, d);
  q.canonicalize();
  return q;
}
double mpfr_nearest(const Rational& q) {
  mpfr_t f;
  mpfr_init2(f, 53);
  mpfr_set_q(f, q.get_mpq_t(), MPFR_RNDN);
  const double d = mpfr_get_d(f, MPFR_RNDN);
  mpfr_clear(f);
  return d;
}
}  // namespace

RC_GTEST_PROP(Intervals, ToIntervalIsCgalsTightestEnclosureOnEveryPath, ()) {
  const Rational q = drawn_rational();
  double n, d;
  RC_CLASSIFY(detail::exact_double_ratio(q, n, d), "double ratio");
  const std::pair<double, double> reference = CGAL::to_interval(q);  // (MPFR)
  const Interval outside = to_interval(q);
  RC_ASSERT(outside.inf() == reference.first);
  RC_ASSERT(outside.sup() == reference.second);
  RoundingGuard guard;  // rounding towards +inf, as inside every interval computation
  const Interval inside = to_interval(q);
  RC_ASSERT(inside.inf() == reference.first);
  RC_ASSERT(inside.sup() == reference.second);
}

RC_GTEST_PROP(Rationals, ToDoubleIsTheNearestDoubleOnEveryPath, ()) {
  const Rational q = drawn_rational();
  const double reference = mpfr_nearest(q);
  RC_ASSERT(to_double(q) == reference);
  RoundingGuard guard;  // the double-only path must not round up here
  RC_ASSERT(to_double(q) == reference);
}

TEST(Rationals, ToDoubleRoundsTiesToEven) {
  // (2^53 + 1) / 1 lies halfway between the doubles 2^53 and 2^53 + 2: ties
  // to even gives 2^53. Its numerator is past 2^53, so MPFR decides; 1/3 and
  // 2/3 have exact parts and round to nearest: 1/3 = 0x1.5555555555555p-2
  // (the next digit 5 < 8: down), 2/3 = 0x1.5555555555555p-1 (down likewise).
  EXPECT_EQ(to_double(Rational((mpz_class(1) << 53) + 1)), std::ldexp(1.0, 53));
  EXPECT_EQ(to_double(ratio(1, 3)), 0x1.5555555555555p-2);
  EXPECT_EQ(to_double(ratio(2, 3)), 0x1.5555555555555p-1);
  EXPECT_EQ(to_double(ratio(-7, 4)), -1.75);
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

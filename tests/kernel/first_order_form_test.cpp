// First-order forms in one parameter (kernel/first_order_form.h), for each
// interval type they are used with: hand-derived ranges, and the enclosure
// property against exact rational evaluation.

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>

#include "csgen/kernel/first_order_form.h"
#include "csgen/kernel/interval.h"
#include "csgen/kernel/mpfi_interval.h"
#include "csgen/kernel/point.h"
#include "form_enclosure.h"

namespace csgen::form_testing {
template <>
struct Ops<Interval> {
  static Interval hull(const Rational& lo, const Rational& hi) { return Interval(to_interval(lo).inf(), to_interval(hi).sup()); }
  static Rational lower(const Interval& v) { return rational_from_double(v.inf()); }
  static Rational upper(const Interval& v) { return rational_from_double(v.sup()); }
};
template <>
struct Ops<MpfiInterval> {
  static MpfiInterval hull(const Rational& lo, const Rational& hi) { return MpfiInterval(lo, hi, 128); }
  static Rational lower(const MpfiInterval& v) { return rational_from_double(v.lower()); }
  static Rational upper(const MpfiInterval& v) { return rational_from_double(v.upper()); }
};
}  // namespace csgen::form_testing

namespace csgen {
namespace {
using form_testing::form;
using form_testing::Ops;
using form_testing::parameter;

template <class I>
class FirstOrderFormTest : public ::testing::Test {
 protected:
  RoundingGuard guard_;  // double intervals need rounding towards +inf
};
using IntervalTypes = ::testing::Types<Interval, MpfiInterval>;
TYPED_TEST_SUITE(FirstOrderFormTest, IntervalTypes);

TYPED_TEST(FirstOrderFormTest, AProductKeepsItsFirstOrderTermExact) {
  using I = TypeParam;
  // x = 1 + s, y = 1 - s over s in [-1, 1]: x y = 1 - s^2 takes [0, 1].
  // The product of the two ranges, [0, 2] [0, 2] = [0, 4], is what
  // independent intervals give; the form gives 1 + 0 s - [0, 1] = [0, 1].
  const FormParameter<I> p = parameter<I>(-1, 1);
  const FirstOrderForm<I> x = form<I>(1, 1, 0, p), y = form<I>(1, -1, 0, p);
  const I xy = (x * y).range();
  EXPECT_LE(Ops<I>::lower(xy), 0);
  EXPECT_GE(Ops<I>::upper(xy), 1);
  EXPECT_LE(Ops<I>::upper(xy), Rational(1001, 1000));
  EXPECT_GE(Ops<I>::lower(xy), Rational(-1, 1000));
}

TYPED_TEST(FirstOrderFormTest, ALinkSlidingAlongAnEdgeKeepsItsSide) {
  using I = TypeParam;
  // A's edge from (2, 0) to (0, 2) lies on x + y = 2. A chain vertex
  // sliding along x + y = 2.2, P(s) = (0.6 + s, 1.6 - s) for s in
  // [-0.5, 0.5], has orientation cross((0,2) - (2,0), P - (2,0))
  // = -2 P.y - 2 (P.x - 2) = 4 - 2 (P.x + P.y) = -0.4 everywhere. Its
  // hull box [0.1, 1.1] x [1.1, 2.1] gives x + y in [1.2, 3.2] and the
  // orientation in [-2.4, 1.6]: undecided. The forms keep -0.4.
  const FormParameter<I> p = parameter<I>(Rational(-1, 2), Rational(1, 2));
  const Point2<FirstOrderForm<I>> P{form<I>(Rational(6, 10), 1, 0, p), form<I>(Rational(16, 10), -1, 0, p)};
  auto fixed = [](long x, long y) {
    return Point2<FirstOrderForm<I>>{FirstOrderForm<I>::constant(Ops<I>::hull(x, x)),
                                     FirstOrderForm<I>::constant(Ops<I>::hull(y, y))};
  };
  const I o = orientation_det(fixed(2, 0), fixed(0, 2), P).range();
  EXPECT_LT(Ops<I>::upper(o), 0);
  EXPECT_LE(Ops<I>::lower(o), Rational(-4, 10));
  EXPECT_GE(Ops<I>::upper(o), Rational(-4, 10));
  // The same through the hull: the sign is not certain.
  const Point2<I> hull{Ops<I>::hull(Rational(1, 10), Rational(11, 10)), Ops<I>::hull(Rational(11, 10), Rational(21, 10))};
  const I oh = orientation_det(Point2<I>{I(2), I(0)}, Point2<I>{I(0), I(2)}, hull);
  EXPECT_LT(Ops<I>::lower(oh), 0);
  EXPECT_GT(Ops<I>::upper(oh), 0);
}

RC_GTEST_PROP(FirstOrderForm, EnclosesEveryConfigurationInDoubleIntervals, ()) {
  RoundingGuard guard;
  form_testing::enclosure_holds<Interval>();
}
RC_GTEST_PROP(FirstOrderForm, EnclosesEveryConfigurationInMpfi, ()) { form_testing::enclosure_holds<MpfiInterval>(); }
}  // namespace
}  // namespace csgen

// The parametric Krawczyk test on a path known in closed form.
//
// Unknowns q = (x, y); G(q, s) = (x^2 + y^2 - 1, y - s x): row 0 constant in
// s (p0 = p1), row 1 blended from p0 = y to p1 = y - x. Its zero is
//   q(s) = (1, s) / sqrt(1 + s^2),
// the unit circle from (1, 0) at s = 0 to (1, 1)/sqrt 2 at s = 1.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>

#include "csgen/motion/parametric_krawczyk.h"

namespace csgen {
namespace {

// With `curved`, row 1's p1 is y - x + (x^2 + y^2 - 1): the same zero (the
// added term vanishes on the circle), but p1's Hessian differs from p0's, so
// G_q's expansion in s - s_mid has a quadratic term.
PathSegment circle_segment(bool curved = false) {
  QuadraticPolynomial circle, y, y_minus_x;
  circle.add_quadratic(0, 0, Rational(1));
  circle.add_quadratic(1, 1, Rational(1));
  circle.add_constant(Rational(-1));
  y.add_linear(1, Rational(1));
  y_minus_x.add_linear(1, Rational(1));
  y_minus_x.add_linear(0, Rational(-1));
  if (curved) {
    y_minus_x.add_quadratic(0, 0, Rational(1));
    y_minus_x.add_quadratic(1, 1, Rational(1));
    y_minus_x.add_constant(Rational(-1));
  }
  PathSegment seg;
  seg.rows.push_back({circle, circle, "circle"});
  seg.rows.push_back({y, y_minus_x, "y = s x"});
  return seg;
}

std::array<double, 2> zero_at(double s) { return {1 / std::sqrt(1 + s * s), s / std::sqrt(1 + s * s)}; }

// The secant tube over [a, b] with half-widths r.
Tube secant_tube(double a, double b, std::array<double, 2> r) {
  Tube t;
  t.s_lo = a;
  t.s_hi = b;
  const auto qa = zero_at(a), qb = zero_at(b);
  for (int i = 0; i < 2; ++i) {
    t.centre.push_back(0.5 * (qa[i] + qb[i]));
    t.tangent.push_back((qb[i] - qa[i]) / (b - a));
    t.radius.push_back(r[i]);
  }
  return t;
}

TEST(ParametricKrawczyk, ProvesAQuarterOfTheArcInOnePieceAndEnclosesTheKnownZero) {
  // Over s in [0, 1/4] the secant from (1, 0) to (0.970, 0.243) strays from
  // the arc by at most the sagitta at s = 1/8: q(1/8) = (0.99228, 0.12403),
  // the secant's middle (0.98507, 0.12127), a deviation of (0.0072, 0.0028).
  // A tube of half-widths (0.02, 0.01), about three times that, holds the arc.
  const PathSegment seg = circle_segment();
  const Tube tube = secant_tube(0, 0.25, {0.02, 0.01});
  const std::optional<std::vector<double>> Y = tube_preconditioner(seg, tube);
  ASSERT_TRUE(Y.has_value());
  const ParametricResult r = parametric_krawczyk(seg, tube, *Y);
  ASSERT_TRUE(r.passed) << "contraction " << r.contraction;
  EXPECT_LT(r.contraction, 1.0);
  // K encloses q(s) - x~(s) for every s of the piece: at nine of them the
  // known zero lies in x~(s) + K (the deviations are ~1e-3, far from the
  // bounds' rounding).
  for (int k = 0; k <= 8; ++k) {
    const double s = 0.25 * k / 8;
    const auto q = zero_at(s);
    for (int i = 0; i < 2; ++i) {
      const double off = q[i] - (tube.centre[i] + (s - tube.s_mid()) * tube.tangent[i]);
      EXPECT_GE(off, r.image.lo[i]) << "s = " << s << ", coordinate " << i;
      EXPECT_LE(off, r.image.hi[i]) << "s = " << s << ", coordinate " << i;
    }
  }
}

// A centre line given as short decimals (what graph files write): the
// tube stands for the decimals, not for the doubles nearest them. The
// quarter arc's secant, from (1, 0) to (0.970143, 0.242536) over s in
// [0, 1/4], rounded to 3 places: c = (0.985, 0.121) (from 0.985071,
// 0.121268) and t = (-0.119, 0.970) (from -0.119428, 0.970143), moves the
// line by at most 3e-4 per coordinate and the tangent term by 4.3e-4 |s -
// 1/8| <= 5.4e-5: inside the tube's half-widths (0.02, 0.01) with room, so
// the test still passes; and the exact tube at s_mid is the decimal c +- r.
TEST(ParametricKrawczyk, ATubeOfShortDecimalsStandsForTheDecimals) {
  const PathSegment seg = circle_segment();
  Tube tube = secant_tube(0, 0.25, {0.02, 0.01});
  for (int i = 0; i < 2; ++i) {
    tube.centre[std::size_t(i)] = *round_to_decimal(tube.centre[std::size_t(i)], 3);
    tube.tangent[std::size_t(i)] = *round_to_decimal(tube.tangent[std::size_t(i)], 3);
  }
  tube.centre_places = {3, 3};
  tube.tangent_places = {3, 3};
  EXPECT_EQ(line_number_exact(tube.centre, tube.centre_places, 0), ratio(985, 1000));
  EXPECT_EQ(line_number_exact(tube.centre, tube.centre_places, 1), ratio(121, 1000));
  EXPECT_EQ(line_number_exact(tube.tangent, tube.tangent_places, 0), ratio(-119, 1000));
  EXPECT_EQ(line_number_exact(tube.tangent, tube.tangent_places, 1), ratio(970, 1000));
  // 0.985 is no double: the double stands for it, and the box is exact.
  EXPECT_NE(rational_from_double(tube.centre[0]), ratio(985, 1000));
  const Box at_mid = tube_at_exact(tube, Rational(1, 8));
  EXPECT_EQ(at_mid.lo[0], ratio(985, 1000) - rational_from_double(0.02));
  EXPECT_EQ(at_mid.hi[1], ratio(121, 1000) + rational_from_double(0.01));
  const std::optional<std::vector<double>> Y = tube_preconditioner(seg, tube);
  ASSERT_TRUE(Y.has_value());
  const ParametricResult r = parametric_krawczyk(seg, tube, *Y);
  EXPECT_TRUE(r.passed) << "contraction " << r.contraction;
  // The MPFI form reads the decimals exactly and passes as well.
  EXPECT_TRUE(parametric_krawczyk(seg, tube, *Y, 113).passed);
}

// The boxes drawn from a tube use the decimal, not the double nearest it.
// d = double(0.1) = 0.1000000000000000055..., 5.55e-18 above the decimal
// 0.1; with a radius r = 2^-60 (8.7e-19) the point d lies outside the
// decimal tube [0.1 - r, 0.1 + r] but inside the double's [d - r, d + r].
TEST(ParametricKrawczyk, TubeBoxesUseTheDecimalNotItsDouble) {
  Tube decimal;
  decimal.s_lo = 0;
  decimal.s_hi = 1;
  decimal.centre = {0.1};
  decimal.tangent = {0};
  decimal.radius = {std::ldexp(1.0, -60)};
  Tube binary = decimal;
  decimal.centre_places = {1};
  const DoubleBox point{{0.1}, {0.1}};
  EXPECT_TRUE(inside_tube_at(point, binary, 0.5));
  EXPECT_FALSE(inside_tube_at(point, decimal, 0.5));
  // The hull holds the decimal tube (its bounds rounded outwards).
  const DoubleBox hull = tube_hull(decimal);
  EXPECT_LE(rational_from_double(hull.lo[0]), ratio(1, 10) - rational_from_double(decimal.radius[0]));
  EXPECT_GE(rational_from_double(hull.hi[0]), ratio(1, 10) + rational_from_double(decimal.radius[0]));
  EXPECT_EQ(tube_at_exact(decimal, Rational(1, 2)).hi[0], ratio(1, 10) + rational_from_double(decimal.radius[0]));
}

TEST(ParametricKrawczyk, ItsImageHoldsTheNewtonMapOfEveryPointOfTheTube) {
  // By the mean value theorem x - x~ - Y G(x, s) = -Y G(x~, s) + (I - Y J)(x - x~)
  // with J a Jacobian at some point between x~ and x: whatever the test
  // decides, its K must hold that value for every s of the piece and every x
  // in the tube at s (the property that makes K an enclosure). Checked at the
  // tube's corners and centres on a grid of s, on the whole arc with a fat
  // tube (where G_q changes most along the piece, so a wrong expansion of
  // it in s - s_mid shows) and on the quarter; for both forms of row 1.
  for (bool curved : {false, true})
  for (const Tube& tube : {secant_tube(0, 1, {0.15, 0.3}), secant_tube(0, 0.25, {0.02, 0.01})}) {
    const PathSegment seg = circle_segment(curved);
    const std::optional<std::vector<double>> Y = tube_preconditioner(seg, tube);
    ASSERT_TRUE(Y.has_value());
    const ParametricResult r = parametric_krawczyk(seg, tube, *Y);
    ASSERT_EQ(r.image.size(), 2u);
    for (int k = 0; k <= 16; ++k) {
      const double s = tube.s_lo + (tube.s_hi - tube.s_lo) * k / 16;
      for (int cx = -1; cx <= 1; ++cx)
        for (int cy = -1; cy <= 1; ++cy) {
          const double d[2] = {cx * tube.radius[0], cy * tube.radius[1]};
          std::vector<double> x(2);
          for (int i = 0; i < 2; ++i) x[std::size_t(i)] = tube.centre[i] + (s - tube.s_mid()) * tube.tangent[i] + d[i];
          const std::vector<double> g = evaluate(seg, x, s);
          for (int i = 0; i < 2; ++i) {
            const double v = d[i] - ((*Y)[std::size_t(2 * i)] * g[0] + (*Y)[std::size_t(2 * i + 1)] * g[1]);
            // (Evaluated in double: a margin of 1e-12 for its rounding.)
            EXPECT_GE(v, r.image.lo[std::size_t(i)] - 1e-12) << "s = " << s << ", corner " << cx << "," << cy;
            EXPECT_LE(v, r.image.hi[std::size_t(i)] + 1e-12) << "s = " << s << ", corner " << cx << "," << cy;
          }
        }
    }
  }
}

TEST(ParametricKrawczyk, FailsOnATubeBesideThePath) {
  // The same quarter tube moved by three half-widths in y: the arc runs
  // outside it (|y - y~| >= 0.03 - 0.01), so there is no zero in it for any
  // s, and the test must not pass.
  const PathSegment seg = circle_segment();
  Tube tube = secant_tube(0, 0.25, {0.02, 0.01});
  tube.centre[1] += 0.03;
  const std::optional<std::vector<double>> Y = tube_preconditioner(seg, tube);
  ASSERT_TRUE(Y.has_value());
  EXPECT_FALSE(parametric_krawczyk(seg, tube, *Y).passed);
}

TEST(ParametricKrawczyk, RefusesSizesThatDoNotMatch) {
  const PathSegment seg = circle_segment();
  Tube tube = secant_tube(0, 0.25, {0.02, 0.01});
  tube.radius.pop_back();
  EXPECT_FALSE(parametric_krawczyk(seg, tube, std::vector<double>(4, 1.0)).passed);
}

TEST(ParametricKrawczyk, EnclosesTheVelocityOverAPieceAndNarrowerOverItsParts) {
  // q(s) = (1, s) / sqrt(1 + s^2), so q'(s) = (-s, 1) / (1 + s^2)^(3/2):
  // over s in [0, 1/4], x' runs from 0 down to -0.25 / 1.0625^1.5 = -0.2283
  // and y' from 1 down to 1 / 1.0625^1.5 = 0.9131 (both monotone there).
  // The enclosure (over the tube's hull, the preconditioner at its centre)
  // must hold those values, and so must the one over the part s in
  // [0, 1/8], with the same preconditioner. The part's is much narrower:
  // this tube is fat (radii 0.02 and 0.01, against a y-motion of 0.24), and
  // over the whole piece y' is not signed (measured: [-0.014, 1.94]), over
  // the part it is ([0.60, 1.39]). That is what the mean value form next to
  // a changing end gets from its parts' own enclosures. (Narrower here, not
  // always inside the piece's: the iteration's stopping rule depends on the
  // data; the generator and the checker intersect the two.)
  const PathSegment seg = circle_segment();
  const Tube tube = secant_tube(0, 0.25, {0.02, 0.01});
  const std::optional<std::vector<double>> Y = tube_preconditioner(seg, tube);
  ASSERT_TRUE(Y.has_value());
  const std::optional<DoubleBox> whole = derivative_enclosure(seg, tube_hull(tube), 0, 0.25, *Y);
  const std::optional<DoubleBox> part = derivative_enclosure(seg, tube_hull(tube, 0, 0.125), 0, 0.125, *Y);
  ASSERT_TRUE(whole.has_value());
  ASSERT_TRUE(part.has_value());
  for (int k = 0; k <= 8; ++k) {
    const double s = 0.25 * k / 8, f = std::pow(1 + s * s, -1.5);
    EXPECT_LE(whole->lo[0], -s * f);
    EXPECT_GE(whole->hi[0], -s * f);
    EXPECT_LE(whole->lo[1], f);
    EXPECT_GE(whole->hi[1], f);
    if (s > 0.125) continue;
    EXPECT_LE(part->lo[0], -s * f);
    EXPECT_GE(part->hi[0], -s * f);
    EXPECT_LE(part->lo[1], f);
    EXPECT_GE(part->hi[1], f);
  }
  EXPECT_LT(part->hi[1] - part->lo[1], whole->hi[1] - whole->lo[1]);
  EXPECT_GT(part->lo[1], 0.0);
}

}  // namespace
}  // namespace csgen

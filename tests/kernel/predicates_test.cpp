// Composite contact predicates over the exact, filtered sign source.

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>

#include "csgen/kernel/contact_predicates.h"
#include "csgen/kernel/interval.h"
#include "csgen/kernel/predicate_stats.h"

namespace csgen {
namespace {

Rational r(long p, long q = 1) { return ratio(p, q); }
const Rational kTiny("1/10000000000000000000000000000000000000000");  // 1e-40

// Triangle A: v0 = (0,0), v1 = (6,0), v2 = (2,3), counter-clockwise.
// e0: v0 -> v1 (y = 0), e1: v1 -> v2, e2: v2 -> v0.
struct Fixture {
  Polygon triangle{{{0, 0}, {6, 0}, {2, 3}}};
  // A non-convex polygon: a block with a V notch in its top edge; v4 = (3, 3/2) is reflex.
  Polygon notch{{{0, 0}, {6, 0}, {6, 4}, {4, 4}, {3, r(3, 2)}, {2, 4}, {0, 4}}};
  Chain one{{r(1)}};  // link lengths do not matter to the sign source
};

Tri seg_in_open(const Polygon& poly, ExactPoint x, ExactPoint a, ExactPoint b) {
  Fixture f;
  std::vector<ExactPoint> pts{x, a, b};
  ExactSigns s(poly, f.one, pts);
  return in_open_segment(s, vertex_b(0), vertex_b(1), vertex_b(2));
}

TEST(ContactPredicates, PointInOpenSegment) {
  Fixture f;
  EXPECT_EQ(seg_in_open(f.triangle, {1, 1}, {0, 0}, {2, 2}), Tri::True);
  EXPECT_EQ(seg_in_open(f.triangle, {2, 2}, {0, 0}, {2, 2}), Tri::False);  // endpoint: not open
  EXPECT_EQ(seg_in_open(f.triangle, {3, 3}, {0, 0}, {2, 2}), Tri::False);  // beyond
  // 10^-40 off the segment is not on it; exactly on it is.
  EXPECT_EQ(seg_in_open(f.triangle, {r(1, 3), kTiny}, {0, 0}, {1, 0}), Tri::False);
  EXPECT_EQ(seg_in_open(f.triangle, {r(1, 3), 0}, {0, 0}, {1, 0}), Tri::True);
}

TEST(ContactPredicates, NearDegenerateCasesGoToTheExactStage) {
  Fixture f;
  predicate_stats().reset();
  // (1/3, 1/7), (2/3, 2/7), (1, 3/7) are collinear; no coordinate is a double.
  EXPECT_EQ(seg_in_open(f.triangle, {r(2, 3), r(2, 7)}, {r(1, 3), r(1, 7)}, {1, r(3, 7)}), Tri::True);
  const PredicateStats& st = predicate_stats();
  EXPECT_EQ(st.counts[int(PredicateKind::Orientation)][int(FilterStage::Exact)], 1u);
  EXPECT_EQ(st.counts[int(PredicateKind::Dot)][int(FilterStage::Interval)], 1u);
  // An easy case is decided by the interval stage alone.
  predicate_stats().reset();
  EXPECT_EQ(seg_in_open(f.triangle, {5, 5}, {0, 0}, {1, 0}), Tri::False);
  EXPECT_EQ(predicate_stats().stage_total(FilterStage::Exact), 0u);
  EXPECT_EQ(predicate_stats().stage_total(FilterStage::Interval), 1u);
}

TEST(ContactPredicates, CollinearOverlapOfPositiveLength) {
  Fixture f;
  auto overlap = [&](ExactPoint a, ExactPoint b, ExactPoint p, ExactPoint q) {
    std::vector<ExactPoint> pts{a, b, p, q};
    ExactSigns s(f.triangle, f.one, pts);
    return collinear_overlap(s, vertex_b(0), vertex_b(1), vertex_b(2), vertex_b(3));
  };
  EXPECT_EQ(overlap({0, 0}, {4, 0}, {3, 0}, {6, 0}), Tri::True);   // [3, 4]
  EXPECT_EQ(overlap({0, 0}, {4, 0}, {4, 0}, {6, 0}), Tri::False);  // a single point
  EXPECT_EQ(overlap({0, 0}, {4, 0}, {6, 0}, {-1, 0}), Tri::True);  // contains, reversed
  EXPECT_EQ(overlap({0, 0}, {4, 0}, {1, kTiny}, {3, 0}), Tri::False);  // not collinear by 1e-40
}

TEST(ContactPredicates, ClosedSegmentIntersection) {
  Fixture f;
  auto meet = [&](ExactPoint p, ExactPoint q, ExactPoint a, ExactPoint b) {
    std::vector<ExactPoint> pts{p, q, a, b};
    ExactSigns s(f.triangle, f.one, pts);
    return segments_intersect(s, vertex_b(0), vertex_b(1), vertex_b(2), vertex_b(3));
  };
  EXPECT_EQ(meet({0, 0}, {2, 2}, {0, 2}, {2, 0}), Tri::True);    // proper crossing
  EXPECT_EQ(meet({0, 0}, {2, 2}, {2, 2}, {3, 0}), Tri::True);    // shared endpoint
  EXPECT_EQ(meet({0, 0}, {2, 0}, {1, 0}, {1, 5}), Tri::True);    // T junction
  EXPECT_EQ(meet({0, 0}, {2, 0}, {3, 0}, {5, 0}), Tri::False);   // collinear, apart
  EXPECT_EQ(meet({0, 0}, {2, 0}, {2, 0}, {5, 0}), Tri::True);    // collinear, touching
  EXPECT_EQ(meet({0, 0}, {2, 0}, {1, kTiny}, {1, 5}), Tri::False);  // misses by 1e-40
}

TEST(ContactPredicates, StrictlyInsideIncludingVertexOnTheHorizontalRay) {
  Fixture f;
  auto inside = [&](const Polygon& poly, ExactPoint x) {
    std::vector<ExactPoint> pts{x};
    ExactSigns s(poly, f.one, pts);
    return strictly_inside(s, vertex_b(0));
  };
  EXPECT_EQ(inside(f.triangle, {2, 1}), Tri::True);
  EXPECT_EQ(inside(f.triangle, {7, 1}), Tri::False);
  // y = 3 passes through v2 = (2, 3): the horizontal ray is unusable, another direction decides.
  EXPECT_EQ(inside(f.triangle, {1, 3}), Tri::False);
  // The notch: (3, 3) is in the V (outside A), (3, 1) below its tip (inside A);
  // y = 4 runs along the notch's rims at v3 and v5.
  EXPECT_EQ(inside(f.notch, {3, 3}), Tri::False);
  EXPECT_EQ(inside(f.notch, {3, 1}), Tri::True);
  EXPECT_EQ(inside(f.notch, {1, 2}), Tri::True);
  EXPECT_EQ(inside(f.notch, {5, 5}), Tri::False);
  EXPECT_EQ(inside(f.notch, {r(1, 2), 4 - kTiny}), Tri::True);
}

Penetration penetration(const Polygon& poly, ExactPoint p, ExactPoint q) {
  Fixture f;
  std::vector<ExactPoint> pts{p, q};
  ExactSigns s(poly, f.one, pts);
  return link_meets_interior(s, 0, 1);
}

TEST(ContactPredicates, LinkMeetsInteriorAndSaysWhere) {
  Fixture f;
  using K = Penetration::Kind;
  // Along the boundary or touching it from outside: free.
  EXPECT_EQ(penetration(f.triangle, {-1, 0}, {7, 0}).result, Tri::False);    // along e0, past both ends
  EXPECT_EQ(penetration(f.triangle, {0, 3}, {4, 3}).result, Tri::False);     // through apex v2, outside
  EXPECT_EQ(penetration(f.triangle, {3, 0}, {3, -2}).result, Tri::False);    // end on e0, pointing out
  EXPECT_EQ(penetration(f.triangle, {0, 0}, {-1, 5}).result, Tri::False);    // end at v0, pointing out
  // Crossing an edge properly: (-1, 1) to (3/2, 1) crosses e2 (from (2,3) to (0,0)).
  Penetration c = penetration(f.triangle, {-1, 1}, {r(3, 2), 1});
  EXPECT_EQ(c.result, Tri::True);
  EXPECT_EQ(c.kind, K::CrossesEdge);
  EXPECT_EQ(c.a_element, 2);
  // Through apex v2 and down into A.
  Penetration v = penetration(f.triangle, {2, 4}, {2, r(3, 2)});
  EXPECT_EQ(v.kind, K::ThroughVertex);
  EXPECT_EQ(v.a_element, 2);
  // End on e0 pointing up into A.
  Penetration e = penetration(f.triangle, {3, 0}, {3, 2});
  EXPECT_EQ(e.kind, K::EndOnEdgeInward);
  EXPECT_EQ(e.a_element, 0);
  EXPECT_EQ(e.b_vertex, 0);
  // End at v1 = (6, 0) pointing into the corner.
  Penetration w = penetration(f.triangle, {6, 0}, {4, 1});
  EXPECT_EQ(w.kind, K::EndAtVertexInward);
  EXPECT_EQ(w.a_element, 1);
  // Wholly inside.
  Penetration i = penetration(f.triangle, {1, r(1, 2)}, {3, r(1, 2)});
  EXPECT_EQ(i.kind, K::EndInside);
  // 1e-40 above e0 is inside; 1e-40 below is outside.
  EXPECT_EQ(penetration(f.triangle, {1, kTiny}, {5, kTiny}).result, Tri::True);
  EXPECT_EQ(penetration(f.triangle, {1, -kTiny}, {5, -kTiny}).result, Tri::False);
}

TEST(ContactPredicates, ReflexVertexOfTheNotch) {
  Fixture f;
  // Through the notch tip v4 = (3, 3/2) horizontally: A is on both sides below
  // the V, so a horizontal link through the reflex tip enters A.
  Penetration h = penetration(f.notch, {2, r(3, 2)}, {4, r(3, 2)});
  EXPECT_EQ(h.result, Tri::True);
  // Vertically down into the V from above, ending at the tip: free.
  EXPECT_EQ(penetration(f.notch, {3, 5}, {3, r(3, 2)}).result, Tri::False);
  // Continuing below the tip enters A.
  EXPECT_EQ(penetration(f.notch, {3, 5}, {3, 1}).result, Tri::True);
  // Across the V's mouth from rim to rim, along y = 4: free (touches v3 and v5).
  EXPECT_EQ(penetration(f.notch, {1, 4}, {5, 4}).result, Tri::False);
  // Along the notch's right wall from v3 down to v4 and beyond it along the same line: enters A.
  EXPECT_EQ(penetration(f.notch, {4, 4}, {r(5, 2), r(1, 4)}).result, Tri::True);
}

TEST(JointAngle, ExactLimitsAndMpfiComparisons) {
  // Turn from (1,0) to (0,1) is +90 degrees exactly.
  EXPECT_EQ(compare_turn_degrees_exact(Rational(0), Rational(1), Rational(90)), Sign::Zero);
  EXPECT_EQ(compare_turn_degrees_exact(Rational(0), Rational(1), Rational(-90)), Sign::Positive);
  // (3/5, 4/5): atan2(4, 3) = 53.13 degrees: below 60, above 53.
  EXPECT_EQ(compare_turn_degrees_exact(Rational(3), Rational(4), Rational(60)), Sign::Negative);
  EXPECT_EQ(compare_turn_degrees_exact(Rational(3), Rational(4), Rational(53)), Sign::Positive);
  EXPECT_EQ(compare_turn_degrees_exact(Rational(3), Rational(4), ratio(5313, 100)), Sign::Positive);  // 53.1301...
  EXPECT_EQ(compare_turn_degrees_exact(Rational(3), Rational(4), ratio(5314, 100)), Sign::Negative);
  // Folded: 180 degrees is above every limit inside (-180, 180).
  EXPECT_EQ(compare_turn_degrees_exact(Rational(-1), Rational(0), Rational(179)), Sign::Positive);
  EXPECT_EQ(compare_turn_degrees_exact(Rational(1), Rational(0), Rational(0)), Sign::Zero);
}

// The joint-limit predicate's double-interval filter (box classification
// asks it first; MPFI's atan2 only where it cannot tell).
Sign half_tangent_filter(double c_lo, double c_hi, double s_lo, double s_hi, const Chain& chain, bool upper) {
  RoundingGuard guard;
  const JointLimit& lim = chain.joint_limit(1);
  return compare_turn_half_tangent(Interval(c_lo, c_hi), Interval(s_lo, s_hi), *chain.limit_half_tangent(1, upper ? lim.hi_deg : lim.lo_deg));
}

TEST(JointAngle, TheHalfTangentFilterDecidesAwayFromTheLimit) {
  // Limits 53 and 60 degrees; (c, s) = (3, 4) turns by atan2(4, 3) = 53.13
  // degrees: above 53, below 60.
  const Chain chain({Rational(1), Rational(1)}, {{Rational(53), Rational(60)}});
  EXPECT_EQ(half_tangent_filter(3, 3, 4, 4, chain, false), Sign::Positive);
  EXPECT_EQ(half_tangent_filter(3, 3, 4, 4, chain, true), Sign::Negative);
  // Nearly folded, (-1, 1/1000): 179.94 degrees, above a limit of 179
  // (tan(89.5 deg) = 114.6 times r + c = 5e-7 is far below s).
  const Chain wide({Rational(1), Rational(1)}, {{Rational(-179), Rational(179)}});
  EXPECT_EQ(half_tangent_filter(-1, -1, 0.001, 0.001, wide, true), Sign::Positive);
  EXPECT_EQ(half_tangent_filter(-1, -1, -0.001, -0.001, wide, false), Sign::Negative);
  // Folded exactly, or a box across the fold: r + c reaches 0, no sign.
  EXPECT_EQ(half_tangent_filter(-1, -1, 0, 0, wide, true), Sign::Uncertain);
  EXPECT_EQ(half_tangent_filter(-1, -0.9, -0.01, 0.01, wide, true), Sign::Uncertain);
  // A box that holds the limit's own direction: no sign either.
  const double c60 = 0.5, s60 = std::sqrt(3.0) / 2;
  EXPECT_EQ(half_tangent_filter(c60 - 1e-9, c60 + 1e-9, s60 - 1e-9, s60 + 1e-9, chain, true), Sign::Uncertain);
}

// Soundness: wherever the filter gives a sign, MPFI's atan2 comparison does
// not give the other one, for random boxes of directions and random limits.
RC_GTEST_PROP(JointAngle, TheHalfTangentFilterNeverContradictsMpfi, ()) {
  const double theta = *rc::gen::inRange(-179999, 180000) / 1000.0 * M_PI / 180;
  const double r = *rc::gen::inRange(1, 1000) / 100.0;
  const double w = std::ldexp(1.0, -*rc::gen::inRange(3, 50));
  const Rational lo = ratio(*rc::gen::inRange(-1799, 1790), 10);
  const Rational hi = lo + ratio(*rc::gen::inRange(1, 1799 - int(std::floor(to_double(lo) * 10))), 10);
  RC_PRE(hi < 180);
  const Chain chain({Rational(1), Rational(1)}, {{lo, hi}});
  const double c = r * std::cos(theta), s = r * std::sin(theta);
  for (bool upper : {false, true}) {
    const Sign f = half_tangent_filter(c - w, c + w, s - w, s + w, chain, upper);
    const Sign m = compare_atan2_degrees(MpfiInterval(s - w, s + w, 128), MpfiInterval(c - w, c + w, 128), upper ? hi : lo);
    if (is_certain(f) && is_certain(m)) RC_ASSERT(f == m);
    // Thin boxes at least a degree from the limit are decided by the filter.
    const double limit = to_double(upper ? hi : lo) * M_PI / 180;
    if (w < 1e-6 && std::abs(theta - limit) > M_PI / 180) RC_ASSERT(is_certain(f));
  }
}

// The exact sign source asks the same filter first: its answer must be the
// exact comparison's, for random rational chains and limits.
RC_GTEST_PROP(JointAngle, ExactSignsAgreeWithTheExactComparison, ()) {
  Fixture f;
  const int lo = *rc::gen::inRange(-179, 178);
  const int hi = *rc::gen::inRange(lo + 1, 180);
  const Chain chain({Rational(1), Rational(1)}, {{Rational(lo), Rational(hi)}});
  std::vector<ExactPoint> pts;
  for (int k = 0; k < 3; ++k) pts.push_back({ratio(*rc::gen::inRange(-1000, 1000), 97), ratio(*rc::gen::inRange(-1000, 1000), 89)});
  RC_PRE(pts[0] != pts[1] && pts[1] != pts[2]);
  const ExactSigns signs(f.triangle, chain, pts);
  auto [c, s] = turn_components(pts[0], pts[1], pts[2]);
  for (const Rational& limit : {Rational(lo), Rational(hi)}) RC_ASSERT(signs.joint_turn_minus(1, limit) == compare_turn_degrees_exact(c, s, limit));
}

}  // namespace
}  // namespace csgen

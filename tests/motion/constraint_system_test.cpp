// Constraint systems: equations, exact redundancy normalisation, dimensions.

#include <algorithm>
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "csgen/testing/construct.h"
#include "csgen/kernel/scene_io.h"
#include "csgen/motion/constraint_system.h"
#include "csgen/motion/polynomial.h"
#include "csgen/topology/classify.h"

namespace csgen {
namespace {

ConstraintSystem system_of(const Scene& s, const std::string& cf) {
  return ConstraintSystem(s, parse_contact_formation(cf, s, "", ""));
}
std::vector<std::string> labels(const ConstraintSystem& sys) {
  std::vector<std::string> out;
  for (const auto& e : sys.equations()) out.push_back(e.label);
  return out;
}

// The term-by-term cross with a constant direction is the polynomial the
// general builder makes: cross(u, p1 - p0) for u = (3/2, -2) is
// 3/2 y1 - 3/2 y0 + 2 x1 - 2 x0 (by hand), and for any rational u, zero
// components included (their terms vanish), the same terms as
// orientation_polynomial(p_j, p_j + u, p_k).
TEST(Polynomials, DirectionCrossHasTheHandDerivedTerms) {
  const QuadraticPolynomial p = direction_cross_polynomial(ratio(3, 2), Rational(-2), 0, 1);
  EXPECT_EQ(p.terms().size(), 4u);
  EXPECT_EQ(p.evaluate_exact({Rational(0), Rational(0), Rational(1), Rational(0)}), Rational(2));      // x1 = 1: 2 x1
  EXPECT_EQ(p.evaluate_exact({Rational(0), Rational(1), Rational(0), Rational(0)}), ratio(-3, 2));     // y0 = 1: -3/2 y0
  EXPECT_EQ(p.evaluate_exact({Rational(1), Rational(1), Rational(1), Rational(1)}), Rational(0));      // p1 = p0
  EXPECT_TRUE(direction_cross_polynomial(Rational(0), Rational(1), 2, 3).is_linear());
  EXPECT_EQ(direction_cross_polynomial(Rational(0), Rational(1), 2, 3).terms().size(), 2u);  // -(x3 - x2)
}

RC_GTEST_PROP(Polynomials, DirectionCrossEqualsTheGeneralBuilder, ()) {
  auto coordinate = [] { return *rc::gen::element(0, 0, 1) == 0 ? Rational(0) : ratio(*rc::gen::inRange(-50, 50), *rc::gen::inRange(1, 9)); };
  const Rational ux = coordinate(), uy = coordinate();
  const std::size_t j = *rc::gen::inRange<std::size_t>(0, 4), k = j + 1;
  const AffinePoint pj = AffinePoint::chain_vertex(j);
  const AffinePoint tip{pj.x + AffineForm::constant(ux), pj.y + AffineForm::constant(uy)};
  RC_ASSERT(direction_cross_polynomial(ux, uy, j, k) == orientation_polynomial(pj, tip, AffinePoint::chain_vertex(k)));
}

// The incidence structure's collinearity table is filled from its three
// cases (two points one by the equations, three on a forced line, three on
// a link line) instead of asking each triple. It must answer, for every
// ordered triple, what those cases say read from its public description
// (located_at, lines, link_lines) - here the CFs of constructed
// configurations: vertices pinned at corners, links along edges, straight
// joints.
// Every ordered triple of points whose answer differs from the three cases
// read from the structure's public description (0: the table agrees).
int collinearity_disagreements(const Scene& scene, const IncidenceStructure& inc) {
  const std::size_t m = scene.polygon.size(), points = m + scene.chain.vertex_count();
  auto ref = [&](std::size_t id) { return id < m ? PointRef::a(id) : PointRef::b(id - m); };
  auto canonical = [&](PointRef p) {
    const int at = p.body == PointRef::Body::B ? inc.located_at(std::size_t(p.index)) : -1;
    return at >= 0 ? PointRef::a(std::size_t(at)) : p;
  };
  auto on_line = [&](const IncidenceStructure::Line& l, PointRef p) {
    const PointRef q = canonical(p);
    const auto& on = q.body == PointRef::Body::A ? l.a_on : l.b_on;
    return std::find(on.begin(), on.end(), std::size_t(q.index)) != on.end();
  };
  auto on_link_line = [&](const IncidenceStructure::LinkLine& ll, PointRef p) {
    const PointRef q = canonical(p);
    return q == canonical(PointRef::b(ll.link)) || q == canonical(PointRef::b(ll.link + 1)) || q == PointRef::a(ll.a_vertex);
  };
  int wrong = 0;
  for (std::size_t x = 0; x < points; ++x)
    for (std::size_t y = 0; y < points; ++y)
      for (std::size_t z = 0; z < points; ++z) {
        const PointRef p = ref(x), q = ref(y), r = ref(z);
        bool forced = canonical(p) == canonical(q) || canonical(q) == canonical(r) || canonical(p) == canonical(r);
        for (const auto& l : inc.lines()) forced = forced || (on_line(l, p) && on_line(l, q) && on_line(l, r));
        for (const auto& ll : inc.link_lines())
          forced = forced || (on_link_line(ll, p) && on_link_line(ll, q) && on_link_line(ll, r));
        wrong += inc.forces_collinear(p, q, r) != forced;
      }
  return wrong;
}

RC_GTEST_PROP(IncidenceStructure, CollinearityTableHoldsEveryTripleTheIncidencesForce, ()) {
  const auto recipe = *rc::gen::container<std::vector<int>>(rc::gen::inRange(0, 1000));
  const testing::Constructed c = testing::build_from_recipe(recipe);
  const ContactFormation cf = classify_exact(c.scene, Configuration::from_vertices(c.scene.chain, c.vertices)).cf;
  const IncidenceStructure inc(c.scene, cf);
  RC_CLASSIFY(!inc.lines().empty(), "a forced line");
  RC_ASSERT(collinearity_disagreements(c.scene, inc) == 0);
}

// The paper's seed {v0-e0, v1-e1, v2-e2}: each link carries one vertex of A
// and nothing else fixes its line, so each is a link line (three of them),
// the case the constructions above rarely reach. Its triples: (v0, p0, p1)
// collinear by the first, (v0, p1, p2) not.
TEST(IncidenceStructure, LinkLinesOfThePapersSeedAreInTheTable) {
  const Scene& s = builtin_paper_scene();
  const IncidenceStructure inc(s, parse_contact_formation("{v0-e0, v1-e1, v2-e2}", s, "", ""));
  ASSERT_EQ(inc.link_lines().size(), 3u);
  EXPECT_TRUE(inc.forces_collinear(PointRef::a(0), PointRef::b(0), PointRef::b(1)));
  EXPECT_FALSE(inc.forces_collinear(PointRef::a(0), PointRef::b(1), PointRef::b(2)));
  EXPECT_EQ(collinearity_disagreements(s, inc), 0);
}

TEST(ConstraintSystem, ThePapersSeedHasDimensionTwo) {
  // 8 unknowns (4 vertices); 3 link lengths and 3 v-e incidences (one each):
  // dimension 8 - 6 = 2 = (n + 2) - rank with n = 3, rank 3.
  ConstraintSystem sys = system_of(builtin_paper_scene(), "{v0-e0, v1-e1, v2-e2}");
  EXPECT_EQ(sys.variable_count(), 8u);
  EXPECT_EQ(sys.dimension(), 2);
  EXPECT_EQ(labels(sys), (std::vector<std::string>{"length e0", "length e1", "length e2", "v0 on link e0",
                                                   "v1 on link e1", "v2 on link e2"}));
  EXPECT_TRUE(sys.incidences().redundant().empty());
}

TEST(ConstraintSystem, EquationsAreTheIncidencePolynomials) {
  const Scene& s = builtin_paper_scene();
  ConstraintSystem sys = system_of(s, "{v1-v0}");
  // v1 of A is (0,0): pins x0 = 0, y0 = 0; the link length 4.8^2 = 23.04.
  EXPECT_EQ(sys.equations()[0].poly.to_string(), "-23.04 + x0*x0 - 2*x0*x1 + y0*y0 - 2*y0*y1 + x1*x1 + y1*y1");
  EXPECT_EQ(sys.equations()[3].label, "v1-v0 x");
  EXPECT_EQ(sys.equations()[3].poly.to_string(), "x0");
  // One PC, two equations: dimension (3 + 2) - 2 = 3 (rotation about v1, two joints).
  EXPECT_EQ(sys.dimension(), 3);
  // e1-v2: chain vertex v2 on the line of e1 (y = 0): cross((6,0), p2 - (0,0)) = 6 y2.
  ConstraintSystem ev = system_of(s, "{e1-v2}");
  EXPECT_EQ(ev.equations().back().poly.to_string(), "6*y2");
  EXPECT_EQ(ev.dimension(), 4);
}

TEST(ConstraintSystem, LengthRowsAreEachChainsOwn) {
  // The link-length rows are built once per thread and (link, length^2)
  // and shared: systems of two chains built one after another on this
  // thread must each get their own. Link e0 of length 1 and of length 3:
  // (x1 - x0)^2 + (y1 - y0)^2 - l^2 with l^2 = 1 and 9; and the paper's
  // e0 (4.8^2 = 23.04) again after both, and after a system that changed
  // nothing of it.
  Scene one = testing::make_scene({{0, 0}, {2, 0}, {2, 2}, {0, 2}}, {Rational(1), Rational(1)});
  Scene three = testing::make_scene({{0, 0}, {2, 0}, {2, 2}, {0, 2}}, {Rational(3), Rational(1)});
  const std::string rest = " + x0*x0 - 2*x0*x1 + y0*y0 - 2*y0*y1 + x1*x1 + y1*y1";
  EXPECT_EQ(system_of(builtin_paper_scene(), "{v0-e0}").equations()[0].poly.to_string(), "-23.04" + rest);
  EXPECT_EQ(system_of(one, "{v0-e0}").equations()[0].poly.to_string(), "-1" + rest);
  EXPECT_EQ(system_of(three, "{v0-e0}").equations()[0].poly.to_string(), "-9" + rest);
  EXPECT_EQ(system_of(one, "{e1-v2}").equations()[0].poly.to_string(), "-1" + rest);
  EXPECT_EQ(system_of(builtin_paper_scene(), "{v1-v0}").equations()[0].poly.to_string(), "-23.04" + rest);
}

TEST(ConstraintSystem, CornerWrapDropsTheImpliedLineEquations) {
  // Square A, two links of length 1 wrapped around the corner v1 = (2,0):
  // {e0-e0, e1-e1, v1-v1}. Naively 2 + 2 + 2 incidence equations, but the pin
  // p1 = v1 already lies on both edge lines: those two are implied. Left:
  // pin (2), p0 on e0's line, p2 on e1's line, 2 lengths = 6 in 6 unknowns:
  // dimension 0 (the wrap is rigid); (n + 2) - rank = 4 - 4.
  Scene sq = testing::make_scene({{0, 0}, {2, 0}, {2, 2}, {0, 2}}, {Rational(1), Rational(1)});
  ConstraintSystem sys = system_of(sq, "{e0-e0, e1-e1, v1-v1}");
  EXPECT_EQ(sys.dimension(), 0);
  EXPECT_EQ(sys.incidences().redundant().size(), 2u);
  EXPECT_EQ(labels(sys), (std::vector<std::string>{"length e0", "length e1", "v1-v1 x", "v1-v1 y", "v0 on line v0v1",
                                                   "v2 on line v1v2"}));
}

TEST(ConstraintSystem, VertexOnALinkAlreadyOnItsEdgeLineIsImplied) {
  // {e1-e0, v2-e0} on the paper's scene: link 0 lies on e1 (y = 0), which
  // contains A's v2 = (6,0), so "v2 on link e0" is implied. Dimension: link 0
  // slides along e1 (1), links 1 and 2 turn (2): 3 = 8 - (3 lengths + 2).
  ConstraintSystem sys = system_of(builtin_paper_scene(), "{e1-e0, v2-e0}");
  EXPECT_EQ(sys.dimension(), 3);
  ASSERT_EQ(sys.incidences().redundant().size(), 1u);
  EXPECT_NE(sys.incidences().redundant()[0].find("v2-e0"), std::string::npos);
}

TEST(ConstraintSystem, TwoVerticesOnOneLinkPutItOnTheirLine) {
  // {v0-e1, v1-e1}: link 1 passes through A's v0 and v1, so both its ends lie
  // on the line v0v1 (two linear equations instead of two quadratic ones).
  // Dimension 8 - 5 = 3 (slide along the line, links 0 and 2 turn).
  ConstraintSystem sys = system_of(builtin_paper_scene(), "{v0-e1, v1-e1}");
  EXPECT_EQ(sys.dimension(), 3);
  for (const auto& e : sys.equations()) EXPECT_LE(e.poly.degree(), e.label.rfind("length", 0) == 0 ? 2 : 1) << e.label;
}

TEST(ConstraintSystem, DesignsStraightLinksExample) {
  // {e1-e0, e1-e1, v1-v2}: p2 pinned to v1 = (0,0), on e1's line already; p0,
  // p1 on the line: 2 equations. 3 lengths + 2 + 2 pins = 7: dimension 1
  // (link 2 turns about p2; links 0 and 1 are fixed along e1).
  ConstraintSystem sys = system_of(builtin_paper_scene(), "{e1-e0, e1-e1, v1-v2}");
  EXPECT_EQ(sys.dimension(), 1);
  EXPECT_EQ(sys.incidences().redundant().size(), 1u);
}

TEST(ConstraintSystem, JointOnTwoEdgeLinesIsAtTheirCorner) {
  // {e0-e0, e1-e1} without the v-v: p1 lies on the lines of e0 and e1, which
  // meet at A's v1, so the equations put p1 at v1 (a forced coincidence the
  // box classification must know to be exact).
  ConstraintSystem sys = system_of(builtin_paper_scene(), "{e0-e0, e1-e1}");
  EXPECT_EQ(sys.incidences().located_at(1), 1);
  EXPECT_EQ(sys.incidences().pinned_to(1), -1);
  EXPECT_TRUE(sys.incidences().forces_coincident(PointRef::b(1), PointRef::a(1)));
  EXPECT_TRUE(sys.incidences().forces_collinear(PointRef::a(0), PointRef::b(0), PointRef::b(1)));
  EXPECT_FALSE(sys.incidences().forces_collinear(PointRef::a(0), PointRef::b(0), PointRef::b(2)));
}

TEST(ConstraintSystem, ContradictionsAreFoundExactly) {
  // A chain vertex pinned to two vertices of A.
  ConstraintSystem sys = system_of(builtin_paper_scene(), "{v0-v1, v1-v1}");
  EXPECT_FALSE(sys.incidences().contradictions().empty());
}

TEST(Slices, JointHalfTangentSliceVanishesAtThatTurn) {
  // Links of length 5 and 2; joint 1 turned by the angle with tan(theta/2) = 1/2
  // (cos 3/5, sin 4/5). p0 = (0,0), p1 = (5,0), p2 = (5 + 6/5, 8/5).
  Chain chain({Rational(5), Rational(2)});
  Slice s = joint_half_tangent_slice(chain, 1, ratio(1, 2));
  std::vector<Rational> q{0, 0, 5, 0, ratio(31, 5), ratio(8, 5)};
  EXPECT_EQ(s.poly.evaluate_exact(q), 0);
  q[5] = ratio(9, 5);
  EXPECT_NE(s.poly.evaluate_exact(q), 0);
  Slice c = coordinate_slice(3, ratio(7, 2));
  EXPECT_EQ(c.label, "y1 = 3.5");
}

}  // namespace
}  // namespace csgen

// Certified classification over boxes: what an interval cannot decide, and
// when that still decides the CF.

#include <gtest/gtest.h>

#include <cmath>

#include "csgen/testing/construct.h"
#include "csgen/kernel/scene_io.h"
#include "csgen/motion/box_classification.h"
#include "csgen/motion/constraint_system.h"

namespace csgen {
namespace {

ContactFormation cf(const Scene& s, const std::string& text) { return parse_contact_formation(text, s, "", ""); }

// A = the wedge (0,0) (1,-2) (-1,-2): its tip v0 at the origin is convex
// (interior angle 2 atan(1/2), 53 degrees), A below it.
Scene wedge_with_two_links() {
  return testing::make_scene({{Rational(0), Rational(0)}, {Rational(1), Rational(-2)}, {Rational(-1), Rational(-2)}},
                             {Rational(2), Rational(2)});
}

TEST(BoxClassification, AJointStraighteningAtAVertexOfAKeepsItsCf) {
  // The joint v1 on A's tip, the links level: p0 = (-2,0), p1 = (0,0), p2 =
  // (2,0). Over a box around it the joint's turn has no sign (it is
  // straight at the centre), so v1's label (concave when A lies in the
  // wedge of its links) is undecided. No line contact could cover v0-v1, so
  // the CF is {v0-v1} whatever the label: decided, free, label undecided.
  const Scene s = wedge_with_two_links();
  const ConstraintSystem sys(s, cf(s, "{v0-v1}"));
  const Classification c = classify_near_point(s, sys.incidences(), {-2, 0, 0, 0, 2, 0}, 1e-6);
  ASSERT_TRUE(c.decided) << c.undecided_at;
  EXPECT_EQ(to_string(c.cf), "{v0-v1}");
  EXPECT_TRUE(c.free);
  EXPECT_EQ(c.b_labels[1], VertexLabel::Undecided);
  // Bent upwards by 0.1 (p2 = (2, 0.1) up to its length): the links' wedge
  // opens upwards, away from A: convex, decided.
  const double y = 0.1, x = std::sqrt(4 - y * y);
  const Classification bent = classify_near_point(s, sys.incidences(), {-2, 0, 0, 0, x, y}, 1e-6);
  ASSERT_TRUE(bent.decided) << bent.undecided_at;
  EXPECT_EQ(bent.b_labels[1], VertexLabel::Convex);
}

TEST(BoxClassification, AnUndecidedLabelThatDecidesCoveringLeavesTheBoxUndecided) {
  // Link 0 along A's edge e2 (from (-1,-2) to (0,0)) with the joint v1 on
  // the tip v0, link 1 continuing straight on: p0 = (-0.4,-0.8), p1 = (0,0),
  // p2 = (2/sqrt 5, 4/sqrt 5) (unit direction (1,2)/sqrt 5, length 2). A
  // convex v1 makes the pair v0-v1 covered by e2-e0 (CF {e2-e0}); a concave
  // one (link 1 bent towards A) leaves it principal. Over a box around the
  // straight joint the label is undecided, and so is the CF. (The box is
  // classified with both contacts forced, the equations of {e2-e0, v0-v1};
  // with those of {e2-e0} alone the touching of v0-v1 is undecided first.)
  const Scene s = wedge_with_two_links();
  const ConstraintSystem sys(s, cf(s, "{e2-e0, v0-v1}"));
  const double r5 = std::sqrt(5.0);
  const Classification c = classify_near_point(s, sys.incidences(), {-0.4, -0.8, 0, 0, 2 / r5, 4 / r5}, 1e-6);
  EXPECT_FALSE(c.decided);
  EXPECT_EQ(c.undecided_at, "concavity of chain vertex v1");
}

TEST(TubeClassification, ALinkSlidingAlongAnEdgeIsDecidedOverItsTubeNotItsHull) {
  // A = the triangle (0,0) (2,0) (0,2); its edge e1 from (2,0) to (0,2)
  // lies on x + y = 2. One link slides along x + y = 2.2, parallel to e1
  // at 0.2 / sqrt 2 = 0.14 from it: p0 = (0.6 + s', 1.6 - s'), p1 = (1.6 +
  // s', 0.6 - s') for s' = s - 1/2 in [-1/2, 1/2] (a piece [0, 1] with
  // tangent (1, -1, 1, -1)). Every configuration is free with no contact:
  // e1's orientation with either end is 4 - 2 (x + y) = -0.4, and the
  // link's with A's v1 = (2,0) is cross(p1 - p0, v1 - p0) = 2 - (x + y) of
  // p0 = -0.2 (with v2 = (0,2) the same). Over the hull box, p0 in
  // [0.1, 1.1] x [1.1, 2.1] reaches inside A ((0.5, 1.2): x + y < 2) and
  // p1 - p0 has x in [0, 2]: undecided. The tube's first-order forms keep
  // x + y = 2.2 and p1 - p0 = (1, -1): decided.
  const Scene s = testing::make_scene({{Rational(0), Rational(0)}, {Rational(2), Rational(0)}, {Rational(0), Rational(2)}},
                                      {Rational(14142, 10000)});
  const ConstraintSystem sys(s, ContactFormation{});
  // The link from p0 = (x, y) + s' (1, -1) to p1 = p0 + (1, -1), s' in
  // [-h, h]: its tube (radius 1e-9) and its hull (each coordinate +- h).
  const double r = 1e-9;
  struct Classified {
    bool hull_decided;
    Classification tube;
  };
  auto classify_sliding = [&](double x, double y, double h) {
    TubePart part;
    part.centre = DoubleBox{{x, y, x + 1, y - 1}, {x, y, x + 1, y - 1}};
    part.tangent = DoubleBox{{1, -1, 1, -1}, {1, -1, 1, -1}};
    part.radius = {r, r, r, r};
    part.sigma_lo = -h;
    part.sigma_hi = h;
    DoubleBox hull = part.centre;
    for (std::size_t i = 0; i < 4; ++i) {
      hull.lo[i] -= h + r;
      hull.hi[i] += h + r;
    }
    return Classified{classify_piece_box(s, sys.incidences(), hull).classification.decided,
                      classify_tube_part(s, sys.incidences(), part).classification};
  };
  const Classified sliding = classify_sliding(0.6, 1.6, 0.5);
  EXPECT_FALSE(sliding.hull_decided);
  const Classification& c = sliding.tube;
  ASSERT_TRUE(c.decided) << c.undecided_at;
  EXPECT_TRUE(c.free);
  EXPECT_TRUE(c.cf.empty());
  // The link slid inside A instead, along x + y = 1.8: p0 = (0.4 + s',
  // 1.4 - s'), p1 = (1.4 + s', 0.4 - s') for s' in [-0.3, 0.3], both ends
  // strictly inside A (x, y > 0, x + y < 2) throughout: not free. The hull
  // ([0.1, 0.7] x [1.1, 1.7] for p0, x + y up to 2.4) cannot say so.
  const Classified slid_inside = classify_sliding(0.4, 1.4, 0.3);
  EXPECT_FALSE(slid_inside.hull_decided);
  const Classification& inside = slid_inside.tube;
  ASSERT_TRUE(inside.decided) << inside.undecided_at;
  EXPECT_FALSE(inside.free);
}

}  // namespace
}  // namespace csgen

namespace csgen {
namespace {

Box box_around(const std::vector<double>& q, double r) { return Box::around(q, std::vector<double>(q.size(), r)); }

TEST(ForcesWithStrictFacts, ALinkThroughARimReachesTheLineItsNeighbourLiesOn) {
  // The notch: e2 (v2 (6,4) to v3 (4,4)) and e5 (v5 (2,4) to v6 (0,4)) lie
  // on y = 4. With link 0 on e2 (p0, p1 on y = 4) and A's v5 on link 1, the
  // line of link 1 passes through p1 and v5, both on y = 4: it is that line
  // (so e5-e1 holds) exactly when p1 is apart from v5.
  const Scene s = read_scene_file(std::string(CSGEN_SOURCE_DIR) + "/scenes/notch_two_links.json");
  const ContactFormation driven = cf(s, "{e2-e0, v5-e1}"), full = cf(s, "{e2-e0, e5-e1}");
  // p0 = (6, 4), p1 = (3, 4), p2 = (1, 4): p1's box misses v5 = (2, 4).
  EXPECT_TRUE(forces_with_strict_facts(s, driven, full, box_around({6, 4, 3, 4, 1, 4}, 1e-3)));
  // The same with a box so wide that p1 may be at v5: nothing follows.
  EXPECT_FALSE(forces_with_strict_facts(s, driven, full, box_around({6, 4, 3, 4, 1, 4}, 1.5)));
  // A PC neither forced nor derivable (p2 on e4's line) never follows.
  EXPECT_FALSE(forces_with_strict_facts(s, driven, cf(s, "{e2-e0, e4-v2}"), box_around({6, 4, 3, 4, 1, 4}, 1e-3)));
}

TEST(ForcesWithStrictFacts, TwoDistinctLinesMeetOnce) {
  // The paper's scene, e0 from v0 (1.996667, 2.99555) to v1 (0, 0). With
  // link 0 on e0 (p0, p1 on e0's line) and v1 on link 1, the lines of e0 and
  // link 1 share v1 and p1; if p2 is off e0's line they are distinct, meet
  // once, and p1 = v1 (the v-v at the e-e's end).
  const Scene& s = builtin_paper_scene();
  const ContactFormation driven = cf(s, "{e0-e0, v1-e1}"), full = cf(s, "{e0-e0, v1-v1}");
  // p0 = 4.8 (0.5547, 0.8321) along e0's direction from p1 = v1; link 1 to
  // p2 = (4.24, 0) on y = 0, off e0's line; link 2 from there.
  const double ux = 1.996667 / std::hypot(1.996667, 2.99555), uy = 2.99555 / std::hypot(1.996667, 2.99555);
  const std::vector<double> q{4.8 * ux, 4.8 * uy, 0, 0, 4.24, 0, 4.24, -5.59};
  EXPECT_TRUE(forces_with_strict_facts(s, driven, full, box_around(q, 1e-3)));
  // With p2 allowed onto e0's line the lines may be one: undecided.
  std::vector<double> on_line = q;
  on_line[4] = 4.24 * ux;
  on_line[5] = 4.24 * uy;
  EXPECT_FALSE(forces_with_strict_facts(s, driven, full, box_around(on_line, 1e-3)));
}

}  // namespace
}  // namespace csgen

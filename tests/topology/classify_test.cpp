// Exact classification of hand-made configurations of the project's scenes.
// Every expectation is derived by hand in the comment next to it.

#include <gtest/gtest.h>

#include "csgen/testing/construct.h"
#include "csgen/kernel/scene_io.h"
#include "csgen/topology/classify.h"
#include "csgen/topology/joint_state.h"

namespace csgen {
namespace {

Scene scene(const std::string& file) { return read_scene_file(std::string(CSGEN_SOURCE_DIR) + "/scenes/" + file); }

Classification cls(const Scene& s, const std::string& vertices) {
  return classify_exact(s, Configuration::from_vertices(s.chain, parse_vertex_list(vertices)));
}

std::string touching(const Classification& c) {
  std::string out;
  for (std::size_t t = 0; t < c.touching.size(); ++t) {
    out += (out.empty() ? "" : " ") + to_string(c.touching[t]) + (c.covered[t] ? "*" : "");
  }
  return out;  // covered pairs marked with *
}

std::vector<std::string> why(const Classification& c, const Scene& s) {
  std::vector<std::string> out;
  for (const auto& v : c.violations) out.push_back(describe(v, s));
  return out;
}

std::string joints(const Scene& s, const std::string& vertices) {
  Configuration cfg = Configuration::from_vertices(s.chain, parse_vertex_list(vertices));
  ExactSigns signs(s.polygon, s.chain, cfg);
  std::string out;
  for (const auto& j : joint_states(signs)) out += (out.empty() ? "" : " ") + std::string(j ? to_string(*j) : "?");
  return out;
}

// segment_triangle: A = v0 (0,0), v1 (6,0), v2 (2,3), counter-clockwise;
// e0 = v0v1 (y = 0), e1 = v1v2, e2 = v2v0; one link of length 2.5.
class SegmentTriangle : public ::testing::Test {
 protected:
  Scene s = scene("segment_triangle.json");
};

TEST_F(SegmentTriangle, VertexOfAOnTheLink) {
  // y = 3 from x = 1 to 3.5 passes through the apex v2 = (2, 3); A lies below.
  Classification c = cls(s, "1,3 3.5,3");
  EXPECT_EQ(to_string(c.cf), "{v2-e0}");
  EXPECT_EQ(touching(c), "v2-e0");
  EXPECT_TRUE(c.free);
}

TEST_F(SegmentTriangle, LinkEndOnAnEdge) {
  // p0 = (3, 0) in the open edge e0, the link hangs straight down, outside A.
  Classification c = cls(s, "3,0 3,-2.5");
  EXPECT_EQ(to_string(c.cf), "{e0-v0}");
  EXPECT_TRUE(c.free);
  // p1 = (4, 3/2) is the midpoint of e1 (from (6,0) to (2,3)); the link leaves
  // along e1's outward normal (3/5, 4/5): p0 = p1 + 2.5 (3/5, 4/5) = (5.5, 3.5).
  Classification d = cls(s, "5.5,3.5 4,1.5");
  EXPECT_EQ(to_string(d.cf), "{e1-v1}");
  EXPECT_TRUE(d.free);
}

TEST_F(SegmentTriangle, LineContactCoversItsEndPoints) {
  // The link lies on e0 from x = 1 to 3.5: e0-e0 touches, and both link ends
  // lie in the open edge e0 (e0-v0, e0-v1); they are convex end vertices, so
  // e0-e0 covers them and the CF has one PC.
  Classification c = cls(s, "1,0 3.5,0");
  EXPECT_EQ(touching(c), "e0-e0 e0-v0* e0-v1*");
  EXPECT_EQ(to_string(c.cf), "{e0-e0}");
  EXPECT_TRUE(c.free);
  // Overhanging v0: link from (-1,0) to (1.5,0). Overlap [0, 1.5] > 0; A's
  // convex vertex v0 lies in the open link (v0-e0, covered); p1 in open e0 (covered).
  Classification o = cls(s, "-1,0 1.5,0");
  EXPECT_EQ(touching(o), "e0-e0 e0-v1* v0-e0*");
  EXPECT_EQ(to_string(o.cf), "{e0-e0}");
  EXPECT_TRUE(o.free);
}

TEST_F(SegmentTriangle, VertexVertexAndVertexOnLinkAtACorner) {
  // p0 at v0, the link heading (-3/5, -4/5): outside the corner cone of v0
  // (between directions (1,0) and (2,3)).
  Classification c = cls(s, "0,0 -1.5,-2");
  EXPECT_EQ(to_string(c.cf), "{v0-v0}");
  EXPECT_TRUE(c.free);
  // Through v1 = (6,0) along (3/5, -4/5), from p0 = (5.4, 0.8) (outside: e1 is
  // at x = 6 - 4/3*0.8 = 4.93 there) to p1 = (6.9, -1.2). v1's interior cone
  // spans 143.1..180 degrees; the link's directions are -53.1 and 126.9 degrees.
  Classification d = cls(s, "5.4,0.8 6.9,-1.2");
  EXPECT_EQ(to_string(d.cf), "{v1-e0}");
  EXPECT_TRUE(d.free);
}

TEST_F(SegmentTriangle, PenetrationIsReportedWithItsPlace) {
  // (1, 0.5): at y = 0.5 A spans x in (1/3, 16/3); the whole link is inside.
  Classification c = cls(s, "1,0.5 3.5,0.5");
  EXPECT_FALSE(c.free);
  EXPECT_EQ(why(c, s), (std::vector<std::string>{"link e0 has its end v0 strictly inside A"}));
  EXPECT_TRUE(c.cf.empty());
  // From (-1, 1) to (1.5, 1): crosses e2 (y = 1.5 x) at (2/3, 1).
  Classification d = cls(s, "-1,1 1.5,1");
  EXPECT_EQ(why(d, s), (std::vector<std::string>{"link e0 crosses edge e2 of A into its interior"}));
}

TEST_F(SegmentTriangle, NearDegenerateVertexOffAnEdgeByTenToTheMinusForty) {
  const Rational tiny("1/10000000000000000000000000000000000000000");
  auto classify_at = [&](const Rational& y0) {
    // p0 = (3, y0), p1 = (3, y0 - 2.5): a vertical link of length exactly 2.5.
    return classify_exact(s, Configuration::from_vertices(s.chain, {{3, y0}, {3, y0 - ratio(5, 2)}}));
  };
  Classification below = classify_at(-tiny);  // 1e-40 below e0: touches nothing
  EXPECT_TRUE(below.touching.empty());
  EXPECT_TRUE(below.free);
  Classification on = classify_at(0);  // exactly on e0
  EXPECT_EQ(to_string(on.cf), "{e0-v0}");
  EXPECT_TRUE(on.free);
  Classification above = classify_at(tiny);  // 1e-40 inside A: p0 is inside, the link crosses e0
  EXPECT_TRUE(above.touching.empty());
  EXPECT_FALSE(above.free);
  EXPECT_EQ(why(above, s), (std::vector<std::string>{"link e0 crosses edge e0 of A into its interior"}));
}

// notch_two_links: A = v0 (0,0) v1 (6,0) v2 (6,4) v3 (4,4) v4 (3,1.5) v5 (2,4)
// v6 (0,4), a V notch between the rims v3 and v5 with its reflex tip at v4;
// links 3 and 2; the joint limited to [-150, 150] degrees.
class Notch : public ::testing::Test {
 protected:
  Scene s = scene("notch_two_links.json");
};

TEST_F(Notch, TheSeedStateExactly) {
  // The joint p1 = (3, 8/3) in the V; link 0 heads (3/5, 4/5) through the right
  // rim v3 = (4,4) (at distance 5/3 < 3) to p0 = (24/5, 76/15); link 1 heads
  // (-3/5, 4/5) through the left rim v5 = (2,4) (5/3 < 2) to p2 = (9/5, 64/15).
  // At y = 8/3 the V spans x in (2.53, 3.47), so the joint is free.
  const std::string v = "24/5,76/15 3,8/3 9/5,64/15";
  Classification c = cls(s, v);
  EXPECT_EQ(to_string(c.cf), "{v3-e0, v5-e1}");
  EXPECT_TRUE(c.free);
  // Turn from u = (-3/5,-4/5) to w = (-3/5, 4/5): cross = -24/25 < 0 (right,
  // "-" side); u.w = 9/25 - 16/25 < 0: acute. The turn is -106.3 degrees, inside the limits.
  EXPECT_EQ(joints(s, v), "--");
  EXPECT_FALSE(s.polygon.vertex_convex(4));
}

TEST_F(Notch, JointLimitsAreChecked) {
  // Above A: link 0 along (1,0) from (0,10); link 1 turned by 2 atan(6) = 161.1
  // degrees (t = 6: direction (-35/37, 12/37)), beyond the upper limit 150.
  Classification c = cls(s, "0,10 3,10 41/37,394/37");
  EXPECT_TRUE(c.touching.empty());
  EXPECT_EQ(why(c, s), (std::vector<std::string>{"joint v1 turns above its upper limit 150 deg"}));
  EXPECT_EQ(joints(s, "0,10 3,10 41/37,394/37"), "++");
  // The joint at the reflex tip v4: link 0 straight down the V from (3, 4.5),
  // link 1 back up along (-7/25, 24/25) to (2.44, 3.42) (the left wall is at
  // x = 2.23 there). Reflex vertex: the joint is convex, v4-v1 principal. The
  // turn is atan2(-1.68, -5.76) = -163.7 degrees, below the lower limit -150.
  Classification d = cls(s, "3,4.5 3,1.5 2.44,3.42");
  EXPECT_EQ(to_string(d.cf), "{v4-v1}");
  EXPECT_EQ(d.b_labels[1], VertexLabel::Convex);
  EXPECT_EQ(why(d, s), (std::vector<std::string>{"joint v1 turns below its lower limit -150 deg"}));
}

TEST_F(Notch, FoldAndSelfContact) {
  // p2 = (11, 0) folds link 1 back onto link 0 at v1: a fold, and a turn of 180 > 150.
  Classification c = cls(s, "10,0 13,0 11,0");
  EXPECT_EQ(why(c, s), (std::vector<std::string>{"links e0 and e1 fold onto each other at joint v1",
                                                 "joint v1 turns above its upper limit 150 deg"}));
  EXPECT_EQ(joints(s, "10,0 13,0 11,0"), "fold");
}

// The paper's example: A = v0 (1.996667, 2.99555), v1 (0,0), v2 (6,0); e0 = v0v1,
// e1 = v1v2 (y = 0), e2 = v2v0; links 4.8, 4.24, 5.59.
class Paper : public ::testing::Test {
 protected:
  const Scene& s = builtin_paper_scene();
};

TEST_F(Paper, SingleVertexVertexContactIsExactRational) {
  // p0 at A's apex v0, then up 4.8, right 4.24, down 5.59: p3 = (6.236667, 2.20555),
  // right of A's rightmost point x = 6, so the chain is free.
  const std::string v = "1.996667,2.99555 1.996667,7.79555 6.236667,7.79555 6.236667,2.20555";
  Classification c = cls(s, v);
  EXPECT_EQ(to_string(c.cf), "{v0-v0}");
  EXPECT_TRUE(c.free);
  // Both joints turn right by exactly 90 degrees: a right angle counts as obtuse.
  EXPECT_EQ(joints(s, v), "- -");
}

TEST_F(Paper, TwoStraightLinksAlongAnEdgeAndAConcaveJointAtTheCorner) {
  // DESIGN §4's example {e1-e0, e1-e1, v1-v2}: links 0 and 1 on e1 (y = 0):
  // p0 = (9.04, 0), p1 = (4.24, 0), p2 = (0,0) = A's v1; link 2 leaves along
  // (-3/5, 4/5) to p3 = (-3.354, 4.472), turning away outside A (A's corner
  // cone at v1 spans 0..56.3 degrees, link 2 heads 126.9 degrees).
  // Touching: e1-e0 (overlap [4.24, 6]), e1-e1, e1-v1 (p1 in open e1; covered:
  // straight joint, convex), v2-e0 (A's v2 = (6,0) in open link 0; covered),
  // v1-v2. The joint p2's links form the wedge from (1,0) to 126.9 degrees,
  // which contains A's corner: p2 is concave, so e1-e1 does not cover v1-v2.
  const std::string v = "9.04,0 4.24,0 0,0 -3.354,4.472";
  Classification c = cls(s, v);
  EXPECT_EQ(touching(c), "e1-e0 e1-e1 e1-v1* v1-v2 v2-e0*");
  EXPECT_EQ(c.b_labels[2], VertexLabel::Concave);
  EXPECT_EQ(to_string(c.cf), "{e1-e0, e1-e1, v1-v2}");
  EXPECT_TRUE(c.free);
  EXPECT_EQ(joints(s, v), "0 -");
  // Turning link 2 down instead, to (-3.354, -4.472): the wedge (from (1,0)
  // clockwise to -126.9 degrees) misses A's corner, p2 is convex and v1-v2 is covered.
  Classification d = cls(s, "9.04,0 4.24,0 0,0 -3.354,-4.472");
  EXPECT_EQ(d.b_labels[2], VertexLabel::Convex);
  EXPECT_EQ(to_string(d.cf), "{e1-e0, e1-e1}");
  EXPECT_TRUE(d.free);
}

TEST_F(Paper, SelfContactOfNonAdjacentLinks) {
  // Far right of A: up 4.8 from (20,0), right 4.24, then along (-4/5,-3/5):
  // x = 20 is reached after 5.3 < 5.59 at y = 1.62, inside link 0's span.
  Classification c = cls(s, "20,0 20,4.8 24.24,4.8 19.768,1.446");
  EXPECT_EQ(why(c, s), (std::vector<std::string>{"links e0 and e2 touch (self-contact)"}));
  EXPECT_TRUE(c.touching.empty());
}

TEST(CornerWrap, TwoLineContactsAndTheConcaveJointAtTheCorner) {
  // Square A (0,0) (2,0) (2,2) (0,2); links of length 1 from (1,0) along e0 to
  // the corner v1 = (2,0), then up e1 to (2,1). The joint's wedge is exactly
  // A's corner (both A edges on its boundary rays): concave, so the v-v pair is
  // not covered. Touching: e0-e0, e0-v0 (covered), e1-e1, e1-v2 (covered), v1-v1.
  Scene sq = testing::make_scene({{0, 0}, {2, 0}, {2, 2}, {0, 2}}, {Rational(1), Rational(1)});
  Classification c = cls(sq, "1,0 2,0 2,1");
  EXPECT_EQ(touching(c), "e0-e0 e0-v0* e1-e1 e1-v2* v1-v1");
  EXPECT_EQ(c.b_labels[1], VertexLabel::Concave);
  EXPECT_EQ(to_string(c.cf), "{e0-e0, e1-e1, v1-v1}");
  EXPECT_TRUE(c.free);
  // Turning left by 90 degrees at a right angle: "+" (a right angle is obtuse).
  EXPECT_EQ(joints(sq, "1,0 2,0 2,1"), "+");
}

}  // namespace
}  // namespace csgen

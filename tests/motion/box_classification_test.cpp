// Certified classification over boxes: what an interval cannot decide, and
// when that still decides the CF.

#include <gtest/gtest.h>

#include <cmath>

#include "construct.h"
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

}  // namespace
}  // namespace csgen

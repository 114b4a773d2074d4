// Certified CF-compliant joins between two configurations of one CF (DESIGN
// §6 regions): known answers on the segment-against-triangle scene.

#include <gtest/gtest.h>

#include "csgen/kernel/scene_io.h"
#include "csgen/motion/transition.h"

namespace csgen {
namespace {

Scene scene(const std::string& file) { return read_scene_file(std::string(CSGEN_SOURCE_DIR) + "/scenes/" + file); }
ContactFormation cf(const Scene& s, const std::string& text) { return parse_contact_formation(text, s, "", ""); }

struct State {
  StateCertificate cert;
  ConstraintSystem sys;
  StateAnchor anchor() const { return {&cert, &sys}; }
};
State certified(const Scene& s, const ContactFormation& c, const std::string& vertices, bool exact) {
  CertifyOptions o;
  std::vector<std::array<double, 2>> g;
  for (const auto& p : parse_vertex_list(vertices)) g.push_back({to_double(p.x), to_double(p.y)});
  o.guess = g;
  o.prefer_exact = exact;
  CertifyResult r = certify_state(s, c, o);
  EXPECT_TRUE(r.certified) << to_string(c) << ": " << r.reason;
  return State{*r.certificate, ConstraintSystem(s, c)};
}

TEST(Joins, ALinkTurningAboutACornerGoesTheLongWayRound) {
  // segment_triangle: A = (0,0), (6,0), (2,3); one link of 2.5. {v1-v0}:
  // the link's end p0 at A's corner v1 = (6,0), the link turning about it.
  // The directions of e0 (180 deg) and e1 (143.13 deg) bound the wedge of A
  // at v1; everything else is free, so {v1-v0}'s configurations are one arc
  // of 323 degrees: one region. p1 = (4.5, 2) (126.87 deg) and p1 = (4.5, -2)
  // (233.13 deg) lie on either side of the wedge: the short way between them
  // crosses A, the long way (through 0 deg, right of v1) joins them.
  const Scene s = scene("segment_triangle.json");
  const ContactFormation c = cf(s, "{v1-v0}");
  for (bool exact : {true, false}) {
    const State a = certified(s, c, "6,0 4.5,2", exact), b = certified(s, c, "6,0 4.5,-2", exact);
    const JoinOutcome j = join_representatives(s, a.anchor(), b.anchor());
    ASSERT_TRUE(j.joined) << (exact ? "exact: " : "boxes: ") << j.reason;
    // Every sample keeps p0 at v1; some pass right of it (x > 6): the long way.
    bool right = false;
    for (const auto& q : j.path->samples) {
      EXPECT_NEAR(q[0], 6.0, 1e-9);
      EXPECT_NEAR(q[1], 0.0, 1e-9);
      right = right || q[2] > 6.5;
    }
    EXPECT_TRUE(right);
  }
}

TEST(Joins, TheTwoOrientationsOfALinkThroughACornerAreNotJoined) {
  // {v2-e0}: A's top corner v2 = (2,3) inside the link. The link's line
  // through v2 must stay out of A's wedge at v2, so the link's direction
  // lies in one of two opposite arcs: pointing right (p0 left of v2) or
  // left; turning from one to the other would sweep the link through A. Two
  // regions: no CF-compliant path may join them.
  const Scene s = scene("segment_triangle.json");
  const ContactFormation c = cf(s, "{v2-e0}");
  // p0 = (0.5, 3), p1 = (3, 3): horizontal to the right, v2 at 0.6 of the link;
  // p0 = (3.5, 3), p1 = (1, 3): horizontal to the left.
  const State a = certified(s, c, "0.5,3 3,3", true), b = certified(s, c, "3.5,3 1,3", true);
  const JoinOutcome j = join_representatives(s, a.anchor(), b.anchor());
  EXPECT_FALSE(j.joined) << j.reason;
}

}  // namespace
}  // namespace csgen

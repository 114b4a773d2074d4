// The exact tests of topology/unrealizable.h: CFs on which each must fire,
// with the geometric argument, and close CFs that have configurations (states
// of the certified graphs, or built by hand) on which it must not.

#include <gtest/gtest.h>

#include "csgen/kernel/scene_io.h"
#include "csgen/testing/construct.h"
#include "csgen/topology/classify.h"
#include "csgen/topology/unrealizable.h"

namespace csgen {
namespace {

using Argument = std::optional<std::string> (*)(const RuleContext&, const ContactFormation&);

Scene scene(const std::string& file) { return read_scene_file(std::string(CSGEN_SOURCE_DIR) + "/scenes/" + file); }
// Convex triangle v0 (1.996667, 2.99555), v1 (0, 0), v2 (6, 0); links 4.8, 4.24, 5.59.
const Scene& paper() { return builtin_paper_scene(); }

bool fires(Argument test, const Scene& s, const std::string& text) {
  return test(RuleContext(s), parse_contact_formation(text, s, "", "")).has_value();
}

TEST(Unrealizable, AVertexOfAnEdgeInsideALinkOnTheEdgesLine) {
  const Argument t = vertex_of_an_edge_inside_a_link_on_its_line;
  // Link 0 along e2 (v2 v0) puts the joint v1 on e2's line; link 1 from there
  // through A's v0 (not its end: v0-e1 is a vertex inside the link) lies on
  // that line too, across v0, so it overlaps e2 and e2-e1 covers v0-e1.
  EXPECT_TRUE(fires(t, paper(), "{e2-e0, v0-e1}"));
  // The same with the link's own line contact: link 2 along e1 (v1 v2) and
  // A's v1 inside link 2: e1-e2 covers v1-e2.
  EXPECT_TRUE(fires(t, paper(), "{e1-e2, v1-e2}"));
  // Link 2's end v2 at A's v1 and A's v0 inside link 2: the link lies on
  // e0's line (v0 v1) from v1 past v0, over all of e0: e0-e2 would be a PC.
  EXPECT_TRUE(fires(t, paper(), "{v0-e2, v1-v2}"));
  // Both ends of e0 inside link 0: the link holds e0, and e0-e0 is a PC.
  EXPECT_TRUE(fires(t, paper(), "{v0-e0, v1-e0}"));
  // v1 does not bound e2: link 1 turns about v1 off e2's line. A certified
  // state of the paper's graph.
  EXPECT_FALSE(fires(t, paper(), "{e2-e0, v1-e1}"));
  // A's v0 inside link 1, and link 0 along e2 too but with the vertex contact
  // on link 2, which shares no point with link 0: not this argument.
  EXPECT_FALSE(fires(t, paper(), "{e2-e0, v0-e2}"));
}

TEST(Unrealizable, LinksAlongTwoEdgesWithoutTheirCorner) {
  const Argument t = links_along_two_edges_without_their_corner;
  // Links 0 and 1 along e1 (v1 v2) and e2 (v2 v0): their joint v1 is on both
  // lines, so at A's corner v2; the links run along A's edges from there, so
  // A's corner fills their wedge, the joint is concave and v2-v1 is a PC.
  EXPECT_TRUE(fires(t, paper(), "{e1-e0, e2-e1}"));
  EXPECT_FALSE(fires(t, paper(), "{e1-e0, e2-e1, v2-v1}"));
  // Links 0 and 2 along two edges: no joint between them.
  EXPECT_FALSE(fires(t, paper(), "{e1-e0, e2-e2}"));
  // The notch's reflex vertex v4 (3, 1.5) between the walls e3 and e4: the
  // joint sits there and no line contact covers a pair with a reflex vertex.
  const Scene notch = scene("notch_two_links.json");
  EXPECT_TRUE(fires(t, notch, "{e3-e0, e4-e1}"));
  // With the corner contact the CF is realizable: link 0 from v4 up e3 and
  // out past v3 (3 > |e3| = 2.69), link 1 down from v4 along e4 (2 < 2.69),
  // the joint turning 136 degrees (limit 150).
  EXPECT_FALSE(fires(t, notch, "{e3-e0, e4-e1, v4-v1}"));
}

TEST(Unrealizable, ALinkBetweenTwoPointsOfAnEdgeLine) {
  const Argument t = link_between_two_points_of_an_edge_line;
  // Links 0 and 2 along e1 (v1 (0, 0) to v2 (6, 0)): v1 and v2 of the chain
  // are on the line y = 0, so link 1 is too; no joint folds, so all three run
  // one way, and with links 0 and 2 each overlapping [0, 6], link 1 between
  // them lies inside it: e1-e1 touches and is a PC.
  EXPECT_TRUE(fires(t, paper(), "{e1-e0, e1-e2}"));
  EXPECT_FALSE(fires(t, paper(), "{e1-e0, e1-e1, e1-e2}"));
  // Link 0 along e1 and the chain's v2 inside e1: link 1 runs from link 0's
  // end, on e1's side of it, to a point of the open edge.
  EXPECT_TRUE(fires(t, paper(), "{e1-e0, e1-v2}"));
  // The chain's v1 at A's v1, an end of e1, and v2 inside e1: link 1 is a
  // piece of e1.
  EXPECT_TRUE(fires(t, paper(), "{e1-v2, v1-v1}"));
  // Link 0 along e1 and link 1's far end at A's v2 (6, 0), e1's other end:
  // link 1 reaches it along the line from inside the edge.
  EXPECT_TRUE(fires(t, paper(), "{e1-e0, v2-v2}"));
  // Both ends of link 1 at A's v1: the guard (no configuration at all, and
  // rule 1's case), not this argument.
  EXPECT_FALSE(fires(t, paper(), "{v1-v1, v1-v2}"));
  // Links 0 and 2 along different edges, and a link along e1 with its next
  // link's far end on e1: link 1 may leave the line (states of the paper's graph
  // below are checked by Graph.PapersExampleEndToEnd).
  EXPECT_FALSE(fires(t, paper(), "{e1-e0, e2-e2}"));
  EXPECT_FALSE(fires(t, paper(), "{e1-e0, e1-v3}"));
}

TEST(Unrealizable, APinnedVertexOutOfReach) {
  const Argument t = pinned_vertex_out_of_reach;
  // The chain's v1 at A's v2 (6, 0), and link 2 along e0, the line through
  // (0, 0) and (1.996667, 2.99555) (|e0| = 3.6): its distance from v2 is
  // 6 * 2.99555 / 3.6 = 4.99, beyond link 1 (4.24) that would bring v2 there.
  EXPECT_TRUE(fires(t, paper(), "{e0-e2, v2-v1}"));
  // From v0 at A's v2, links 0 and 1 (9.04) reach e0's line.
  EXPECT_FALSE(fires(t, paper(), "{e0-e2, v2-v0}"));
  // The chain's v0 at A's v0, and A's v2 (|e2| = 5.0 away) inside link 0
  // (4.8) or at the joint v1: out of reach.
  EXPECT_TRUE(fires(t, paper(), "{v0-v0, v2-e0}"));
  EXPECT_TRUE(fires(t, paper(), "{v0-v0, v2-v1}"));
  // A's v1 (|e0| = 3.6 from v0) inside link 0: within reach.
  EXPECT_FALSE(fires(t, paper(), "{v0-v0, v1-e0}"));
  // The chain's v1 at A's v2 and its v3 in e0 (4.99 from v2 at the nearest,
  // links 1 and 2 are 9.83): within reach.
  EXPECT_FALSE(fires(t, paper(), "{e0-v3, v2-v1}"));
}

TEST(Unrealizable, ALineContactWithItsLinksEndInsideTheEdge) {
  const Argument t = line_contact_with_its_links_end_inside_the_edge;
  // Link 1 along e1 (y = 0, A above it) with its end v2 inside e1: link 2
  // either runs on along y = 0 or turns down (the joint is convex, and e1-e1
  // covers e1-v2), or turns up into A.
  EXPECT_TRUE(fires(t, paper(), "{e1-e1, e1-v2}"));
  EXPECT_TRUE(fires(t, paper(), "{e1-e1, e1-v1}"));
  // The chain's end v3 inside e1 with link 2 along it: a convex end.
  EXPECT_TRUE(fires(t, paper(), "{e1-e2, e1-v3}"));
  // v3 is no end of link 1, and e0 is another edge.
  EXPECT_FALSE(fires(t, paper(), "{e1-e1, e1-v3}"));
  EXPECT_FALSE(fires(t, paper(), "{e1-e1, e0-v2}"));
}

TEST(Unrealizable, NamesTheArgument) {
  const auto why = unrealizable(RuleContext(paper()), parse_contact_formation("{e1-e1, e2-e0}", paper(), "", ""));
  ASSERT_TRUE(why.has_value());
  EXPECT_EQ(*why, "e2-e0 and e1-e1 put joint v1 at A's corner v2, where it is concave: v2-v1 would be a PC");
  EXPECT_FALSE(unrealizable(RuleContext(paper()), parse_contact_formation("{v0-e0, v1-e1, v2-e2}", paper(), "", "")));
}

}  // namespace
}  // namespace csgen

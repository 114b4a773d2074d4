// Each pruning rule: a CF on which it must fire and a close one on which it
// must not, with the geometric reason in the comment.

#include <gtest/gtest.h>

#include "csgen/testing/construct.h"
#include "csgen/kernel/scene_io.h"
#include "csgen/topology/classify.h"
#include "csgen/topology/pruning_rules.h"

namespace csgen {
namespace {

using Rule = bool (*)(const RuleContext&, const ContactFormation&);

Scene scene(const std::string& file) { return read_scene_file(std::string(CSGEN_SOURCE_DIR) + "/scenes/" + file); }
const Scene& paper() { return builtin_paper_scene(); }  // convex triangle; links 4.8, 4.24, 5.59
Scene square(std::vector<Rational> links) {
  return testing::make_scene({{0, 0}, {2, 0}, {2, 2}, {0, 2}}, std::move(links));
}

bool fires(Rule rule, const Scene& s, const std::string& text) {
  return rule(RuleContext(s), parse_contact_formation(text, s, "", ""));
}

TEST(Rule1, AVertexTouchesAtMostOneElement) {
  // A's v0 on links 0 and 1 at once: the links would overlap or cross.
  EXPECT_TRUE(fires(rule1_vertex_contacts_two_elements, paper(), "{v0-e0, v0-e1}"));
  // B's v1 on A's e0 and at A's v2: v2 is not on the open edge e0.
  EXPECT_TRUE(fires(rule1_vertex_contacts_two_elements, paper(), "{e0-v1, v2-v1}"));
  // Two different A vertices on one link is another matter.
  EXPECT_FALSE(fires(rule1_vertex_contacts_two_elements, paper(), "{v0-e0, v1-e0}"));
}

TEST(Rule2, ConvexAOnly) {
  // One link along two edge lines of a convex polygon: impossible.
  EXPECT_TRUE(fires(rule2_link_contacts_two_edges_or_apart_vertices, paper(), "{e0-e1, e1-e1}"));
  // The square's diagonal v0..v2 would cut through A.
  EXPECT_TRUE(fires(rule2_link_contacts_two_edges_or_apart_vertices, square({Rational(3)}), "{v0-e0, v2-e0}"));
  // v0 and v2 of the triangle share edge e2: allowed.
  EXPECT_FALSE(fires(rule2_link_contacts_two_edges_or_apart_vertices, paper(), "{v0-e1, v2-e1}"));
  // The notch is not convex: the rule does not apply (link 0 can rest on both rims).
  Scene notch = scene("notch_two_links.json");
  EXPECT_FALSE(fires(rule2_link_contacts_two_edges_or_apart_vertices, notch, "{v3-e0, v5-e0}"));
  EXPECT_FALSE(fires(rule2_link_contacts_two_edges_or_apart_vertices, notch, "{e2-e0, e5-e0}"));
}

TEST(Rule3, VertexVertexPairsNeedEqualLengths) {
  // v0, v1 bound e0 (|e0|^2 = 12.959998...), B's v1, v2 bound link 1 (4.24^2 = 17.9776).
  EXPECT_TRUE(fires(rule3_vv_pair_lengths_differ, paper(), "{v0-v1, v1-v2}"));
  // Square side 2 against a link of length 2: both ends can coincide.
  EXPECT_FALSE(fires(rule3_vv_pair_lengths_differ, square({Rational(2), Rational(1)}), "{v0-v0, v1-v1}"));
  EXPECT_TRUE(fires(rule3_vv_pair_lengths_differ, square({Rational(1), Rational(2)}), "{v0-v0, v1-v1}"));
}

TEST(Rule4, EdgeOfALongerThanTheLink) {
  // A's v1, v2 bound e1 (length 6) and both lie on the closed link 0 (4.8): no.
  EXPECT_TRUE(fires(rule4_edge_of_A_longer_than_link, paper(), "{v1-e0, v2-v1}"));
  // e0 (3.6) fits on link 0 (4.8).
  EXPECT_FALSE(fires(rule4_edge_of_A_longer_than_link, paper(), "{v0-e0, v1-e0}"));
}

TEST(Rule5, LinkLongerThanTheEdgeOfA) {
  // B's v0, v1 bound link 0 (4.8); A's v0 and e0 lie on the closed e0 (3.6): no.
  EXPECT_TRUE(fires(rule5_link_longer_than_edge_of_A, paper(), "{v0-v0, e0-v1}"));
  // Link 2 (5.59) with both ends on e1 (6): fits.
  EXPECT_FALSE(fires(rule5_link_longer_than_edge_of_A, paper(), "{e1-v2, e1-v3}"));
}

TEST(Rule6, LineContactNextToTwoVertexContacts) {
  // v0, v1 bound e0; link 1 lies on e0 and is adjacent to link 0 (through v0).
  EXPECT_TRUE(fires(rule6_line_contact_next_to_vertex_contacts, paper(), "{e0-e1, v0-e0, v1-e2}"));
  // Link 0 itself on e0 is not adjacent to link 0 or link 2.
  EXPECT_FALSE(fires(rule6_line_contact_next_to_vertex_contacts, paper(), "{e0-e0, v0-e0, v1-e2}"));
}

TEST(Rule7, CornerContactMustBeTheSharedVertex) {
  // Square corner v1 between e0 and e1: links 0 and 1 on them share B's v1,
  // which must be the vertex at the corner; B's v0 there is impossible.
  Scene sq = square({Rational(1), Rational(1), Rational(1)});
  EXPECT_TRUE(fires(rule7_corner_contact_off_shared_vertex, sq, "{e0-e0, e1-e1, v1-v0}"));
  EXPECT_FALSE(fires(rule7_corner_contact_off_shared_vertex, sq, "{e0-e0, e1-e1, v1-v1}"));
  // Links 0 and 2 (one link between) share no vertex: any B vertex at the corner fires.
  EXPECT_TRUE(fires(rule7_corner_contact_off_shared_vertex, sq, "{e0-e0, e1-e2, v1-v1}"));
  // Restriction (DESIGN §4): one A edge twice is not a corner; {e1-e0, e1-e1, v1-v2}
  // is realizable (two straight links along e1, the next joint at the corner v1).
  EXPECT_FALSE(fires(rule7_corner_contact_off_shared_vertex, paper(), "{e1-e0, e1-e1, v1-v2}"));
}

TEST(Rule7, OuterEndAtAReflexCornerIsRealizable) {
  // Found by the property test. The V notch (0,0) (8,0) (8,4) (5,4) (3.5,2)
  // (2,4) (0,4) has walls of length 2.5 along (-1.5,-2) and (-1.5,2). The
  // chain starts at the reflex tip v4, runs 1 up the left wall e4 to
  // (2.9, 2.8), crosses the V horizontally (1.2) to the right wall e3 at
  // (4.1, 2.8), and runs 1 up it to (4.7, 3.6). Links 0 and 2 lie on the two
  // walls meeting at v4 with one link between, and B's v0 sits at v4: the
  // printed rule 7 rejects this free configuration's CF.
  Scene notch = testing::make_scene(testing::base_polygon(2), {Rational(1), ratio(6, 5), Rational(1)});
  const Configuration cfg = Configuration::from_vertices(notch.chain, parse_vertex_list("3.5,2 2.9,2.8 4.1,2.8 4.7,3.6"));
  const Classification c = classify_exact(notch, cfg);
  EXPECT_TRUE(c.free);
  EXPECT_EQ(to_string(c.cf), "{e3-e2, e4-e0, v4-v0}");
  EXPECT_FALSE(rule7_corner_contact_off_shared_vertex(RuleContext(notch), c.cf));
}

TEST(Rule8, VertexOnLinkAndLinkEndOnTheAdjacentEdge) {
  // Link 0 through A's v0 with its end v1 on e0 (bounded by v0): it would lie along e0.
  EXPECT_TRUE(fires(rule8_vertex_on_link_and_link_end_on_edge, paper(), "{v0-e0, e0-v1}"));
  // Convex A: even when the edge is not v0's (a chord through A).
  EXPECT_TRUE(fires(rule8_vertex_on_link_and_link_end_on_edge, paper(), "{v0-e0, e1-v1}"));
  // Non-convex notch: link 0 on the rim v3 with its end on e5 (not v3's edge) is possible...
  Scene notch = scene("notch_two_links.json");
  EXPECT_FALSE(fires(rule8_vertex_on_link_and_link_end_on_edge, notch, "{v3-e0, e5-v1}"));
  // ...but not with its end on e3, which v3 bounds.
  EXPECT_TRUE(fires(rule8_vertex_on_link_and_link_end_on_edge, notch, "{v3-e0, e3-v1}"));
  // The end must be the link's own vertex.
  EXPECT_FALSE(fires(rule8_vertex_on_link_and_link_end_on_edge, paper(), "{v0-e0, e0-v2}"));
}

TEST(Rule9, LineContactAndVertexContactOnTheNextLink) {
  // Link 0 on e1 and B's v2 (on link 1, not link 0) at A's v1 (which bounds e1):
  // link 1 would lie on e1 too.
  EXPECT_TRUE(fires(rule9_line_contact_and_vertex_contact_on_next_link, paper(), "{e1-e0, v1-v2}"));
  // Restriction (DESIGN §4): with link 1 on e1 as well the CF is realizable.
  EXPECT_FALSE(fires(rule9_line_contact_and_vertex_contact_on_next_link, paper(), "{e1-e0, e1-e1, v1-v2}"));
  // B's v1 is a vertex of link 0: not this rule.
  EXPECT_FALSE(fires(rule9_line_contact_and_vertex_contact_on_next_link, paper(), "{e1-e0, v1-v1}"));
}

TEST(Rule10, LineContactAndLinkEndOnAnAdjacentEdge) {
  // Link 0 on e0's line cannot have its end v1 in the open edge e1 (the lines
  // meet only at v1 of A, which is not in the open e1).
  EXPECT_TRUE(fires(rule10_line_contact_and_link_end_on_adjacent_edge, paper(), "{e0-e0, e1-v1}"));
  EXPECT_FALSE(fires(rule10_line_contact_and_link_end_on_adjacent_edge, paper(), "{e0-e0, e1-v2}"));
}

TEST(Rules, FirstFiringRuleIsReported) {
  EXPECT_EQ(first_firing_rule(RuleContext(paper()), parse_contact_formation("{v0-e0, v0-e1}", paper(), "", "")), 1);
  EXPECT_EQ(first_firing_rule(RuleContext(paper()), parse_contact_formation("{v0-e0, v1-e1, v2-e2}", paper(), "", "")), 0);
}

}  // namespace
}  // namespace csgen

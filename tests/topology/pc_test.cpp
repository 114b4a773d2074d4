#include <gtest/gtest.h>

#include "csgen/testing/construct.h"
#include "csgen/kernel/input_error.h"
#include "csgen/kernel/scene_io.h"
#include "csgen/topology/contact_formation.h"

namespace csgen {
namespace {

const Scene& paper() { return builtin_paper_scene(); }  // A: 3 vertices; B: 3 links, vertices v0..v3

std::string parse_error(const std::string& text) {
  try {
    parse_contact_formation(text, paper(), "", "--cf");
  } catch (const InputError& e) {
    EXPECT_EQ(e.place(), "--cf");
    return e.problem();
  }
  ADD_FAILURE() << "accepted " << text;
  return {};
}

TEST(PrincipalContact, ParsesAndPrintsThePapersNotation) {
  PrincipalContact pc = parse_principal_contact("v2-e1", paper(), "", "");
  EXPECT_EQ(pc.a, Element::vertex(2));
  EXPECT_EQ(pc.b, Element::edge(1));
  EXPECT_EQ(pc.type(), PrincipalContact::Type::VE);
  EXPECT_EQ(to_string(pc), "v2-e1");
  for (const char* t : {"e0-v3", "v1-v0", "e2-e0"}) EXPECT_EQ(to_string(parse_principal_contact(t, paper(), "", "")), t);
}

TEST(PrincipalContact, NamesElementsTheSceneDoesNotHave) {
  EXPECT_EQ(parse_error("{v7-e0}"), "PC \"v7-e0\": polygon A has no vertex v7 (it has v0..v2)");
  EXPECT_EQ(parse_error("{e3-v0}"), "PC \"e3-v0\": polygon A has no edge e3 (it has e0..e2)");
  EXPECT_EQ(parse_error("{v0-v4}"), "PC \"v0-v4\": chain B has no vertex v4 (it has v0..v3)");
  EXPECT_EQ(parse_error("{v0-e3}"), "PC \"v0-e3\": chain B has no link e3 (it has e0..e2)");
}

TEST(PrincipalContact, RejectsMalformedText) {
  const std::string expected =
      ": expected <A element>-<B element> such as v2-e1, e0-v3, v1-v0 or e2-e0";
  EXPECT_EQ(parse_error("v1e0"), "bad principal contact \"v1e0\"" + expected);
  EXPECT_EQ(parse_error("x1-e0"), "bad principal contact \"x1-e0\"" + expected);
  EXPECT_EQ(parse_error("v01-e0"), "bad principal contact \"v01-e0\"" + expected);
  EXPECT_EQ(parse_error("v-e0"), "bad principal contact \"v-e0\"" + expected);
  EXPECT_EQ(parse_error("{}"), "a contact formation needs at least one PC");
  EXPECT_EQ(parse_error("{v0-e0, v0-e0}"), "PC \"v0-e0\" is given twice");
}

TEST(ContactFormation, IsASortedSetPrintedInThePapersOrder) {
  ContactFormation cf = parse_contact_formation("v2-e2 v0-e0,{v1-e1}", paper(), "", "");
  EXPECT_EQ(to_string(cf), "{v0-e0, v1-e1, v2-e2}");
  // Edges sort before vertices, then by index: DESIGN's {e1-e0, e1-e1, v1-v2}.
  EXPECT_EQ(to_string(parse_contact_formation("{v1-v2, e1-e1, e1-e0}", paper(), "", "")), "{e1-e0, e1-e1, v1-v2}");
  EXPECT_TRUE(cf.contains({Element::vertex(1), Element::edge(1)}));
  EXPECT_FALSE(cf.contains({Element::vertex(1), Element::edge(0)}));
  EXPECT_EQ(cf, parse_contact_formation(std::vector<std::string>{"v1-e1", "v2-e2", "v0-e0"}, paper(), "", ""));
}

TEST(Seeds, AreParsedAgainstTheSceneWithTheirPlace) {
  std::vector<Seed> seeds = parse_seeds(paper());
  ASSERT_EQ(seeds.size(), 1u);
  EXPECT_EQ(to_string(seeds[0].cf), "{v0-e0, v1-e1, v2-e2}");
  Scene bad = parse_scene_text(R"({"polygon": {"vertices": [[0,0],[6,0],[2,3]]}, "chain": {"links": [2.5]},
                                   "seeds": [{"cf": ["v2-e0"]}, {"cf": ["v7-e0"]}]})",
                               "tri.json");
  try {
    parse_seeds(bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "tri.json: seeds[1].cf: PC \"v7-e0\": polygon A has no vertex v7 (it has v0..v2)");
  }
}

}  // namespace
}  // namespace csgen

// The facade <csgen/csgen.h>, included alone (it must compile on its own and
// pull in no CGAL or Eigen header): each entry point on a case with a known
// answer.

#include "csgen/csgen.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include <unistd.h>

namespace {

#ifdef CGAL_VERSION_NR
#error "<csgen/csgen.h> must not include CGAL"
#endif
#ifdef EIGEN_WORLD_VERSION
#error "<csgen/csgen.h> must not include Eigen"
#endif

const char* kTriangle = R"({"name": "triangle", "polygon": {"vertices": [["0","0"],["6","0"],["2","3"]]},
                            "chain": {"links": ["2.5"]}, "seeds": [{"cf": ["e0-v0"]}]})";

TEST(Facade, ScenesFromAFileTextOrCode) {
  const csgen::Scene paper = csgen::load_scene("paper");
  EXPECT_EQ(paper.chain.links(), 3u);
  EXPECT_EQ(paper.polygon.size(), 3u);
  const csgen::Scene text = csgen::scene_from_text(kTriangle);
  const csgen::Scene code = csgen::make_scene({{0, 0}, {6, 0}, {2, 3}}, {csgen::Rational(5, 2)});
  EXPECT_EQ(text.polygon.vertices(), code.polygon.vertices());
  EXPECT_EQ(text.chain.lengths(), code.chain.lengths());
  // Three collinear vertices are no polygon: an InputError naming the place.
  EXPECT_THROW(csgen::make_scene({{0, 0}, {1, 0}, {2, 0}}, {csgen::Rational(1)}), csgen::InputError);
  EXPECT_THROW(csgen::scene_from_text("{\"polygon\": 3}"), csgen::InputError);
}

TEST(Facade, ClassifiesExactly) {
  const csgen::Scene s = csgen::scene_from_text(kTriangle);
  // (3, 0) on the bottom edge e0, the link straight down to (3, -5/2):
  // exactly {e0-v0}, free.
  csgen::ClassifyReport c = csgen::classify_configuration(s, csgen::parse_vertices("3,0 3,-5/2"));
  EXPECT_EQ(c.cf, csgen::parse_cf(s, "{e0-v0}"));
  EXPECT_TRUE(c.free);
  EXPECT_EQ(c.b_vertex_labels, (std::vector<std::string>{"convex", "no contact"}));
  // Straight up instead: it crosses e1 (3x + 4y = 18) at (3, 9/4), into A.
  c = csgen::classify_configuration(s, csgen::parse_vertices("3,0 3,5/2"));
  EXPECT_FALSE(c.free);
  EXPECT_FALSE(c.why_not_free.empty());
  // A link of length 2 where the scene says 5/2.
  try {
    csgen::classify_configuration(s, csgen::parse_vertices("0,-1 2,-1"));
    FAIL() << "accepted a wrong link length";
  } catch (const csgen::InputError& e) {
    EXPECT_EQ(e.place(), "vertices");
  }
  EXPECT_THROW(csgen::parse_cf(s, "{v7-e0}"), csgen::InputError);
}

TEST(Facade, CertifiesTheSeedAndItsFigureEightTransition) {
  const csgen::Scene paper = csgen::load_scene("paper");
  const csgen::ContactFormation seed = csgen::parse_cf(paper, "{v0-e0, v1-e1, v2-e2}");
  const csgen::CertifyResult st = csgen::certify(paper, seed, paper.seeds.at(0).guess);
  ASSERT_TRUE(st.certified) << st.reason;
  EXPECT_EQ(st.certificate->cf, seed);
  EXPECT_EQ(st.certificate->dimension, 2);  // 8 unknowns, 3 link lengths + 3 incidences
  // The paper's Fig. 8: v0-e0 -> v0-v0 (category 7), an arrival.
  const csgen::TransitionReport t =
      csgen::find_certified_transition(paper, seed, csgen::parse_cf(paper, "{v0-v0, v1-e1, v2-e2}"));
  ASSERT_TRUE(t.outcome.has_value());
  EXPECT_EQ(t.outcome->status, csgen::TransitionOutcome::Status::Valid) << t.outcome->reason;
  EXPECT_TRUE(t.outcome->path.has_value());
  EXPECT_THROW(csgen::certify(paper, seed, csgen::FloatGuess{{0, 0}}), csgen::InputError);
}

TEST(Facade, GeneratesVerifiesAndValidates) {
  const csgen::Scene s = csgen::scene_from_text(kTriangle);
  const csgen::ContactStateGraph g = csgen::generate(s);
  EXPECT_EQ(g.states.size(), 18u);  // the segment-against-triangle graph (tests/graph)
  const std::string path = ::testing::TempDir() + "/csgen_facade_" + std::to_string(getpid()) + ".json";
  std::ofstream(path) << csgen::graph_text(g);
  const csgen::proofs::VerifyReport r = csgen::verify_file(path, 2);
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.states, 18u);
  // The graph's own float views as a foreign graph: everything confirmed.
  const csgen::Validation v = csgen::validate(s, path);
  EXPECT_EQ(v.state_counts.confirmed, 18u);
  EXPECT_FALSE(v.refuted());
  std::remove(path.c_str());
  EXPECT_THROW(csgen::verify_file(path), csgen::InputError);
}

}  // namespace

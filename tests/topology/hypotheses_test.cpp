#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "csgen/kernel/scene_io.h"
#include "csgen/topology/hypotheses.h"
#include "csgen/topology/neighbours.h"

namespace csgen {
namespace {

Scene scene(const std::string& file) { return read_scene_file(std::string(CSGEN_SOURCE_DIR) + "/scenes/" + file); }
ContactFormation cf(const Scene& s, const std::string& text) { return parse_contact_formation(text, s, "", ""); }

std::vector<std::string> names(const std::vector<ContactFormation>& cfs) {
  std::vector<std::string> out;
  for (const auto& c : cfs) out.push_back(to_string(c));
  return out;
}

TEST(Neighbours, OfEachPcType) {
  const Scene& s = builtin_paper_scene();  // triangle; three links, vertices v0..v3
  auto nb = [&](const char* pc) {
    std::vector<std::string> out;
    for (const auto& q : neighbouring_pcs(s, parse_principal_contact(pc, s, "", ""))) out.push_back(to_string(q));
    return out;
  };
  // v1-e1: keep A's v1, B's e1 -> its ends v1, v2; keep B's e1, A's v1 -> its edges e0, e1.
  EXPECT_EQ(nb("v1-e1"), (std::vector<std::string>{"e0-e1", "e1-e1", "v1-v1", "v1-v2"}));
  // e2-e0: A's e2 with B's v0, v1; B's e0 with A's v2, v0 (e2 runs from v2 to v0).
  EXPECT_EQ(nb("e2-e0"), (std::vector<std::string>{"e2-v0", "e2-v1", "v0-e0", "v2-e0"}));
  // e0-v0: B's end vertex v0 bounds only e0.
  EXPECT_EQ(nb("e0-v0"), (std::vector<std::string>{"e0-e0", "v0-v0", "v1-v0"}));
  // v0-v3 (B's last vertex): A's v0 bounds e2 and e0.
  EXPECT_EQ(nb("v0-v3"), (std::vector<std::string>{"e0-v3", "e2-v3", "v0-e2"}));
}

TEST(Hypotheses, SinglePcOnSegmentTriangle) {
  Scene s = scene("segment_triangle.json");
  // {v2-e0}: only "change" is allowed for one PC (keep-all and remove-all are
  // excluded): to v2-v0, v2-v1 (the link's ends) or e1-e0, e2-e0 (v2's edges).
  // Single-PC CFs are never pruned: every rule needs two PCs.
  HypothesisReport r = hypothesize(s, cf(s, "{v2-e0}"));
  EXPECT_EQ(r.raw_assignments, 4u);
  EXPECT_EQ(r.candidates, 4u);
  EXPECT_EQ(r.pruned(), 0u);
  EXPECT_EQ(names(r.hypotheses), (std::vector<std::string>{"{e1-e0}", "{e2-e0}", "{v2-v0}", "{v2-v1}"}));
}

TEST(Hypotheses, ThePapersSeed) {
  const Scene& s = builtin_paper_scene();
  const ContactFormation seed = cf(s, "{v0-e0, v1-e1, v2-e2}");
  HypothesisReport r = hypothesize(s, seed);
  // Each vi-ei has 4 neighbours (vi-vi, vi-v(i+1), and vi's two edges with ei),
  // so 6 actions per PC: 6^3 - 2 (all keep, all remove) = 214 assignments.
  EXPECT_EQ(r.raw_assignments, 214u);
  // No two assignments give the same set: changed PCs keep their own A vertex
  // or move to one of its edges paired with their own link, so images of
  // different PCs never coincide.
  EXPECT_EQ(r.candidates, 214u);
  EXPECT_EQ(r.pruned() + r.hypotheses.size(), r.candidates);
  auto has = [&](const char* text) {
    return std::find(r.hypotheses.begin(), r.hypotheses.end(), cf(s, text)) != r.hypotheses.end();
  };
  // The paper's Fig. 8 target (v0-e0 -> v0-v0, others kept) survives every rule.
  EXPECT_TRUE(has("{v0-v0, v1-e1, v2-e2}"));
  // B's v1 touching A's v0 and v1: rule 1.
  EXPECT_FALSE(has("{v0-v1, v1-v1, v2-e2}"));
  // v0-v1 and v1-v2: A's v0v1 = e0 (|e0|^2 = 12.959998...) against link 1 (4.24): rule 3.
  EXPECT_FALSE(has("{v0-v1, v1-v2, v2-e2}"));
  EXPECT_TRUE(has("{e1-e1, v0-e0, v2-e2}"));
  // Removing two PCs leaves a single one: {v1-e1} survives.
  EXPECT_TRUE(has("{v1-e1}"));
  for (const auto& h : r.hypotheses) {
    EXPECT_TRUE(is_ln_neighbour(s, seed, h)) << to_string(h);
    EXPECT_LE(h.cardinality(), seed.cardinality());
  }
}

TEST(Hypotheses, SwappingTwoNeighbouringPcsIsNotAHypothesis) {
  // {e0-e0, v1-e0}: e0-e0 -> v1-e0 and v1-e0 -> e0-e0 would give the CF back.
  Scene s = scene("segment_triangle.json");
  const ContactFormation c = cf(s, "{e0-e0, v1-e0}");
  HypothesisReport r = hypothesize(s, c);
  EXPECT_EQ(std::count(r.hypotheses.begin(), r.hypotheses.end(), c), 0);
  // (2 + 4) * (2 + 4) - 2 = 34 assignments.
  EXPECT_EQ(r.raw_assignments, 34u);
}

TEST(LnNeighbour, FollowsPaperSectionFour) {
  const Scene& s = builtin_paper_scene();
  const ContactFormation seed = cf(s, "{v0-e0, v1-e1, v2-e2}");
  EXPECT_TRUE(is_ln_neighbour(s, seed, cf(s, "{v0-v0, v1-e1, v2-e2}")));
  EXPECT_TRUE(is_ln_neighbour(s, seed, cf(s, "{v1-e1}")));
  EXPECT_FALSE(is_ln_neighbour(s, seed, seed));                               // not itself
  EXPECT_FALSE(is_ln_neighbour(s, seed, cf(s, "{v0-e2}")));                    // v0-e2 neighbours none of them
  EXPECT_FALSE(is_ln_neighbour(s, cf(s, "{v1-e1}"), cf(s, "{v1-v1, v1-v2}")));  // card grows
}

TEST(Hypotheses, TooManyAssignmentsIsAnExhaustedResource) {
  const Scene& s = builtin_paper_scene();
  // Every vi-ej has 4 neighbours (vi with ej's two end vertices, vi's two
  // edges with ej: see ThePapersSeed), so 6 actions per PC. The seed: 6^3 - 2.
  EXPECT_EQ(hypothesis_assignments(s, cf(s, "{v0-e0, v1-e1, v2-e2}")), 214u);
  // All nine vi-ej of the paper's scene: 6^9 - 2 = 10 077 694 assignments,
  // beyond the limit of 10^6 (a fuzzer's CF: walking them took minutes).
  const ContactFormation nine = cf(s, "{v0-e0, v0-e1, v0-e2, v1-e0, v1-e1, v1-e2, v2-e0, v2-e1, v2-e2}");
  EXPECT_EQ(hypothesis_assignments(s, nine), 10077694u);
  EXPECT_THROW(hypothesize(s, nine), std::length_error);
  // Seven of them: 6^7 - 2 = 279 934, within the limit.
  EXPECT_EQ(hypothesis_assignments(s, cf(s, "{v0-e0, v0-e1, v0-e2, v1-e0, v1-e1, v1-e2, v2-e0}")), 279934u);
}

}  // namespace
}  // namespace csgen

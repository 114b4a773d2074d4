// Completeness, checked from outside the search: configurations built by
// construction (tests/support/construct.h: exact, touching A on purpose,
// classified exactly) whose CF lies in the LN closure of the seed must be
// states of the generated graph, or be in the known-misses table below with
// the reason. The closure of a seed of k PCs holds CFs of at most k PCs
// (every hypothesis keeps, changes or removes each PC: paper §V.A), so only
// constructed CFs of at most k PCs are asked for.

#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <string>

#include "csgen/testing/construct.h"
#include "csgen/graph/contact_state_graph.h"
#include "csgen/kernel/scene_io.h"
#include "csgen/topology/classify.h"
#include "csgen/topology/unrealizable.h"
#include "csgen/topology/hypotheses.h"

namespace csgen {
namespace {

Scene scene(const std::string& file) { return read_scene_file(std::string(CSGEN_SOURCE_DIR) + "/scenes/" + file); }

struct Census {
  std::map<std::string, std::string> cfs;  // realizable CF -> how the first example was built (and its vertices)
  std::map<std::string, ContactFormation> formations;
  int tried = 0, built = 0, free = 0;
};

// `count` recipes of random small integers (fixed seed: reproducible).
Census construct_many(const Scene& s, int count, std::size_t max_pcs) {
  Census c;
  std::mt19937 rng(20261215);
  std::uniform_int_distribution<int> value(0, 1000);
  for (int i = 0; i < count; ++i) {
    std::vector<int> recipe(12);
    for (int& v : recipe) v = value(rng);
    ++c.tried;
    std::string how;
    std::optional<std::vector<ExactPoint>> v = testing::construct_on(s, recipe, &how);
    if (!v) continue;
    ++c.built;
    const Classification cl = classify_exact(s, Configuration::from_vertices(s.chain, *v));
    // (The exact unrealizability tests, whose CFs the BFS does not search
    // for, never fire on the CF of a free configuration.)
    if (cl.free) {
      EXPECT_FALSE(unrealizable(RuleContext(s), cl.cf).has_value()) << to_string(cl.cf) << " built by " << how;
    }
    if (!cl.free || cl.cf.cardinality() == 0 || cl.cf.cardinality() > max_pcs) continue;
    ++c.free;
    std::string at;
    for (const auto& p : *v) at += (at.empty() ? "" : " ") + to_exact_string(p.x) + "," + to_exact_string(p.y);
    c.cfs.emplace(to_string(cl.cf), how + ": " + at);
    c.formations.emplace(to_string(cl.cf), cl.cf);
  }
  return c;
}

std::set<std::string> state_cfs(const ContactStateGraph& g) {
  std::set<std::string> out;
  for (const auto& st : g.states) out.insert(to_string(st.cf));
  return out;
}

const ContactFormation& seed_of(const ContactStateGraph& g) {
  for (const auto& st : g.states)
    if (st.seed) return st.cf;
  throw std::logic_error("no seed state");
}

// The LN closure of the seed within what is known to be realizable (the
// graph's states and the constructed CFs): the seed, and every hypothesis
// (keep / change / remove, after the rules) of a member that is realizable.
// (`parents`: for each member, the members it is hypothesised from.)
std::set<std::string> ln_closure(const ContactStateGraph& g, const Census& c, const ContactFormation& seed,
                                 std::map<std::string, std::set<std::string>>& parents) {
  std::map<std::string, ContactFormation> realizable = c.formations;
  for (const auto& st : g.states) realizable.emplace(to_string(st.cf), st.cf);
  std::set<std::string> closure{to_string(seed)};
  std::vector<ContactFormation> queue{seed};
  while (!queue.empty()) {
    const ContactFormation x = queue.back();
    queue.pop_back();
    for (const auto& y : hypothesize(g.scene, x).hypotheses) {
      const std::string key = to_string(y);
      if (!realizable.count(key)) continue;
      parents[key].insert(to_string(x));
      if (closure.insert(key).second) queue.push_back(y);
    }
  }
  return closure;
}

// Every constructed CF in the seed's LN closure is a state or a known miss;
// known misses that are states now are reported too (the table must shrink
// as the search improves).
void expect_complete(const ContactStateGraph& g, const Census& c, const ContactFormation& seed,
                     const std::map<std::string, std::string>& known_misses) {
  std::map<std::string, std::set<std::string>> parents;
  const std::set<std::string> states = state_cfs(g), closure = ln_closure(g, c, seed, parents);
  std::size_t asked = 0;
  for (const auto& [cf, example] : c.cfs) {
    if (!closure.count(cf)) continue;
    ++asked;
    if (states.count(cf)) {
      EXPECT_EQ(known_misses.count(cf), 0u) << cf << " is listed as a miss but is a state now: update the table";
      continue;
    }
    std::string from;
    for (const auto& p : parents[cf]) from += (from.empty() ? "" : "; ") + p;
    EXPECT_EQ(known_misses.count(cf), 1u) << cf << " is realizable (" << example
                                          << ") and in the seed's LN closure (hypothesised from " << from << "), but no state";
  }
  std::printf("%d recipes, %d built, %d free with at most the seed's PCs: %zu distinct CFs, %zu in the LN closure; "
              "the graph has %zu states\n",
              c.tried, c.built, c.free, c.cfs.size(), asked, states.size());
}

TEST(Completeness, ChannelEveryConstructedContactIsAState) {
  // One link of length 3 against the C-shaped block (scenes/channel.json),
  // seed {e7-e0}: a one-PC seed, so its closure is every one-PC CF whose
  // region the contact space joins to the seed's. The slot is open to the
  // left and the link's contact space around the block is one connected
  // surface, so every realizable one-PC CF is in the closure; the graph must
  // hold every one the construction finds (16 elements of A x 3 of B = 48
  // pairs at most; the constructions below find them from all sides).
  const Scene s = scene("channel.json");
  const ContactStateGraph g = generate_graph(s);
  const Census c = construct_many(s, 20000, 1);
  EXPECT_GT(c.free, 1000);
  EXPECT_GE(c.cfs.size(), 30u);  // most of the 45 states are built
  expect_complete(g, c, seed_of(g), {});
}

TEST(Completeness, NotchEveryConstructedContactOfAtMostTwoPcsIsAState) {
  // Two links (3 and 2, joint within +-150 degrees) against the notched
  // block, seed {v3-e0, v5-e1}. Its closure holds CFs of one and two PCs.
  // Known misses, with the reason (docs/completeness.md). All five hang on
  // one coincidence of this scene: link 1 is exactly as long (2) as the
  // notch's mouth v5 v3 and the top edges e2 and e5, so these CFs pin link 1
  // between two of A's vertices; their departures certify (csgen transition
  // from the constructed configuration), their arrivals do not:
  const std::map<std::string, std::string> known_misses = {
      // From the seed, the joint rises to v3 while link 1's end reaches v5
      // (numeric motion found). Link 1 arrives lying along y = 4, so p2
      // meets e5's line tangentially: the first derivative of its distance
      // to the line is 0 at s = 1 and the mean value form cannot certify
      // "p2 off e5" on the last piece ("undecided: touching e5-v2").
      {"{v3-v1, v5-v2}", "tangential arrival: first-order mean value form undecided"},
      // From {v3-e1, v5-e0}: p2 reaches v3 and p1 reaches v5 together
      // (|v3 v5| = l1): v5-v1 would be implied by v3-v2 through a circle
      // meeting a line, which the end closure does not derive.
      {"{v3-v2, v5-v1}", "dependent change not derived (circle and line)"},
      // From {v2-e0, v3-e1}: link 1 comes to lie along e2 as its end
      // reaches v3 (|e2| = l1): tangential, as the first.
      {"{e2-e1, v2-v1}", "tangential arrival: first-order mean value form undecided"},
      // From {v5-e1, v6-e0}, its only parent: the direct motion drives link 1
      // into A through e3 and no variant found another.
      {"{e5-e0, v5-v1}", "no motion found from its only hypothesising state"},
      // From {v3-e1, v5-e0} and ten others: p2 grazes e2's line on the way
      // ("undecided: touching e2-v2 at s = 0.1875").
      {"{e5-e0, v3-v2}", "grazing path: predicate undecided at depth 2^-16"},
  };
  const Scene s = scene("notch_two_links.json");
  GenerateOptions o;
  o.threads = 2;
  const ContactStateGraph g = generate_graph(s, o);
  const Census c = construct_many(s, 20000, 2);
  EXPECT_GT(c.free, 1000);
  std::size_t two = 0;
  for (const auto& [cf, _] : c.cfs) two += cf.find(',') != std::string::npos;
  EXPECT_GE(two, 20u);  // the construction reaches two-PC states too
  expect_complete(g, c, seed_of(g), known_misses);
}

}  // namespace
}  // namespace csgen

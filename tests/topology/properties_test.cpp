// Property tests over configurations built by construction (construct.h):
// chain vertices exactly on A's vertices and edges, straight joints, corners.

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <map>
#include <random>

#include "csgen/testing/construct.h"
#include "csgen/testing/generators.h"
#include "csgen/topology/classify.h"
#include "csgen/topology/joint_state.h"
#include "csgen/topology/pruning_rules.h"
#include "csgen/topology/unrealizable.h"

namespace csgen {
namespace {

using testing::Constructed;

rc::Gen<std::vector<int>> recipes() { return rc::gen::container<std::vector<int>>(rc::gen::inRange(0, 1000)); }

Classification classify_case(const Constructed& c) {
  return classify_exact(c.scene, Configuration::from_vertices(c.scene.chain, c.vertices));
}

std::string show(const Constructed& c) { return c.recipe + " | vertices " + format_vertex_list(c.vertices); }

RC_GTEST_PROP(PruningRules, NeverRejectTheCFOfAFreeConfiguration, ()) {
  const Constructed c = testing::build_from_recipe(*recipes());
  const Classification cl = classify_case(c);
  RC_CLASSIFY(cl.free, "free");
  if (!cl.free) return;  // the rules speak only of realizable (free) CFs
  RC_TAG("card " + std::to_string(cl.cf.cardinality()));
  const int rule = first_firing_rule(RuleContext(c.scene), cl.cf);
  if (rule != 0) RC_FAIL("rule " + std::to_string(rule) + " rejects " + to_string(cl.cf) + " of " + show(c));
  // Stronger: no rule fires on the set of all touching pairs either, for the
  // rules whose argument needs only touching (1: a vertex touches one element).
  RC_ASSERT_FALSE(rule1_vertex_contacts_two_elements(RuleContext(c.scene), ContactFormation(cl.touching)));
}

// The exact unrealizability tests (unrealizable.h) never fire on the CF of a
// free configuration; tagged by the features their arguments turn on, so the
// run shows how often CFs close to them (a line contact with a vertex contact
// on its link or the next, line contacts of consecutive links on edges that
// meet) were built. These generators reach them rarely (a few %); the
// completeness census (tests/graph/completeness_test.cpp: 20 000 exact
// constructions on the channel and the notch) and the paper's certified
// states (Graph.PapersExampleEndToEnd) check the same on many more.
RC_GTEST_PROP(Unrealizable, NeverFiresOnTheCFOfAFreeConfiguration, ()) {
  const Constructed c = testing::build_from_recipe(*recipes());
  const Classification cl = classify_case(c);
  if (!cl.free) return;
  bool line_then_vertex = false, two_lines = false;
  for (const auto& x : cl.cf) {
    if (x.type() != PrincipalContact::Type::EE) continue;
    for (const auto& y : cl.cf) {
      if (y.type() == PrincipalContact::Type::VE && std::abs(y.b.index - x.b.index) <= 1) line_then_vertex = true;
      const Polygon& poly = c.scene.polygon;
      const std::size_t e = std::size_t(x.a.index), f = std::size_t(y.a.index);
      if (y.type() == PrincipalContact::Type::EE && y.b.index == x.b.index + 1 && (poly.next(e) == f || poly.next(f) == e))
        two_lines = true;
    }
  }
  RC_CLASSIFY(line_then_vertex, "e-e with v-e on its link or the next");
  RC_CLASSIFY(two_lines, "e-e of consecutive links on edges that meet");
  if (std::optional<std::string> why = unrealizable(RuleContext(c.scene), cl.cf))
    RC_FAIL(to_string(cl.cf) + " of " + show(c) + " called unrealizable: " + *why);
}

TEST(PropertyGenerator, ProducesTheHardCasesNotOnlyGenericOnes) {
  // The generator must reach multi-PC free configurations, line contacts,
  // straight joints along an edge, concave joints, and non-convex polygons
  // (DESIGN §4); counted over a fixed sample of recipes.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> d(0, 999);
  std::map<std::string, int> seen;
  const int samples = 4000;
  for (int i = 0; i < samples; ++i) {
    std::vector<int> recipe(24);
    for (auto& v : recipe) v = d(rng);
    const Constructed c = testing::build_from_recipe(recipe);
    const Classification cl = classify_case(c);
    if (!cl.free) continue;
    ++seen["free"];
    if (cl.cf.cardinality() >= 2) ++seen["card>=2"];
    if (cl.cf.cardinality() >= 3) ++seen["card>=3"];
    bool ee = false, vv = false;
    for (const auto& pc : cl.cf) {
      ee = ee || pc.type() == PrincipalContact::Type::EE;
      vv = vv || pc.type() == PrincipalContact::Type::VV;
    }
    if (ee) ++seen["e-e"];
    if (ee && vv) ++seen["e-e with v-v"];
    for (auto l : cl.b_labels) {
      if (l == VertexLabel::Concave) {
        ++seen["concave joint"];
        break;
      }
    }
    if (!c.scene.polygon.is_convex() && cl.cf.cardinality() >= 2) ++seen["non-convex, card>=2"];
    ExactSigns signs(c.scene.polygon, c.scene.chain, c.vertices);
    for (const auto& j : joint_states(signs)) {
      if (j == JointState::Straight && ee) {
        ++seen["straight joint with e-e"];
        break;
      }
    }
  }
  for (const auto& [k, v] : seen) std::cout << "  " << k << ": " << v << " of " << samples << "\n";
  EXPECT_GE(seen["free"], samples / 10);
  EXPECT_GE(seen["card>=2"], 100);
  EXPECT_GE(seen["card>=3"], 10);
  EXPECT_GE(seen["e-e with v-v"], 10);
  EXPECT_GE(seen["concave joint"], 10);
  EXPECT_GE(seen["non-convex, card>=2"], 20);
  EXPECT_GE(seen["straight joint with e-e"], 10);
}

// Everything classification reports, for comparing two classifications.
struct Summary {
  std::vector<std::string> touching, cf, labels, violations;
  bool free;
  bool operator==(const Summary&) const = default;
};
Summary summarize(const Classification& c) {
  Summary s;
  for (std::size_t t = 0; t < c.touching.size(); ++t) s.touching.push_back(to_string(c.touching[t]) + (c.covered[t] ? "*" : ""));
  for (const auto& pc : c.cf) s.cf.push_back(to_string(pc));
  for (auto l : c.b_labels) s.labels.push_back(std::string(to_string(l)));
  for (const auto& v : c.violations) s.violations.push_back(std::to_string(int(v.kind)) + ":" + std::to_string(v.link));
  s.free = c.free;
  return s;
}

RC_GTEST_PROP(Classification, IsInvariantUnderExactRigidMotions, ()) {
  const Constructed c = testing::build_from_recipe(*recipes());
  // A rational rotation (half-angle tangent p/q) and a rational translation.
  const int p = *rc::gen::inRange(-20, 21), q = *rc::gen::inRange(1, 12);
  const testing::RigidMotion g{ratio(p, q), {ratio(*rc::gen::inRange(-50, 50), 7), ratio(*rc::gen::inRange(-50, 50), 3)}};
  const Scene moved = testing::make_scene(testing::apply(g, c.scene.polygon.vertices()), c.scene.chain.lengths());
  const std::vector<ExactPoint> moved_chain = testing::apply(g, c.vertices);
  const Classification before = classify_case(c);
  const Classification after = classify_exact(moved, Configuration::from_vertices(moved.chain, moved_chain));
  RC_ASSERT(summarize(before) == summarize(after));
}

RC_GTEST_PROP(Classification, ReversingAsOrientationRenamesButKeepsTheCF, ()) {
  const Constructed c = testing::build_from_recipe(*recipes());
  std::vector<ExactPoint> reversed(c.scene.polygon.vertices().rbegin(), c.scene.polygon.vertices().rend());
  const Scene r = testing::make_scene(reversed, c.scene.chain.lengths());
  const int m = static_cast<int>(reversed.size());
  // Vertex i becomes m-1-i; edge i (from vi to v(i+1)) becomes edge m-2-i (mod m).
  auto rename = [&](const PrincipalContact& pc) {
    Element a = pc.a.is_vertex() ? Element::vertex(m - 1 - pc.a.index) : Element::edge(((m - 2 - pc.a.index) % m + m) % m);
    return PrincipalContact{a, pc.b};
  };
  const Classification before = classify_case(c);
  const Classification after = classify_exact(r, Configuration::from_vertices(r.chain, c.vertices));
  std::vector<PrincipalContact> renamed;
  for (const auto& pc : before.cf) renamed.push_back(rename(pc));
  RC_ASSERT(to_string(ContactFormation(renamed)) == to_string(after.cf));
  RC_ASSERT(before.free == after.free);
  RC_ASSERT(before.b_labels == after.b_labels);
}

RC_GTEST_PROP(Classification, MirroringSwapsJointSidesOnly, ()) {
  const Constructed c = testing::build_from_recipe(*recipes());
  auto mirror = [](std::vector<ExactPoint> pts) {
    for (auto& p : pts) p.x = -p.x;
    return pts;
  };
  const Scene ms = testing::make_scene(mirror(c.scene.polygon.vertices()), c.scene.chain.lengths());
  const std::vector<ExactPoint> mchain = mirror(c.vertices);
  const Classification before = classify_case(c);
  const Classification after = classify_exact(ms, Configuration::from_vertices(ms.chain, mchain));
  RC_ASSERT(summarize(before) == summarize(after));
  ExactSigns s1(c.scene.polygon, c.scene.chain, c.vertices), s2(ms.polygon, ms.chain, mchain);
  auto j1 = joint_states(s1), j2 = joint_states(s2);
  auto flip = [](JointState s) {
    switch (s) {
      case JointState::Plus: return JointState::Minus;
      case JointState::PlusPlus: return JointState::MinusMinus;
      case JointState::Minus: return JointState::Plus;
      case JointState::MinusMinus: return JointState::PlusPlus;
      default: return s;
    }
  };
  for (std::size_t k = 0; k < j1.size(); ++k) RC_ASSERT(flip(*j1[k]) == *j2[k]);
}

RC_GTEST_PROP(Classification, LineContactsEndInTouchingEndpointPairs, ()) {
  // The overlap of a touching e-e pair is a segment with two distinct ends;
  // each end is an endpoint of the link in the open edge (e-v), a vertex of A
  // in the open link (v-e), or a common endpoint (v-v). So at least two of
  // these pairs touch.
  const Constructed c = testing::build_from_recipe(*recipes());
  const Classification cl = classify_case(c);
  const Polygon& poly = c.scene.polygon;
  for (const auto& pc : cl.touching) {
    if (pc.type() != PrincipalContact::Type::EE) continue;
    const int i = pc.a.index, k = pc.b.index, i2 = static_cast<int>(poly.next(static_cast<std::size_t>(i)));
    int ends = 0;
    for (const auto& q : cl.touching) {
      bool a_ok = q.a == Element::edge(i) || q.a == Element::vertex(i) || q.a == Element::vertex(i2);
      bool b_ok = q.b == Element::edge(k) || q.b == Element::vertex(k) || q.b == Element::vertex(k + 1);
      if (a_ok && b_ok && q != pc && !(q.a.is_edge() && q.b.is_edge())) ++ends;
    }
    RC_ASSERT(ends >= 2);
  }
}

// csgen::testing's generators deliver what they promise: a free exact
// configuration whose CF has a PC of the kind asked for, and a float one
// within the offset of it.
RC_GTEST_PROP(TestingGenerators, NearContactConfigurationsHaveTheirKindOfContact, ()) {
  const Scene scene = *rc::gen::arbitrary<Scene>();
  const auto kind = *rc::gen::element(testing::ContactKind::VertexOnEdge, testing::ContactKind::VertexOfAOnLink,
                                      testing::ContactKind::VertexAtVertex, testing::ContactKind::LinkAlongEdge);
  const testing::FloatConfiguration c = *testing::near_contact(scene, kind, 1e-7);
  const Classification cl = classify_exact(scene, Configuration::from_vertices(scene.chain, c.origin.vertices));
  RC_ASSERT(cl.free);
  bool found = false;
  for (const auto& pc : cl.cf) {
    const auto t = pc.type();
    found = found || (kind == testing::ContactKind::VertexOnEdge && t == PrincipalContact::Type::EV) ||
            (kind == testing::ContactKind::VertexOfAOnLink && t == PrincipalContact::Type::VE) ||
            (kind == testing::ContactKind::VertexAtVertex && t == PrincipalContact::Type::VV) ||
            (kind == testing::ContactKind::LinkAlongEdge && t == PrincipalContact::Type::EE);
  }
  RC_ASSERT(found);
  RC_ASSERT(c.offset <= 1e-7);
  RC_ASSERT(c.vertices.size() == scene.chain.vertex_count());
  // (Each coordinate is the rounded exact one plus the move, itself rounded:
  // within the offset up to a few units in the last place.)
  for (std::size_t k = 0; k < c.vertices.size(); ++k) {
    for (int i = 0; i < 2; ++i) {
      const double origin = to_double(i ? c.origin.vertices[k].y : c.origin.vertices[k].x);
      RC_ASSERT(std::fabs(c.vertices[k][std::size_t(i)] - origin) <= 1e-7 + 1e-14 * (1 + std::fabs(origin)));
    }
  }
}

}  // namespace
}  // namespace csgen

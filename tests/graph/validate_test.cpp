// csgen validate (issue 13): a foreign float graph with faults planted in it,
// each fault's verdict and reason derived by hand; csgen's own float graphs
// as foreign graphs; reading the three spellings as hostile input.
//
// The scene for the planted faults is scenes/segment_triangle.json: A is the
// triangle v0 = (0, 0), v1 = (6, 0), v2 = (2, 3), counter-clockwise, with
// edges e0 = v0v1 (the x axis), e1 = v1v2 (the line 3x + 4y = 18) and
// e2 = v2v0 (the line y = 1.5 x); the chain is one link of length 2.5. Every
// configuration below has exact coordinates (doubles that are small
// fractions) and link length exactly 2.5 unless a fault says otherwise.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <functional>
#include <sstream>

#include <unistd.h>

#include "csgen/graph/foreign_graph.h"
#include "csgen/graph/graph_io.h"
#include "csgen/graph/validate.h"
#include "csgen/kernel/input_error.h"
#include "csgen/kernel/scene_io.h"
#include "csgen/proofs/verify.h"

namespace csgen {
namespace {

Scene scene(const std::string& file) { return read_scene_file(std::string(CSGEN_SOURCE_DIR) + "/scenes/" + file); }

ForeignState state(const Scene& s, const std::string& cf, std::vector<std::array<double, 2>> v) {
  ForeignState f;
  f.cf = parse_contact_formation(cf, s, "test", "cf");
  f.float_vertices = v;
  for (const auto& p : v) f.vertices.push_back({rational_from_double(p[0]), rational_from_double(p[1])});
  return f;
}

ForeignGraph graph(std::vector<ForeignState> states, std::vector<std::pair<int, int>> edges) {
  ForeignGraph g;
  g.source = "planted.json";
  g.format = "foreign";
  g.states = std::move(states);
  for (const auto& [a, b] : edges) g.edges.push_back({a, b, ""});
  return g;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The planted graph. States:
//  0 {e0-v0}: chain v0 = (3, 0) on e0, the link straight down to (3, -2.5):
//    outside A, touching it only at v0.
//  1 {v1-v0}: chain v0 at A's corner v1 = (6, 0), the link along the
//    Pythagorean direction (0.6, -0.8): v1 = (7.5, -2), below-right of A.
//  2 {e1-v0}: chain v0 at e1's midpoint (4, 1.5), the link along e1's outward
//    normal (0.6, 0.8): v1 = (5.5, 3.5).
//  3 {v2-e0}: the link horizontal through A's top vertex v2 = (2, 3), from
//    (1, 3) to (3.5, 3): both edges at v2 go down (directions (4, -3) and
//    (-2, -3)), so the line y = 3 touches A only at v2.
//  4 wrong CF label: state 0's configuration labelled {e1-v0}: v0 = (3, 0)
//    is |3*3 + 4*0 - 18| / 5 = 1.8 from e1's line (and from the segment:
//    the foot (4.08, 1.44) lies on it), far beyond the tolerance.
//  5 penetrating: {e0-v0} with the link straight up, (3, 0) to (3, 2.5): it
//    crosses e1 (3x + 4y = 18) at (3, 2.25), a proper crossing that stays
//    one within 6.7e-6 of either end.
//  6 link length off: {e0-v0}, (3, 0) to (3, -2.6): 0.1 too long.
//  7 duplicate: {e0-v0} again, state 0 translated along e0 to (4, 0),
//    (4, -2.5): the translation is a CF-compliant path, so the two are one
//    region.
//  8 a CF a pruning rule excludes: {e0-v0, e1-v0} (rule 1: B's vertex v0 on
//    two elements of A), at state 1's corner configuration.
//  9 inside A: {e0-v0} from (3, 0) along (-0.6, 0.8) to (1.5, 2): 1.5 > 0
//    and 3*1.5 + 4*2 = 12.5 < 18 and 1.5*1.5 = 2.25 > 2, so (1.5, 2) is
//    inside A, |2.25 - 2| / sqrt(3.25) = 0.139 from e2 and farther from
//    the others; the link itself crosses no edge.
// Edges:
//  0: 0 -- 1 {e0-v0} -- {v1-v0}: the end sliding along e0 into the corner
//     (category 6, e-v -> v-v): confirmed.
//  1: 0 -- 2 {e0-v0} -- {e1-v0}: no LN neighbours (e0 and e1 are edges of
//     A, not adjacent elements); the only motion passes through the corner
//     contact v1-v0 first: refuted, naming it.
//  2: 0 -- 3 {e0-v0} -- {v2-e0}: no common element at all: refuted.
//  3: 5 -- 1: its end 5 is refuted.
//  4: 1 -- 0: edge 0 again (edges are undirected): refuted.
//  5: 2 -- 2: a state to itself: refuted.
//  6: 1 -- 2 {v1-v0} -- {e1-v0}: the end leaving the corner along e1
//     (category 5, v-v -> e-v): confirmed.
ForeignGraph planted(const Scene& s) {
  return graph({state(s, "{e0-v0}", {{{3, 0}}, {{3, -2.5}}}), state(s, "{v1-v0}", {{{6, 0}}, {{7.5, -2}}}),
                state(s, "{e1-v0}", {{{4, 1.5}}, {{5.5, 3.5}}}), state(s, "{v2-e0}", {{{1, 3}}, {{3.5, 3}}}),
                state(s, "{e1-v0}", {{{3, 0}}, {{3, -2.5}}}), state(s, "{e0-v0}", {{{3, 0}}, {{3, 2.5}}}),
                state(s, "{e0-v0}", {{{3, 0}}, {{3, -2.6}}}), state(s, "{e0-v0}", {{{4, 0}}, {{4, -2.5}}}),
                state(s, "{e0-v0, e1-v0}", {{{6, 0}}, {{7.5, -2}}}), state(s, "{e0-v0}", {{{3, 0}}, {{1.5, 2}}})},
               {{0, 1}, {0, 2}, {0, 3}, {5, 1}, {1, 0}, {2, 2}, {1, 2}});
}

class PlantedFaults : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new Scene(scene("segment_triangle.json"));
    ValidateOptions o;
    o.threads = 2;
    validation_ = new Validation(validate_foreign_graph(*scene_, planted(*scene_), o));
  }
  static void TearDownTestSuite() {
    delete validation_;
    delete scene_;
  }
  static const StateValidation& st(int i) { return validation_->states[std::size_t(i)]; }
  static const EdgeValidation& ed(int k) { return validation_->edges[std::size_t(k)]; }
  static Scene* scene_;
  static Validation* validation_;
};
Scene* PlantedFaults::scene_ = nullptr;
Validation* PlantedFaults::validation_ = nullptr;

TEST_F(PlantedFaults, TheTrueStatesAreConfirmedWithinTheTolerance) {
  // The tolerance: 1e-6 of the scene's size max(diagonal of A's box, chain
  // length) = max(sqrt(6^2 + 3^2), 2.5) = 6.708.
  EXPECT_NEAR(to_double(validation_->tolerance), 6.708e-6, 1e-9);
  for (int i : {0, 1, 2, 3}) {
    EXPECT_EQ(st(i).verdict, Verdict::Confirmed) << i << ": " << st(i).reason;
    ASSERT_TRUE(st(i).certificate.has_value());
    EXPECT_EQ(st(i).certificate->cf, st(i).cf);
    ASSERT_TRUE(st(i).distance.has_value());
    EXPECT_LE(*st(i).distance, to_double(validation_->tolerance));
    EXPECT_EQ(st(i).given_cf, st(i).cf) << i;  // each given configuration has exactly its CF
  }
}

TEST_F(PlantedFaults, AWrongCfLabelIsRefutedNamingTheRealCf) {
  EXPECT_EQ(st(4).verdict, Verdict::Refuted);
  EXPECT_EQ(st(4).refutation.kind, Refutation::Kind::ContactApart);
  EXPECT_EQ(st(4).refutation.pc, "e1-v0");
  EXPECT_TRUE(contains(st(4).reason, "A's edge e1 is 1.8 from chain vertex v0")) << st(4).reason;
  EXPECT_TRUE(contains(st(4).reason, "exact CF is {e0-v0}")) << st(4).reason;
  // Drawn beside a certified configuration of the claimed CF (csgen's search).
  EXPECT_TRUE(st(4).certificate.has_value());
}

TEST_F(PlantedFaults, APenetratingConfigurationIsRefuted) {
  EXPECT_EQ(st(5).verdict, Verdict::Refuted);
  EXPECT_EQ(st(5).refutation.kind, Refutation::Kind::Crossing);
  EXPECT_EQ(st(5).refutation.edge_of_a, 1);
  EXPECT_TRUE(contains(st(5).reason, "link 0 crosses A's edge e1")) << st(5).reason;
  EXPECT_FALSE(st(5).given_free);
  EXPECT_EQ(st(9).verdict, Verdict::Refuted);
  EXPECT_EQ(st(9).refutation.kind, Refutation::Kind::InsideA);
  EXPECT_EQ(st(9).refutation.chain_vertex, 1);
}

TEST_F(PlantedFaults, ALinkLengthOffIsRefuted) {
  EXPECT_EQ(st(6).verdict, Verdict::Refuted);
  EXPECT_EQ(st(6).refutation.kind, Refutation::Kind::LinkLength);
  EXPECT_TRUE(contains(st(6).reason, "link 0 is 2.6 long, the scene says 2.5: off by 0.1")) << st(6).reason;
}

TEST_F(PlantedFaults, ADuplicatedStateIsRefutedByTheJoinThatShowsIt) {
  EXPECT_EQ(st(7).verdict, Verdict::Refuted) << st(7).reason;
  EXPECT_EQ(st(7).refutation.kind, Refutation::Kind::Duplicate);
  EXPECT_EQ(st(7).duplicate_of, 0);
  EXPECT_TRUE(st(7).join.has_value());
  EXPECT_TRUE(contains(st(7).reason, "duplicate of state 0")) << st(7).reason;
  // States 5, 6 and 9 have state 0's CF too, but they are refuted on their own.
  EXPECT_NE(st(6).refutation.kind, Refutation::Kind::Duplicate);
}

TEST_F(PlantedFaults, APrunedCfIsRefutedNamingTheRule) {
  EXPECT_EQ(st(8).verdict, Verdict::Refuted);
  EXPECT_EQ(st(8).refutation.kind, Refutation::Kind::Rule);
  EXPECT_EQ(st(8).refutation.rule, 1);
  EXPECT_TRUE(contains(st(8).reason, "pruning rule 1")) << st(8).reason;
}

TEST_F(PlantedFaults, TrueEdgesAreConfirmedByCertifiedWitnesses) {
  for (int k : {0, 6}) {
    EXPECT_EQ(ed(k).verdict, Verdict::Confirmed) << k << ": " << ed(k).reason;
    ASSERT_TRUE(ed(k).witness.has_value());
    EXPECT_TRUE(ed(k).start == ed(k).from || ed(k).start == ed(k).to);
  }
  EXPECT_TRUE(contains(ed(0).reason, "e0-v0 -> v1-v0 (category 6)") || contains(ed(0).reason, "v1-v0 -> e0-v0 (category 5)"))
      << ed(0).reason;
}

TEST_F(PlantedFaults, AnEdgeThroughAThirdCfIsRefutedNamingIt) {
  EXPECT_EQ(ed(1).verdict, Verdict::Refuted);
  EXPECT_EQ(ed(1).refutation.kind, Refutation::Kind::NotNeighbours);
  EXPECT_TRUE(contains(ed(1).reason, "passes through another contact first, such as v1-v0")) << ed(1).reason;
}

TEST_F(PlantedFaults, AnEdgeBetweenNonNeighboursIsRefuted) {
  EXPECT_EQ(ed(2).verdict, Verdict::Refuted);
  EXPECT_EQ(ed(2).refutation.kind, Refutation::Kind::NotNeighbours);
  EXPECT_TRUE(contains(ed(2).reason, "not LN neighbours")) << ed(2).reason;
  EXPECT_FALSE(contains(ed(2).reason, "passes through")) << ed(2).reason;
}

TEST_F(PlantedFaults, EdgesToRefutedEndsDuplicatesAndLoopsAreRefuted) {
  EXPECT_EQ(ed(3).refutation.kind, Refutation::Kind::EndRefuted);
  EXPECT_EQ(ed(3).refutation.other, 5);
  EXPECT_EQ(ed(4).refutation.kind, Refutation::Kind::DuplicateEdge);
  EXPECT_EQ(ed(4).refutation.other, 0);
  EXPECT_EQ(ed(5).refutation.kind, Refutation::Kind::SelfLoop);
  EXPECT_TRUE(validation_->refuted());
  // 4 true states confirmed; 6 refuted (4 .. 9). Edges: 2 confirmed, 5 refuted.
  EXPECT_EQ(validation_->state_counts.confirmed, 4u);
  EXPECT_EQ(validation_->state_counts.refuted, 6u);
  EXPECT_EQ(validation_->edge_counts.confirmed, 2u);
  EXPECT_EQ(validation_->edge_counts.refuted, 5u);
}

TEST_F(PlantedFaults, TheSummaryAndThePageShowTheFaults) {
  const std::string table = validation_summary(*validation_);
  EXPECT_TRUE(contains(table, "  states         4           0         6           0      10")) << table;
  EXPECT_TRUE(contains(table, "refuted state 6 {e0-v0}: link 0 is 2.6 long")) << table;
  const std::string html = validation_html(*validation_);
  // Each refuted state drawn: the given configuration and, where csgen
  // certified the claimed CF, a certified one beside it.
  std::size_t pictures = 0;
  for (std::size_t p = 0; (p = html.find("class=\"state-picture\"", p)) != std::string::npos; ++p) ++pictures;
  EXPECT_GE(pictures, 6u);
  EXPECT_TRUE(contains(html, "id=\"state-5\"")) << "the penetrating state has its own panel";
}

// The report re-checked by the independent checker: what it accepts, and a
// mutant of each claim it rejects.
class ValidationReport : public PlantedFaults {
 protected:
  static std::string path(const std::string& name) {
    return ::testing::TempDir() + "/csgen_validation_" + std::to_string(getpid()) + "_" + name + ".json";
  }
  static nlohmann::json report() {
    std::ostringstream text;
    write_validation(text, *validation_);
    return parse_json_exact(text.str(), "report.json");
  }
  static proofs::VerifyReport verify(const nlohmann::json& j, const std::string& name) {
    const std::string p = path(name);
    std::ofstream(p) << j.dump();
    proofs::VerifyOptions o;
    o.threads = 2;
    proofs::VerifyReport r = proofs::verify_graph_file(p, o);
    std::remove(p.c_str());
    return r;
  }
};

TEST_F(ValidationReport, VerifyReChecksTheConfirmationsAndTheExactRefutations) {
  const proofs::VerifyReport r = verify(report(), "clean");
  ASSERT_TRUE(r.ok) << r.failures[0].item << ": " << r.failures[0].reason;
  EXPECT_EQ(r.format, "csgen-validation/1");
  EXPECT_EQ(r.validation.confirmed_states, 4u);
  EXPECT_EQ(r.validation.confirmed_edges, 2u);
  // Recomputed: the link length (6), the contact apart (4), the duplicate's
  // join (7) and all five edge refutations; not: rule 1 (8), the crossing
  // (5), inside A (9).
  EXPECT_EQ(r.validation.refutations_checked, 8u);
  EXPECT_EQ(r.validation.refutations_not_checked, 3u);
  // The certified items as a graph: one state per CF that has a
  // certificate, {e0-v0}, {v1-v0}, {e1-v0} (state 2's and the one csgen's
  // search drew beside state 4) and {v2-e0}; the rule-refuted CF has none.
  EXPECT_EQ(r.states, 4u);
}

TEST_F(ValidationReport, VerifyRejectsEachFalseClaim) {
  using Mutation = std::function<void(nlohmann::json&)>;
  const std::vector<std::tuple<std::string, Mutation, std::string>> mutants = {
      {"confirmed far away", [](nlohmann::json& j) { j["states"][0]["vertices"][1][1] = "-2.4"; },
       "confirmed, but its certificate is not within the tolerance"},
      {"summary", [](nlohmann::json& j) { j["summary"]["states"]["confirmed"] = 5; }, "5 confirmed claimed, 4 listed"},
      {"link length", [](nlohmann::json& j) { j["states"][6]["vertices"][1][1] = "-2.5"; },
       "link 0 is within twice the tolerance of its length"},
      {"contact apart", [](nlohmann::json& j) { j["states"][4]["vertices"] = nlohmann::json::array({nlohmann::json::array({"4", "1.5"}), nlohmann::json::array({"5.5", "3.5"})}); },
       "e1-v0 is within the tolerance of touching"},
      {"neighbours", [](nlohmann::json& j) { j["edges"][1]["to"] = 1; }, "its CFs are LN neighbours"},
      {"start", [](nlohmann::json& j) { j["edges"][0]["start"] = 3; }, "not at an end of the edge"},
      {"witness of another edge", [](nlohmann::json& j) { std::swap(j["edges"][0]["witness"], j["edges"][6]["witness"]); },
       ""},
      {"duplicate without join", [](nlohmann::json& j) { j["states"][7].erase("join"); }, "without the join"},
      {"end not refuted", [](nlohmann::json& j) { j["edges"][3]["refutation"]["other"] = 1; }, "is not refuted"},
      {"confirmed without certificate", [](nlohmann::json& j) { j["states"][1].erase("certificate"); }, "without a certificate"},
  };
  for (const auto& [name, mutate, why] : mutants) {
    nlohmann::json j = report();
    mutate(j);
    const proofs::VerifyReport r = verify(j, "mutant");
    EXPECT_FALSE(r.ok) << name;
    if (!r.ok && !why.empty()) {
      EXPECT_TRUE(contains(r.failures[0].reason, why)) << name << ": " << r.failures[0].reason;
    }
  }
}

TEST(Validate, ConfigurationsOnTheBoundaryOfTheirCf) {
  // 0: {v2-e0} claimed for the link lying along e1 through A's vertex v2:
  //    from (14/5, 12/5) on e1 (3x + 4y = 18) to (4/5, 39/10), passing v2 =
  //    (2, 3) at 2/5 of its length. Its exact CF is {e1-e0} (the line
  //    contact covers v2-e0), but turning the link about v2 away from A by
  //    an angle of order tol / 2.5 gives {v2-e0} within the tolerance: the
  //    claim is right, confirmed.
  // 1: {e0-v0} claimed for the chain's v0 at A's corner v0 = (0, 0), the
  //    link pointing left along e0's line: exact CF {v0-v0}. The claim holds
  //    within the tolerance (v0 moved onto e0 by tol, the link tilted down),
  //    but csgen's snapping lands elsewhere in the CF, so the verdict is
  //    confirmed elsewhere (or, were it to land near, confirmed), never
  //    refuted: no refutation of validate.h applies.
  const Scene s = scene("segment_triangle.json");
  auto exact = [&](const std::string& cf, std::vector<ExactPoint> v) {
    ForeignState f;
    f.cf = parse_contact_formation(cf, s, "test", "cf");
    for (const auto& p : v) f.float_vertices.push_back({to_double(p.x), to_double(p.y)});
    f.vertices = std::move(v);
    return f;
  };
  const Validation v = validate_foreign_graph(
      s, graph({exact("{v2-e0}", {{ratio(14, 5), ratio(12, 5)}, {ratio(4, 5), ratio(39, 10)}}),
                exact("{e0-v0}", {{Rational(0), Rational(0)}, {ratio(-5, 2), Rational(0)}})},
               {}));
  EXPECT_EQ(v.states[0].verdict, Verdict::Confirmed) << v.states[0].reason;
  EXPECT_EQ(to_string(v.states[0].given_cf), "{e1-e0}");
  const StateValidation& corner = v.states[1];
  EXPECT_EQ(to_string(corner.given_cf), "{v0-v0}");
  ASSERT_TRUE(corner.verdict == Verdict::Confirmed || corner.verdict == Verdict::ConfirmedElsewhere) << corner.reason;
  ASSERT_TRUE(corner.certificate.has_value());
  if (corner.verdict == Verdict::ConfirmedElsewhere) {
    EXPECT_GT(*corner.distance, to_double(v.tolerance));
    EXPECT_TRUE(contains(corner.reason, "the given configuration's exact CF is {v0-v0}")) << corner.reason;
  }
}

// csgen's own float-only graph, as the first foreign implementation: every
// state confirmed, nothing refuted, and (the scene's graph is complete, 18
// states and 30 edges) every edge confirmed.
TEST(Validate, CsgensOwnFloatGraphIsConfirmed) {
  const Scene s = scene("segment_triangle.json");
  GenerateOptions go;
  go.certify = false;
  const ContactStateGraph g = generate_graph(s, go);
  const ForeignGraph foreign = parse_foreign_graph(graph_file_text(g), "own.json", s);
  EXPECT_EQ(foreign.format, "csgen-graph/1");
  EXPECT_EQ(foreign.states.size(), 18u);
  EXPECT_EQ(foreign.edges.size(), 30u);  // 60 directed transitions, each pair once
  const Validation v = validate_foreign_graph(s, foreign);
  EXPECT_EQ(v.state_counts.confirmed, 18u);
  EXPECT_EQ(v.edge_counts.confirmed, 30u);
  EXPECT_FALSE(v.refuted());
  // The same graph as GraphML (csgen's export carries the vertices).
  const ForeignGraph ml = parse_foreign_graph(graph_to_graphml(g), "own.graphml", s);
  EXPECT_EQ(ml.format, "graphml");
  ASSERT_EQ(ml.states.size(), 18u);
  EXPECT_EQ(ml.edges.size(), 30u);
  for (std::size_t i = 0; i < ml.states.size(); ++i) {
    EXPECT_EQ(ml.states[i].cf, foreign.states[i].cf);
    EXPECT_EQ(ml.states[i].vertices, foreign.states[i].vertices);  // the same doubles, exactly
  }
}

TEST(Validate, CompleteListsWhatTheForeignGraphLacks) {
  // Two true states and their edge: csgen's own graph from them has all 18
  // states (the scene's graph is connected), so 16 states and 29 edges are
  // missing.
  const Scene s = scene("segment_triangle.json");
  ValidateOptions o;
  o.complete = true;
  const Validation v = validate_foreign_graph(
      s, graph({state(s, "{e0-v0}", {{{3, 0}}, {{3, -2.5}}}), state(s, "{v1-v0}", {{{6, 0}}, {{7.5, -2}}})}, {{0, 1}}), o);
  EXPECT_TRUE(v.completed);
  EXPECT_EQ(v.edge_counts.confirmed, 1u);
  EXPECT_EQ(v.missing_states.size(), 16u);
  EXPECT_EQ(v.missing_transitions.size(), 29u);
}

TEST(Validate, CoordinatesAreTheDoublesTheirTextDenotes) {
  // 0.1 is read as the double nearest 1/10 (3602879701896397 / 2^55), not
  // as 1/10; a "p/q" string exactly.
  const Scene s = scene("segment_triangle.json");
  const ForeignGraph g = parse_foreign_graph(
      R"({"states": [{"cf": ["e0-v0"], "vertices": [[0.1, 0], ["3/10", "-5/2"]]}], "edges": []})", "f.json", s);
  EXPECT_EQ(g.states[0].vertices[0].x, Rational(3602879701896397) / Rational(mpz_class(1) << 55));
  EXPECT_EQ(g.states[0].vertices[1].x, ratio(3, 10));
  EXPECT_EQ(g.states[0].vertices[1].y, ratio(-5, 2));
}

TEST(Validate, BadForeignGraphsNameTheFileAndThePlace) {
  const Scene s = scene("segment_triangle.json");
  auto error = [&](const std::string& text) {
    try {
      parse_foreign_graph(text, "f.json", s);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error(R"({"states": [{"cf": ["v7-e0"], "vertices": [[0, 0], [2.5, 0]]}], "edges": []})"),
            "f.json: states[0].cf: PC \"v7-e0\": polygon A has no vertex v7 (it has v0..v2)");
  EXPECT_EQ(error(R"({"states": [{"cf": ["v0-e0"], "vertices": [[0, 0]]}], "edges": []})"),
            "f.json: states[0].vertices: expected 2 chain vertices, got 1");
  EXPECT_EQ(error(R"({"states": [{"cf": ["v0-e0"], "vertices": [[0, 0], [2.5, "x"]]}], "edges": []})").substr(0, 38),
            "f.json: states[0].vertices[1][1]: not ");
  EXPECT_EQ(error(R"({"states": [{"cf": ["v0-e0"], "vertices": [[0, 0], ["1e999", 0]]}], "edges": []})"),
            "f.json: states[0].vertices[1][0]: \"1e999\" is not a finite binary64 number");
  EXPECT_EQ(error(R"({"states": [], "edges": [[0, 1]]})"), "f.json: edges[0][0]: state index 0 is out of range (0 states)");
  EXPECT_EQ(error(R"({"states": []})"), "f.json: missing \"edges\"");
  EXPECT_EQ(error("<graphml><graph></graph></graphml>"), "f.json: graphml: no node key with attr.name=\"cf\"");
  EXPECT_EQ(error("<graphml><key id=\"a\" attr.name=\"cf\"/><key id=\"b\" attr.name=\"vertices\"/><graph>"
                  "<node id=\"n\"><data key=\"a\">{e0-v0}</data><data key=\"b\">0,0 2.5</data></node></graph></graphml>"),
            "f.json: node n vertices vertex 1: expected \"x,y\", got \"2.5\"");
  EXPECT_NE(error(std::string(100, '<')).find("f.json"), std::string::npos);
}

}  // namespace
}  // namespace csgen

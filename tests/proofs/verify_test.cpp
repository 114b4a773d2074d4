// The independent checker: it accepts what csgen generate writes, rejects
// every mutant of it (naming the right item), and treats hostile files as
// input errors. The generation here uses graph/; the checker links kernel/ only.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <functional>
#include <string>

#include <unistd.h>

#include "csgen/graph/graph_io.h"
#include "csgen/motion/transition.h"
#include "csgen/kernel/input_error.h"
#include "csgen/kernel/rational.h"
#include "csgen/kernel/scene_io.h"
#include "csgen/proofs/verify.h"

namespace csgen {
namespace {

using json = nlohmann::json;

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "/csgen_verify_" + std::to_string(getpid()) + "_" + name + ".json";
}

void write(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// One generated graph per scene, shared by the tests of this binary.
const std::string& generated(const std::string& scene_file) {
  static std::map<std::string, std::string> files;
  auto it = files.find(scene_file);
  if (it != files.end()) return it->second;
  GenerateOptions o;
  o.threads = 2;
  const Scene s = scene_file == "paper" ? builtin_paper_scene()
                                        : read_scene_file(std::string(CSGEN_SOURCE_DIR) + "/scenes/" + scene_file);
  const std::string path = temp_path(scene_file == "paper" ? "paper" : scene_file.substr(0, scene_file.find('.')));
  write(path, graph_file_text(generate_graph(s, o)));
  return files.emplace(scene_file, path).first->second;
}

proofs::VerifyReport verify(const std::string& path, bool all = false) {
  proofs::VerifyOptions o;
  o.all = all;
  o.threads = 2;
  return proofs::verify_graph_file(path, o);
}

TEST(Verify, AcceptsTheGeneratedGraphs) {
  for (const char* scene : {"segment_triangle.json", "notch_two_links.json", "channel.json"}) {
    const proofs::VerifyReport r = verify(generated(scene), true);
    EXPECT_TRUE(r.ok) << scene << ": " << (r.failures.empty() ? "" : r.failures[0].item + ": " + r.failures[0].reason);
    EXPECT_GT(r.states, 0u);
    EXPECT_GT(r.pieces, r.transitions);  // every witness has pieces, and they were all checked
  }
}

// Files written before 2026-12-22 gave each piece's Krawczyk image and,
// next to a changing end, its q'(s) enclosure; the checker now computes
// both and reads those as claims, which must hold its own. The generator's
// own (outward-rounded double intervals of the same K and q') hold them:
// written back into a file, it still verifies, and so every claim was
// checked and held. (A claim that does not hold is refuted: the mutants.)
TEST(Verify, AcceptsTheGeneratorsImagesAsClaims) {
  GenerateOptions o;
  o.threads = 2;
  const ContactStateGraph g = generate_graph(read_scene_file(std::string(CSGEN_SOURCE_DIR) + "/scenes/segment_triangle.json"), o);
  json file = json::parse(graph_file_text(g));
  auto box = [](const DoubleBox& b) {
    json out = json::array();
    for (std::size_t i = 0; i < b.size(); ++i) out.push_back({to_exact_string(b.lo[i]), to_exact_string(b.hi[i])});
    return out;
  };
  std::size_t images = 0, velocities = 0;
  for (json& t : file["transitions"]) {
    const Transition& mine = g.transitions.at(t["id"].get<std::size_t>());
    if (!mine.witness) continue;
    for (std::size_t k = 0; k < mine.witness->segments.size(); ++k) {
      const auto& pieces = mine.witness->segments[k].pieces;
      json& written = t["certificate"]["segments"][k]["pieces"];
      ASSERT_EQ(written.size(), pieces.size());
      for (std::size_t p = 0; p < pieces.size(); ++p) {
        EXPECT_FALSE(written[p].contains("image"));
        written[p]["image"] = box(pieces[p].image);
        ++images;
        if (pieces[p].velocity) {
          written[p]["velocity"] = box(*pieces[p].velocity);
          ++velocities;
        }
      }
    }
  }
  EXPECT_GT(images, 100u);
  // (Only pieces whose whole q'(s) enclosure exists keep one; where it
  // does not, the parts next to the end have their own: 7 measured.)
  EXPECT_GT(velocities, 3u);
  const std::string path = temp_path("claims");
  write(path, file.dump());
  const proofs::VerifyReport r = verify(path, true);
  EXPECT_TRUE(r.ok) << (r.failures.empty() ? "" : r.failures[0].item + ": " + r.failures[0].reason);
  std::remove(path.c_str());
}

TEST(Verify, AcceptsJointsSlidingOffACorner) {
  // The paper's scene seeded at DESIGN §4's {e1-e0, e1-e1, v1-v2}: links 0
  // and 1 lie on e1, the joint v2 at A's corner v1. Departures from there
  // lose fewer constraints than their rows (the joint at the corner keeps
  // one coordinate on the line both links lie on); the generator keeps the
  // independent rows, and the checker must derive the end CF with its own
  // closure. For a removal the rows say it directly; for changes it needs
  // facts of the junction's box: in {e1-e0, e1-e1, v1-v2} -> {v1-e1, v2-e0}
  // (link 0 tilts about A's v2, the joint slides off the corner along link
  // 1) the rows at the junction put p0, p1 and p2 on e1's line and A's v1 on
  // link 1's line; only with p1 known apart from v1 (their boxes are
  // disjoint) are link 1's line and e1's line one line, so that e1-e1 holds.
  Scene s = builtin_paper_scene();
  SeedSpec corner;
  corner.pcs = {"e1-e0", "e1-e1", "v1-v2"};
  corner.place = "seeds[0]";
  corner.guess = std::vector<std::array<double, 2>>{{9.04, 0}, {4.24, 0}, {0, 0}, {-3.354, 4.472}};
  s.seeds = {corner};
  GenerateOptions o;
  o.threads = 2;
  o.max_states = 12;  // the seed's own transitions are what is tested
  const ContactStateGraph g = generate_graph(s, o);
  ASSERT_GT(g.transitions.size(), 0u);  // none before: every move from there was refused
  bool slide_off = false;  // keep e1-e0, keep e1-e1, remove v1-v2: into {e1-e0, e1-e1}
  bool tilt_and_slide = false;  // two changes, as above
  for (const auto& t : g.transitions) {
    if (t.from != 0) continue;
    const std::string to = to_string(g.states[std::size_t(t.to)].cf);
    slide_off = slide_off || to == "{e1-e0, e1-e1}";
    tilt_and_slide = tilt_and_slide || to == "{v1-e1, v2-e0}";
  }
  EXPECT_TRUE(slide_off);
  EXPECT_TRUE(tilt_and_slide);
  const std::string path = temp_path("corner");
  write(path, graph_file_text(g));
  const proofs::VerifyReport r = verify(path, true);
  EXPECT_TRUE(r.ok) << (r.failures.empty() ? "" : r.failures[0].item + ": " + r.failures[0].reason);
  EXPECT_EQ(r.transitions, g.transitions.size());
  std::remove(path.c_str());
}

// One certified transition as a graph file of two states (the from-state
// certified at `from_vertices`, the to-state near the motion's end), and the
// checker's verdict on it. Fails the test when no motion certifies.
struct OneTransition {
  TransitionOutcome outcome;
  proofs::VerifyReport report;
};
OneTransition verify_one(const Scene& s, const std::string& from, const std::vector<std::array<double, 2>>& from_vertices,
                         const std::string& to) {
  OneTransition out;
  // (A graph of these two states alone: not one grown from the scene's
  // seeds, whose states would be flagged `seed`.)
  Scene unseeded = s;
  unseeded.seeds.clear();
  ContactStateGraph g{unseeded, true, {}, {}, {}, {}};
  const ContactFormation cf_i = parse_contact_formation(from, s, "", ""), cf_j = parse_contact_formation(to, s, "", "");
  CertifyOptions co;
  co.guess = from_vertices;
  CertifyResult ci = certify_state(s, cf_i, co);
  EXPECT_TRUE(ci.certified) << from << ": " << ci.reason;
  if (!ci.certified) return out;
  const ConstraintSystem sys_i(s, cf_i), sys_j(s, cf_j);
  out.outcome = find_transition(s, StateAnchor{&*ci.certificate, &sys_i}, cf_j);
  EXPECT_EQ(out.outcome.status, TransitionOutcome::Status::Valid) << from << " -> " << to << ": " << out.outcome.reason;
  if (out.outcome.status != TransitionOutcome::Status::Valid) return out;
  CertifyResult cj = certify_near(s, sys_j, out.outcome.endpoint_float);
  EXPECT_TRUE(cj.certified) << to << ": " << cj.reason;
  if (!cj.certified) return out;
  for (int k = 0; k < 2; ++k) {
    ContactState st;
    st.id = k;
    st.cf = k == 0 ? cf_i : cf_j;
    st.dimension = (k == 0 ? sys_i : sys_j).dimension();
    st.certificate = k == 0 ? *ci.certificate : *cj.certificate;
    st.vertices = st.certificate->vertices_float;
    g.states.push_back(std::move(st));
  }
  Transition t;
  t.from = 0;
  t.to = 1;
  t.assignment = *out.outcome.assignment;
  t.variant = out.outcome.variant;
  t.witness = out.outcome.path;
  t.certified = true;
  t.samples = {out.outcome.endpoint_float};
  g.transitions.push_back(std::move(t));
  const std::string path = temp_path("one");
  write(path, graph_file_text(g));
  out.report = verify(path, true);
  std::remove(path.c_str());
  return out;
}

// Rows of the changing segment that drive a change ("turn of link ...",
// "progress of ..."): one per driving change.
int progress_rows(const WitnessPath& w) {
  int rows = 0;
  for (const auto& r : w.segments.back().segment.rows)
    rows += r.label.rfind("turn of", 0) == 0 || r.label.rfind("progress of", 0) == 0;
  return rows;
}

TEST(Verify, AcceptsArrivalsWhoseChangesAreDependent) {
  // DESIGN §5: several PCs change at one instant while the manifold loses
  // fewer dimensions than there are changes. The arrival is driven by an
  // independent subset of the changes; the others are implied at the end,
  // where the checker derives them with strict facts of the end's box.
  {
    // The notch (A's rim vertices v3 = (4, 4) and v5 = (2, 4), its bottom
    // v4 = (3, 3/2); e2 and e5 both lie on y = 4). Link 0 (length 3) rests
    // on v3, link 1 (length 2) on v5, the joint p1 = (3, 13/4) below the
    // mouth: p0 = p1 + 3 (v3 - p1) / |v3 - p1| = (27/5, 101/20) and
    // p2 = p1 + 2 (v5 - p1) / |v5 - p1| = (7/5, 89/20). Raise p1 straight up:
    // both links turn about their rims and reach y = 4 at the same instant,
    // link 0 along e2, link 1 along e5. Two changes, one equation: CF_i has
    // 6 - 4 = 2 dimensions, CF_j = {e2-e0, e5-e1} (p0, p1, p2 on y = 4, two
    // lengths) has 1. Once link 0 is horizontal through v3, p1 is on y = 4,
    // and link 1, through p1 and v5 (apart), is the line y = 4 as well.
    const Scene s = read_scene_file(std::string(CSGEN_SOURCE_DIR) + "/scenes/notch_two_links.json");
    const OneTransition t = verify_one(s, "{v3-e0, v5-e1}", {{5.4, 5.05}, {3, 3.25}, {1.4, 4.45}}, "{e2-e0, e5-e1}");
    ASSERT_TRUE(t.outcome.path.has_value());
    EXPECT_EQ(progress_rows(*t.outcome.path), 1);
    EXPECT_TRUE(t.report.ok) << (t.report.failures.empty() ? "" : t.report.failures[0].reason);
    EXPECT_EQ(t.report.transitions, 1u);
  }
  const Scene& paper = builtin_paper_scene();
  // The paper's scene: A = v0 (1.996667, 2.99555), v1 (0, 0), v2 (6, 0);
  // links 4.8, 4.24, 5.59. From the seed's neighbour {v0-e0, v1-e1} (link 0
  // through A's apex v0, link 1 through v1 = (0, 0), link 2 free):
  {
    // ... links 0 and 1 come to lie along e0 (the line through v0 and v1)
    // together: once link 0 lies on it, p1 is on it and link 1, through p1
    // and v1 (apart), lies on it too. CF_i: 8 - 3 - 2 = 3 dimensions;
    // {e0-e0, e0-e1}: p0, p1, p2 on one line, 8 - 6 = 2.
    const OneTransition t = verify_one(paper, "{v0-e0, v1-e1}", {{3.359, 3.782}, {-0.798, 1.382}, {1.322, -2.290}, {6.808, -1.215}},
                                       "{e0-e0, e0-e1}");
    ASSERT_TRUE(t.outcome.path.has_value());
    EXPECT_EQ(progress_rows(*t.outcome.path), 1);
    EXPECT_TRUE(t.report.ok) << (t.report.failures.empty() ? "" : t.report.failures[0].reason);
  }
  {
    // ... an e-e arriving with a v-v at its end: link 0 turns onto e0 while
    // v1 slides along link 1 to the joint p1. Driven by the turn alone: link
    // 0 on e0's line puts p1 on it; link 1's line meets e0's line at v1 and
    // at p1, and p2 is off e0's line, so the two lines are distinct and meet
    // once: p1 = v1. (Next to the end both "v1 on link 0's line" and "v1 at
    // p1" vanish; the checker tells v1 outside the open link 0 by the sign of
    // (p0 - v1).(p1 - v1), whose derivative at the end is first order.)
    const OneTransition t = verify_one(paper, "{v0-e0, v1-e1}", {{3.359, 3.782}, {-0.798, 1.382}, {1.322, -2.290}, {6.808, -1.215}},
                                       "{e0-e0, v1-v1}");
    ASSERT_TRUE(t.outcome.path.has_value());
    EXPECT_EQ(progress_rows(*t.outcome.path), 1);
    EXPECT_TRUE(t.report.ok) << (t.report.failures.empty() ? "" : t.report.failures[0].reason);
  }
}

TEST(Verify, AcceptsADepartureThatSlidesToItsPivotFirst) {
  // The paper's scene: A = v0 (1.996667, 2.99555), v1 (0, 0), v2 (6, 0).
  // {e1-e0} with link 0 on the base e1 (y = 0) at x in [-4.669, 0.131], the
  // rest of the chain hanging below: p2 = (2.087, -3.762), p3 = (6.729,
  // -0.648). To tilt link 0 about A's v2 (category 2, into {v2-e0}) v2 must
  // lie inside link 0, so the link first slides right by more than 5.87.
  // The minimum-norm approach to the pivot turns the joints on the way (links
  // 0 and 2 meet); as a translation (every link's direction held) the chain
  // slides along y = 0, the joint p1 passing exactly over A's corner v2. There
  // the pair v2-v1 is covered by e1-e0 (the CF stays), and A's vertex v2 is
  // not in the open link 1, nor can link 1 cross e2: p1 is held on y = 0,
  // p2 is strictly below it, and e2 lies in y >= 0 (they meet at most at p1).
  const Scene& paper = builtin_paper_scene();
  const OneTransition t = verify_one(paper, "{e1-e0}", {{-4.668919, 0}, {0.131081, 0}, {2.087092, -3.761864}, {6.729307, -0.647712}},
                                     "{v2-e0}");
  ASSERT_TRUE(t.outcome.path.has_value());
  EXPECT_GT(t.outcome.path->segments.size(), 1u);  // an approach within {e1-e0} first
  EXPECT_TRUE(t.report.ok) << (t.report.failures.empty() ? "" : t.report.failures[0].reason);
}

TEST(Verify, AcceptsDeparturesFromAnIsolatedExactState) {
  // The notch: {e2-e0, v5-v2} at p0 = (7, 4), p1 = (4, 4) = A's v3,
  // p2 = (2, 4) = A's v5. Link 0 lies on the top edge e2 (y = 4, x in [4, 6])
  // overhanging v2 = (6, 4); link 1 (length 2) spans the notch's mouth from
  // v3 to v5, |v3 v5| = 2. With p2 at v5 and link 0 on y = 4, p1 is on y = 4
  // at distance 2 from v5: (4, 4) or (0, 4); so the CF's free configurations
  // are isolated points (dimension 0), and at this one the joint sits exactly
  // at A's corner v3, where "A's v3 on link 1" and "p1 on e3" all vanish.
  // Departures start there at once (no approach within a point), and the
  // predicates that vanish at the exact start get their signs from the mean
  // value form with the exact start (before: "undecided: touching v3-e1"):
  const Scene s = read_scene_file(std::string(CSGEN_SOURCE_DIR) + "/scenes/notch_two_links.json");
  // ... link 0 tilts about A's v2 (e2-e0 -> v2-e0, category 2) while p2 stays
  // at v5 and p1 rises off v3: 6 - 5 = 1 dimension becomes 6 - 4 = 2;
  const OneTransition tilt = verify_one(s, "{e2-e0, v5-v2}", {{7, 4}, {4, 4}, {2, 4}}, "{v2-e0, v5-v2}");
  EXPECT_TRUE(tilt.report.ok) << (tilt.report.failures.empty() ? "" : tilt.report.failures[0].reason);
  // ... and p2 slides from v5 down the notch's side e4 (v5-v2 -> e4-v2) while
  // link 0 leaves e2 (removed): the joint leaves A's corner into the notch.
  const OneTransition slide = verify_one(s, "{e2-e0, v5-v2}", {{7, 4}, {4, 4}, {2, 4}}, "{e4-v2}");
  EXPECT_TRUE(slide.report.ok) << (slide.report.failures.empty() ? "" : slide.report.failures[0].reason);
}

TEST(Verify, AcceptsAMotionFoundOnlyFromAnotherRegion) {
  // Issue 12's example on the paper's scene: {e1-e0, v0-v3} -> {v2-e0}
  // (link 0 on the base e1, y = 0, the chain's end p3 at A's apex v0; the
  // motion: link 0 tilts about A's corner v2 = (6, 0), category 2, which
  // needs v2 inside link 0). The issue measured it failing from the BFS's
  // representative (link 0 at x in [-2.52, 2.28], v2 not on it: "loss of
  // contact v2-e0") and valid from another region of the CF. The graph now
  // finds it from its second representative, link 0 at x in [3.41, 8.21]
  // (p0 = 75/22: v2 already inside link 0), from which link 0 tilts about v2
  // at once; here from that configuration directly.
  const Scene& paper = builtin_paper_scene();
  const OneTransition t = verify_one(paper, "{e1-e0, v0-v3}",
                                     {{3.409090909090909, 0}, {8.209090909090909, 0}, {7.461144375442259, 4.173508833440151},
                                      {1.996667, 2.99555}},
                                     "{v2-e0}");
  EXPECT_TRUE(t.report.ok) << (t.report.failures.empty() ? "" : t.report.failures[0].reason);
}

TEST(Verify, AcceptsTwoLinksComingToLieAlongOneEdgeWithAVertexContact) {
  // Issue 12's example: the paper's seed {v0-e0, v1-e1, v2-e2} (A's apex v0
  // on link 0, v1 = (0, 0) on link 1, v2 = (6, 0) on link 2) to
  // {e1-e1, e1-e2, v0-v0}: links 1 and 2 come to lie along the base e1
  // (y = 0) while p0 reaches v0. Three changes gaining 1 + 1 + 1 rows, but
  // CF_j loses only 2 dimensions: once link 1 lies on e1's line, p2 is on
  // it, and link 2, through p2 and A's v2 (apart), lies on it too. CF_i:
  // 8 - 3 - 3 = 2 dimensions; CF_j: p0 at v0, p1, p2, p3 on y = 0:
  // 8 - 3 - 5 = 0 (isolated points). Found after a CF-compliant walk from
  // the seed's guess.
  const Scene& paper = builtin_paper_scene();
  const OneTransition t = verify_one(paper, "{v0-e0, v1-e1, v2-e2}", paper.seeds[0].guess.value(), "{e1-e1, e1-e2, v0-v0}");
  EXPECT_TRUE(t.report.ok) << (t.report.failures.empty() ? "" : t.report.failures[0].reason);
}

TEST(Verify, AcceptsThePapersExample) {
  const proofs::VerifyReport r = verify(generated("paper"), true);
  EXPECT_TRUE(r.ok) << (r.failures.empty() ? "" : r.failures[0].item + ": " + r.failures[0].reason);
  EXPECT_EQ(r.transitions_failed, 0u);
  std::printf("paper example: %zu states, %zu transitions, %zu pieces verified in %.1f s\n", r.states, r.transitions,
              r.pieces, r.seconds);
}

// ------------------------------------------------------------- mutations

struct Mutation {
  std::string name;
  std::function<void(json&)> apply;
  std::string item;    // the failing item must start with this
  std::string reason;  // and its reason contain this
};

json& first_box_state(json& g) {
  for (auto& s : g["states"])
    if (s["certificate"]["kind"] == "box") return s;
  throw std::runtime_error("no box state");
}
int first_box_state_id(const json& g) {
  for (const auto& s : g["states"])
    if (s["certificate"]["kind"] == "box") return s["id"].get<int>();
  return -1;
}
// The first transition with a segment of at least two pieces.
json& transition_with_pieces(json& g, std::size_t& segment) {
  for (auto& t : g["transitions"]) {
    for (std::size_t k = 0; k < t["certificate"]["segments"].size(); ++k) {
      if (t["certificate"]["segments"][k]["pieces"].size() >= 2) {
        segment = k;
        return t;
      }
    }
  }
  throw std::runtime_error("no transition with two pieces");
}
Rational num(const json& v) { return parse_exact_number(v.get<std::string>()).value.value(); }
std::string str(const Rational& q) { return to_exact_string(q); }

// The first piece next to a changing end (where the mean value form needs
// an enclosure of q'(s)).
json& piece_at_changing_end(json& g) {
  for (auto& t : g["transitions"])
    for (auto& seg : t["certificate"]["segments"]) {
      if (!seg.contains("end_cf")) continue;
      return seg["end_side"] == "s=1" ? seg["pieces"].back() : seg["pieces"].front();
    }
  throw std::runtime_error("no segment with a changing end");
}

std::vector<Mutation> mutations(const json& original) {
  std::vector<Mutation> m;
  const int box_id = first_box_state_id(original);
  const std::string box_item = "state " + std::to_string(box_id);
  m.push_back({"shift a state box so it misses the zero",
               [](json& g) {
                 json& b = first_box_state(g)["certificate"]["box"];
                 for (auto& iv : b) {
                   const Rational w = num(iv[1]) - num(iv[0]);
                   iv[0] = str(num(iv[0]) + 3 * w);
                   iv[1] = str(num(iv[1]) + 3 * w);
                 }
               },
               box_item, "Krawczyk"});
  m.push_back({"shrink a box below the solution",
               [](json& g) {
                 json& c = first_box_state(g)["certificate"];
                 // A thousandth of the box at its lower corner: the zero (near the centre) is outside.
                 for (std::size_t i = 0; i < c["box"].size(); ++i) {
                   const Rational lo = num(c["box"][i][0]), w = (num(c["box"][i][1]) - lo) / 1000;
                   c["box"][i] = {str(lo), str(lo + w)};
                   c["centre"][i] = str(lo + w / 2);
                 }
               },
               box_item, ""});
  m.push_back({"change a PC in a state's CF",
               [](json& g) {
                 json& s = g["states"][0];
                 std::string pc = s["cf"][0];
                 pc[1] = pc[1] == '0' ? '1' : '0';  // another element of A, of the same kind
                 s["cf"][0] = pc;
               },
               "state 0", ""});
  m.push_back({"drop a slice",
               [](json& g) {
                 json& c = first_box_state(g)["certificate"];
                 c["slices"].erase(c["slices"].size() - 1);
               },
               box_item, ""});
  m.push_back({"alter a slice",
               [](json& g) {
                 json& terms = first_box_state(g)["certificate"]["slices"][0]["terms"];
                 for (auto& t : terms)
                   if (t.size() == 1) t[0] = str(num(t[0]) + Rational(1, 1000));
               },
               box_item, "Krawczyk"});
  m.push_back({"change a link length in the embedded scene",
               [](json& g) { g["scene"]["chain"]["links"][0] = str(num(g["scene"]["chain"]["links"][0]) + Rational(1, 100)); },
               "state ", ""});
  m.push_back({"move a polygon vertex in the embedded scene",
               [](json& g) {
                 auto& v = g["scene"]["polygon"]["vertices"][2];
                 v[0] = str(num(v[0]) + Rational(1, 100));
               },
               "state ", ""});
  m.push_back({"remove a path piece",
               [](json& g) {
                 std::size_t k = 0;
                 json& t = transition_with_pieces(g, k);
                 t["certificate"]["segments"][k]["pieces"].erase(1);
               },
               "transition ", "cover [0, 1] in order"});
  m.push_back({"break chaining between two pieces",
               [](json& g) {
                 std::size_t k = 0;
                 json& p = transition_with_pieces(g, k)["certificate"]["segments"][k]["pieces"][1];
                 for (std::size_t i = 0; i < p["centre"].size(); ++i) p["centre"][i] = str(num(p["centre"][i]) + 10 * num(p["radius"][i]));
               },
               "transition ", ""});
  // A piece's Krawczyk image and q'(s) enclosure are not written since
  // 2026-12-22 (the checker computes its own); a file that gives them
  // claims them, and a claim that does not hold the checker's is refuted.
  // (K lies strictly inside (-r, r) and is not a point: [0, 0] misses it.)
  m.push_back({"claim a Krawczyk image that does not hold K",
               [](json& g) {
                 std::size_t k = 0;
                 json& p = transition_with_pieces(g, k)["certificate"]["segments"][k]["pieces"][1];
                 p["image"] = json::array();
                 for (std::size_t i = 0; i < p["centre"].size(); ++i) p["image"].push_back({"0", "0"});
               },
               "transition ", "stored enclosure does not hold K"});
  // A file may leave an endpoint's box out (then it is the last segment's
  // end box); one it gives must hold the path's end. Moved by 10 of its
  // widths (2 r) from that end box, it holds none of it.
  m.push_back({"give an endpoint box away from the path's end",
               [](json& g) {
                 for (auto& t : g["transitions"]) {
                   json& w = t["certificate"];
                   if (!w.contains("segments") || w["endpoint"].contains("box")) continue;
                   // (The last end box, given as its centre +- end_radius.)
                   const json& last = w["segments"].back();
                   if (!last.contains("end_radius")) continue;
                   const Rational r = num(last["end_radius"]);
                   json box = json::array();
                   for (const auto& c : last["end_centre"]) box.push_back({str(num(c) + 19 * r), str(num(c) + 21 * r)});
                   w["endpoint"]["box"] = box;
                   return;
                 }
               },
               "transition ", "does not hold the path's end"});
  // A length row is given by its link; put another equation (x0 = 0) in
  // its place and the path's system no longer fixes the link's length.
  m.push_back({"replace a length row by another equation",
               [](json& g) {
                 std::size_t k = 0;
                 json& rows = transition_with_pieces(g, k)["certificate"]["segments"][k]["rows"];
                 for (auto& r : rows)
                   if (r.contains("link")) {
                     r.erase("link");
                     r["p0"] = json::array({json::array({"1", "x0"})});  // x0 = 0 in its place
                     return;
                   }
               },
               "transition ", ""});
  m.push_back({"swap an edge's from and to",
               [](json& g) {
                 json& t = g["transitions"][0];
                 const json from = t["from"];
                 t["from"] = t["to"];
                 t["to"] = from;
               },
               "transition 0", ""});
  m.push_back({"change an edge's kind from arrival to departure",
               [](json& g) {
                 for (auto& t : g["transitions"])
                   if (t["kind"] == "arrival") {
                     t["kind"] = "departure";
                     return;
                   }
               },
               "transition ", "kind"});
  // (q'(s) is not zero next to a changing end: the mean value form needs a
  // sign of d/ds there, so [0, 0] in every coordinate cannot hold it.)
  m.push_back({"claim a derivative enclosure that does not hold q'(s)",
               [](json& g) {
                 json& p = piece_at_changing_end(g);
                 p["velocity"] = json::array();
                 for (std::size_t i = 0; i < p["centre"].size(); ++i) p["velocity"].push_back({"0", "0"});
               },
               "transition ", "derivative enclosure does not hold"});
  m.push_back({"claim an edge between non-neighbours",
               [](json& g) {
                 // An edge from a state to one whose CF shares no element with it.
                 json& t = g["transitions"][0];
                 const auto& from_cf = g["states"][t["from"].get<int>()]["cf"];
                 for (const auto& s : g["states"]) {
                   if (s["cf"] == from_cf) continue;
                   const std::string a = from_cf[0], b = s["cf"][0];
                   if (a.substr(0, a.find('-')) != b.substr(0, b.find('-')) && a.substr(a.find('-')) != b.substr(b.find('-'))) {
                     t["to"] = s["id"];
                     return;
                   }
                 }
               },
               "transition 0", "not an LN neighbour"});
  // Regions (DESIGN §6): joins and the regions they make.
  auto state_where = [](json& g, auto pred) -> json& {
    for (auto& st : g["states"])
      if (pred(st)) return st;
    throw std::runtime_error("no such state");
  };
  auto joined = [](const json& st) { return st.contains("joins") && !st["joins"].empty(); };
  auto two_regions = [](const json& st) { return st.contains("regions") && st["regions"].size() >= 2; };
  auto item_of = [&](auto pred) {
    for (const auto& st : original["states"])
      if (pred(st)) return "state " + std::to_string(st["id"].get<int>());
    return std::string("no such state");
  };
  m.push_back({"run a join from its end representative instead",
               [=](json& g) {
                 json& j = state_where(g, joined)["joins"][0];
                 std::swap(j["from"], j["to"]);
               },
               item_of(joined), "join 0"});
  m.push_back({"move the end of a join's last slice",
               [=](json& g) {
                 json& seg = state_where(g, joined)["joins"][0]["certificate"]["segments"].back();
                 for (auto& row : seg["rows"]) {
                   if (!row.contains("p1")) continue;  // (the CF's equations: constant in s, p0 only)
                   for (auto& term : row["p1"])
                     if (term.size() == 1) term[0] = str(num(term[0]) + Rational(1, 1000));  // the constant
                   return;
                 }
               },
               item_of(joined), "join 0"});
  m.push_back({"list two regions of a state as one",
               [=](json& g) {
                 json& st = state_where(g, two_regions);
                 json merged = json::array();
                 for (const auto& r : st["regions"])
                   for (const auto& k : r) merged.push_back(k);
                 std::vector<int> sorted = merged.get<std::vector<int>>();
                 std::sort(sorted.begin(), sorted.end());
                 st["regions"] = json::array({sorted});
               },
               item_of(two_regions), "not those its certified joins make"});
  m.push_back({"drop a join and keep its region",
               [=](json& g) { state_where(g, joined)["joins"] = json::array(); },
               item_of(joined), "not those its certified joins make"});
  m.push_back({"claim a transition leaves another region",
               [=](json& g) {
                 for (auto& t : g["transitions"]) {
                   if (!t.contains("from_region")) continue;
                   const json& st = g["states"][t["from"].get<int>()];
                   if (!two_regions(st)) continue;
                   t["from_region"] = t["from_region"].get<int>() == 0 ? 1 : 0;
                   return;
                 }
                 throw std::runtime_error("no transition from a state of two regions");
               },
               "transition ", "is not the region of representative"});
  m.push_back({"duplicate a state",
               [](json& g) {
                 json copy = g["states"][0];
                 copy["id"] = g["states"].size();
                 g["states"].push_back(copy);
               },
               "state ", "duplicates state 0"});
  // A row that continues the previous segment's given a p0 of its own:
  // G(., 0) then no longer vanishes where the previous segment ends.
  m.push_back({"give a continuing row a start of its own",
               [](json& g) {
                 for (auto& t : g["transitions"]) {
                   for (auto& seg : t["certificate"]["segments"]) {
                     if (!seg.contains("rows_continue")) continue;
                     for (auto& row : seg["rows"]) {
                       if (row.contains("link") || row.contains("p0")) continue;
                       row["p0"] = json::array({json::array({"7"}), json::array({"1", "x0"})});
                       return;
                     }
                   }
                 }
               },
               "transition ", "does not vanish where the previous segment ends"});
  m.push_back({"claim an uncertified edge is certified, with no witness",
               [](json& g) { g["transitions"][0].erase("certificate"); },
               "transition 0", ""});
  return m;
}

// Each mutant verified: rejected (not unreadable), naming the item it
// expects with the reason it expects. Returns how many were rejected.
int expect_every_mutant_rejected(const json& original, const std::vector<Mutation>& mutations) {
  int killed = 0;
  for (const Mutation& mu : mutations) {
    json g = original;
    mu.apply(g);
    const std::string path = temp_path("mutant");
    write(path, g.dump());
    proofs::VerifyReport r;
    try {
      r = verify(path);
    } catch (const InputError& e) {
      ADD_FAILURE() << mu.name << ": unreadable instead of rejected: " << e.what();
      continue;
    }
    std::remove(path.c_str());
    if (r.ok) {
      ADD_FAILURE() << mu.name << ": accepted";
      continue;
    }
    ++killed;
    const proofs::VerifyFailure& f = r.failures.at(0);
    EXPECT_EQ(f.item.rfind(mu.item, 0), 0u) << mu.name << ": named " << f.item << ": " << f.reason;
    EXPECT_NE(f.reason.find(mu.reason), std::string::npos) << mu.name << ": " << f.item << ": " << f.reason;
  }
  return killed;
}

TEST(Verify, RejectsEveryMutantAndNamesTheItem) {
  std::ifstream in(generated("segment_triangle.json"));
  const json original = json::parse(in);
  const std::vector<Mutation> m = mutations(original);
  const int killed = expect_every_mutant_rejected(original, m);
  std::printf("mutation kill rate: %d / %zu\n", killed, m.size());
  EXPECT_EQ(killed, int(m.size()));
}

// ---------------------------------------------------------- hostile files

void expect_input_error(const std::string& text, const std::string& fragment) {
  const std::string path = temp_path("hostile");
  write(path, text);
  try {
    verify(path);
    ADD_FAILURE() << "accepted: " << text.substr(0, 200);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << "the message names the file: " << e.what();
  }
  std::remove(path.c_str());
}

// ------------------------------------------ what pictures and users read

// Two links against a triangle: joints that turn both ways, a chain vertex
// concave at a corner of A, representatives joined into regions; under a
// second to generate and check.
const char* kTwoLinksTriangle = R"({"name": "two links against a triangle",
  "polygon": {"vertices": [["0","0"],["4","0"],["1","3"]]},
  "chain": {"links": ["2", "1.5"]}, "seeds": [{"cf": ["v1-e0"]}]})";

json two_links_triangle_graph() {
  GenerateOptions o;
  o.threads = 2;
  return json::parse(graph_file_text(generate_graph(parse_scene_text(kTwoLinksTriangle, "two_links_triangle"), o)));
}

// The index of the first state whose `key` list has `value` at a chain
// vertex or joint (its position in *at).
int state_with(const json& g, const char* key, const std::string& value, std::size_t* at) {
  for (const auto& s : g["states"]) {
    const json& list = s[key];
    for (std::size_t k = 0; k < list.size(); ++k)
      if (list[k] == value) {
        *at = k;
        return s["id"].get<int>();
      }
  }
  throw std::runtime_error(std::string("no state with ") + key + " " + value);
}

TEST(Verify, WhatPicturesDrawMustAgreeWithTheCertificates) {
  // Issue 15, item 1: verify accepted a file whose float views, labels,
  // certificate copies of CF and dimension, categories, motion, samples,
  // seed flags or statistics were changed, and `render` / `report` drew
  // those. Each such edit is a refutation now, naming the item.
  const json original = two_links_triangle_graph();
  {
    const std::string path = temp_path("views");
    write(path, original.dump());
    const proofs::VerifyReport r = verify(path);
    EXPECT_TRUE(r.ok) << (r.failures.empty() ? "" : r.failures[0].item + ": " + r.failures[0].reason);
    std::remove(path.c_str());
  }
  std::size_t joint = 0, concave = 0;
  const int turning = state_with(original, "joint_states", "-", &joint);
  const int bent = state_with(original, "b_vertex_labels", "concave", &concave);
  int with_reps = -1, with_joins = -1;
  for (const auto& s : original["states"]) {
    if (with_reps < 0 && s.contains("representatives") && !s["representatives"].empty()) with_reps = s["id"].get<int>();
    if (with_joins < 0 && s.contains("joins") && !s["joins"].empty() && !s["joins"][0]["samples"].empty()) with_joins = s["id"].get<int>();
  }
  ASSERT_GE(with_reps, 0);
  ASSERT_GE(with_joins, 0);
  auto state = [](int id) { return "state " + std::to_string(id) + " "; };
  auto add = [](json& x, double d) { x = std::to_string(std::stod(x.is_string() ? x.get<std::string>() : x.dump()) + d); };
  std::vector<Mutation> m;
  m.push_back({"shift a state's float view by (+10, -7)",
               [](json& g) {
                 for (auto& v : g["states"][2]["vertices"]) v = {v[0].get<double>() + 10, v[1].get<double>() - 7};
               },
               state(2), "its float view (\"vertices\") has x0 = "});
  m.push_back({"shift a representative's float view",
               [&](json& g) { add(g["states"][std::size_t(with_reps)]["representatives"][0]["vertices"][1][1], 1e-6); },
               state(with_reps), "representative 1: its float view (\"vertices\") has y1 = "});
  m.push_back({"turn a joint the other way", [&](json& g) { g["states"][std::size_t(turning)]["joint_states"][joint] = "+"; },
               state(turning), "joint_states of joint v" + std::to_string(joint + 1) + " is \"+\", the certified configuration's is \"-\""});
  m.push_back({"call a concave chain vertex convex",
               [&](json& g) { g["states"][std::size_t(bent)]["b_vertex_labels"][concave] = "convex"; }, state(bent),
               "b_vertex_labels of chain vertex v" + std::to_string(concave) + " is \"convex\", the certified configuration's is \"concave\""});
  m.push_back({"label a chain vertex in contact that touches nothing",
               [&](json& g) { g["states"][0]["b_vertex_labels"][0] = "convex"; }, state(0), "is \"convex\", the certified configuration's is \"no contact\""});
  m.push_back({"give the certificate another CF", [](json& g) { g["states"][1]["certificate"]["cf"] = g["states"][2]["cf"]; }, state(1),
               "its certificate names the CF"});
  m.push_back({"give the certificate another dimension",
               [](json& g) { g["states"][1]["certificate"]["dimension"] = g["states"][1]["dimension"].get<int>() + 1; }, state(1),
               "its certificate gives dimension"});
  m.push_back({"flag a state a seed", [](json& g) { g["states"][1]["seed"] = true; }, state(1), "is flagged a seed"});
  m.push_back({"unflag the seed", [](json& g) { g["states"][0]["seed"] = false; }, state(0), "is a seed's CF, but not flagged a seed"});
  m.push_back({"shift a join's drawn sample",
               [&](json& g) { add(g["states"][std::size_t(with_joins)]["joins"][0]["samples"][0][0], 0.5); }, state(with_joins),
               "join 0 (" + std::to_string(original["states"][std::size_t(with_joins)]["joins"][0]["from"].get<int>()) + " -> "});
  m.push_back({"change a transition's categories", [](json& g) { g["transitions"][0]["categories"] = {8}; }, "transition 0 ",
               "its categories are not those of its changes"});
  m.push_back({"change a transition's motion", [](json& g) { g["transitions"][0]["motion"] = "keep v0-e0"; }, "transition 0 ",
               "its motion reads \"keep v0-e0\""});
  m.push_back({"shift a drawn sample off the path", [&](json& g) { add(g["transitions"][0]["samples"][3][2], 0.25); }, "transition 0 ",
               "sample 3 (drawn) lies in no certified piece of the path after the one sample 2 lies in"});
  m.push_back({"draw the path backwards",
               [](json& g) {
                 json& s = g["transitions"][0]["samples"];
                 std::reverse(s.begin(), s.end());
               },
               // (Which sample is the first out of order depends on how many reversed
               // samples share a piece: the monotone walk names it.)
               "transition 0 ", "(drawn) lies in no certified piece of the path after the one sample"});
  m.push_back({"count a state more", [](json& g) { g["stats"]["states"] = g["states"].size() + 1; }, "stats", "stats.states is"});
  m.push_back({"count a transition less", [](json& g) { g["stats"]["transitions"] = g["transitions"].size() - 1; }, "stats",
               "stats.transitions is"});
  m.push_back({"move a state to another cardinality",
               [](json& g) {
                 json& by = g["stats"]["states_by_cardinality"];
                 by["1"] = by["1"].get<long>() - 1;
                 by["2"] = by.value("2", 0L) + 1;
               },
               "stats", "stats.states_by_cardinality does not count the file's states"});
  EXPECT_EQ(expect_every_mutant_rejected(original, m), int(m.size()));

  // "Undecided" is an honest label: a box that cannot tell may say so.
  json honest = original;
  honest["states"][std::size_t(turning)]["joint_states"][joint] = "?";
  honest["states"][std::size_t(bent)]["b_vertex_labels"][concave] = "undecided";
  const std::string path = temp_path("honest");
  write(path, honest.dump());
  const proofs::VerifyReport r = verify(path);
  EXPECT_TRUE(r.ok) << (r.failures.empty() ? "" : r.failures[0].item + ": " + r.failures[0].reason);
  std::remove(path.c_str());
}

TEST(Verify, TheConcaveLabelIsTheCornerInsideTheChainsWedge) {
  // The checker recomputes the labels from the certificate; here a third,
  // plain computation from the float view confirms the one the file gives
  // where its margin is large. Chain vertex j at A's convex corner o is
  // concave when both of A's edges at o lie in the chain's wedge at j:
  // with b = p(j-1) - o and f = p(j+1) - o, the wedge's sign w = cross(b, f)
  // and an edge direction x inside it when cross(b, x) and cross(x, f)
  // both have the sign w. E.g. {v0-v1} of this scene: A's corner (0, 0)
  // with edges towards (4, 0) and (1, 3), the chain's links leaving towards
  // about (-1.97, 0.35) and (1.50, -0.07): w = (-1.97)(-0.07) - (0.35)(1.50)
  // < 0, and both (4, 0) and (1, 3) are clockwise of b and anticlockwise
  // of f: concave, the chain bends round the corner.
  const json g = two_links_triangle_graph();
  const std::vector<std::array<double, 2>> A = {{0, 0}, {4, 0}, {1, 3}};
  auto cross = [](std::array<double, 2> u, std::array<double, 2> v) { return u[0] * v[1] - u[1] * v[0]; };
  int checked = 0;
  for (const auto& s : g["states"]) {
    for (std::size_t j = 1; j + 1 < s["vertices"].size(); ++j) {
      const std::string label = s["b_vertex_labels"][j];
      for (const auto& pc : s["cf"]) {
        int a = -1, b_vertex = -1;  // "v<a>-v<j>": A's vertex a at chain vertex j
        if (std::sscanf(pc.get<std::string>().c_str(), "v%d-v%d", &a, &b_vertex) != 2 || b_vertex != int(j)) continue;
        const std::size_t v = std::size_t(a);
        const std::array<double, 2> o = A[v], next = A[(v + 1) % 3], prev = A[(v + 2) % 3];
        auto at = [&](std::size_t k) { return std::array<double, 2>{s["vertices"][k][0].get<double>() - o[0], s["vertices"][k][1].get<double>() - o[1]}; };
        const std::array<double, 2> b = at(j - 1), f = at(j + 1);
        const double w = cross(b, f);
        auto inside = [&](std::array<double, 2> x) { return cross(b, x) * w > 1e-9 && cross(x, f) * w > 1e-9; };
        auto outside = [&](std::array<double, 2> x) { return cross(b, x) * w < -1e-9 || cross(x, f) * w < -1e-9; };
        const std::array<double, 2> e1 = {next[0] - o[0], next[1] - o[1]}, e2 = {prev[0] - o[0], prev[1] - o[1]};
        if (std::abs(w) < 1e-9) continue;
        if (inside(e1) && inside(e2)) {
          EXPECT_EQ(label, "concave") << s["id"];
          ++checked;
        } else if (outside(e1) || outside(e2)) {
          EXPECT_EQ(label, "convex") << s["id"];
          ++checked;
        }
      }
    }
  }
  EXPECT_GE(checked, 2);  // the corner contacts {v0-v1}, {v1-v1}, ... of this scene
}

// ------------------------------------------------------- large polygons

// The segment-against-triangle graph moved onto a polygon of `m` vertices:
// A' keeps the triangle's v0 = (0, 0), v1 = (6, 0) and edge e0 between
// them, and replaces its third vertex (2, 3) by m - 2 vertices on a zigzag
// inside the triangle from x = 5 back to x = 1, at heights x (6 - x) / 20
// and x (6 - x) / 10 alternately (under both of the triangle's upper edges,
// y = 3x/2 and y = 3(6 - x)/4, for 0 < x < 6; x decreasing, so the polygon
// is simple and counter-clockwise like the triangle; on two parabolas, so
// no three vertices are collinear but the ends of e0's neighbours; v0 and
// v1 stay convex). The states whose CF uses only v0, v1 and e0 keep their
// names, and their configurations stay free with the same contacts: they
// touch the closed triangle only at v0, v1 and e0, and A' lies in it,
// meeting its boundary only there. So their certificates, and the
// transitions among them, hold for A' unchanged.
json on_large_polygon(const json& graph, int m) {
  json g = graph;
  json vertices = json::array({json::array({"0", "0"}), json::array({"6", "0"})});
  for (int i = 1; i <= m - 2; ++i) {
    const Rational x = Rational(5) - Rational(4 * (i - 1), m - 3);
    const Rational y = x * (Rational(6) - x) / Rational(i % 2 ? 20 : 10);
    vertices.push_back(json::array({to_exact_string(x), to_exact_string(y)}));
  }
  g["scene"]["polygon"]["vertices"] = vertices;
  g["scene"]["seeds"] = json::array();
  auto kept = [](const json& cf) {
    for (const auto& pc : cf) {
      const std::string a = pc.get<std::string>().substr(0, pc.get<std::string>().find('-'));
      if (a != "v0" && a != "v1" && a != "e0") return false;
    }
    return true;
  };
  std::map<int, int> renumber;
  json states = json::array();
  for (auto& st : g["states"]) {
    if (!kept(st["cf"])) continue;
    renumber[st["id"].get<int>()] = int(states.size());
    st["id"] = states.size();
    st["seed"] = false;
    states.push_back(st);
  }
  json transitions = json::array();
  for (auto& t : g["transitions"]) {
    if (!renumber.count(t["from"].get<int>()) || !renumber.count(t["to"].get<int>()) || t.contains("reverse_of")) continue;
    t["id"] = transitions.size();
    t["from"] = renumber[t["from"].get<int>()];
    t["to"] = renumber[t["to"].get<int>()];
    transitions.push_back(t);
  }
  g["states"] = states;
  g["transitions"] = transitions;
  g["stats"] = {{"states", states.size()}, {"transitions", transitions.size()}};
  return g;
}

TEST(Verify, ChecksAGraphOnAPolygonOf1500Vertices) {
  // Issue 15, item 4: the checker's incidence tables were cubic in A's
  // vertices (an int-sized table overflowed at 1289 vertices: "cannot create
  // std::vector larger than max_size()", exit 1) and its closure rules
  // cubic in time. Now the closure walks an index of the incidences, and
  // the time grows about linearly (docs/reliability.md: 1000 vertices
  // 2.7 s, 3000 vertices 9.4 s, in 25-42 MB).
  // The new polygon lies inside the triangle (its cap below the triangle's
  // edges: at x = 5 the cap is at 0.25 and the edge at 0.75), so every kept
  // motion stays free; but a long piece turning the link near v1 has a hull
  // that reaches the cap's vertices v3.. (0.2 from the triangle's edge e1):
  // the checker must classify the halves of such a piece (classify_tube).
  std::ifstream in(generated("segment_triangle.json"));
  const json moved = on_large_polygon(json::parse(in), 1500);
  // The kept states: {v0-e0}, {v1-e0}, {e0-e0}, {v0-v0}, {v0-v1}, {v1-v0},
  // {v1-v1}, {e0-v0}, {e0-v1}: every PC of v0, v1 or e0 with the link's
  // ends or the link itself, 9 of the triangle graph's 18.
  ASSERT_EQ(moved["states"].size(), 9u);
  ASSERT_GE(moved["transitions"].size(), 20u);
  const std::string path = temp_path("large");
  write(path, moved.dump());
  const proofs::VerifyReport r = verify(path);
  std::remove(path.c_str());
  EXPECT_TRUE(r.ok) << (r.failures.empty() ? "" : r.failures[0].item + ": " + r.failures[0].reason);
  EXPECT_EQ(r.states, 9u);
  EXPECT_EQ(r.transitions, moved["transitions"].size());
}

TEST(Verify, HostileFilesAreInputErrors) {
  std::ifstream in(generated("segment_triangle.json"));
  const json original = json::parse(in);
  const std::string text = original.dump();
  expect_input_error(text.substr(0, text.size() / 2), "");  // truncated
  expect_input_error("[1, 2, 3]", "");
  {
    json g = original;
    g["format"] = "csgen-graph/9";
    expect_input_error(g.dump(), "not a csgen-graph/1 file");
  }
  {
    json g = original;
    g["transitions"][0]["from"] = 100000;
    expect_input_error(g.dump(), "transitions[0].from");
  }
  {
    json g = original;
    g["states"][0]["cf"][0] = "v9-e0";
    expect_input_error(g.dump(), "states[0].cf[0]");
  }
  {
    json g = original;
    g["transitions"][0]["certificate"]["segments"][0]["pieces"][0]["centre"][0] = std::string(5000, '7');
    expect_input_error(g.dump(), "pieces[0].centre[0]");
  }
  {
    json g = original;
    g["transitions"][0]["certificate"]["segments"][0]["pieces"][0]["precision_bits"] = 1 << 30;
    expect_input_error(g.dump(), "precision_bits");
  }
  {
    // (Row 0 is the one link's length row, given by its link alone.)
    json g = original;
    json& rows = g["transitions"][0]["certificate"]["segments"][0]["rows"];
    ASSERT_TRUE(rows[0].contains("link") && !rows[0].contains("p0"));
    rows[1]["p0"][0] = json::array({"1", "x9"});
    expect_input_error(g.dump(), "not a coordinate of the chain");
  }
  {
    // A tightened end's box is its box or its centre +- radius, not both.
    json g = original;
    json& seg = g["transitions"][0]["certificate"]["segments"][0];
    ASSERT_TRUE(seg.contains("end_radius"));
    seg["end_box"] = json::array();
    expect_input_error(g.dump(), "segments[0]: gives both end_box and end_radius");
    seg.erase("end_box");
    seg["end_radius"] = "0";
    expect_input_error(g.dump(), "segments[0].end_radius: not positive");
    seg["end_radius"] = "1e-9";
    seg["end_tightened"] = false;
    expect_input_error(g.dump(), "segments[0].end_radius: only a tightened end has a radius");
  }
  {
    // The segment-triangle chain has one link: link 1 does not exist.
    json g = original;
    g["transitions"][0]["certificate"]["segments"][0]["rows"][0]["link"] = 1;
    expect_input_error(g.dump(), "rows[0].link: value 1 out of range [0, 0]");
    // 2^64 - 1 is named as written, not as the -1 a long would make of it.
    g["transitions"][0]["certificate"]["segments"][0]["rows"][0]["link"] = 18446744073709551615ull;
    expect_input_error(g.dump(), "rows[0].link: value 18446744073709551615 out of range [0, 0]");
  }
  {
    json g = original;
    json& row = g["transitions"][0]["certificate"]["segments"][0]["rows"][0];
    row["p0"] = json::array({json::array({"1"})});
    expect_input_error(g.dump(), "rows[0]: a length row gives its link or its polynomial, not both");
  }
  {
    // Rows that continue the previous segment's: segment k > 0 says
    // "rows_continue", and its rows without p0 start at the previous
    // segment's p1 at the same place. Without the flag such a row lacks its
    // p0; the first segment has nothing to continue.
    json g = original;
    json* cont = nullptr;
    std::string where;
    for (std::size_t t = 0; t < g["transitions"].size() && !cont; ++t) {
      json& segs = g["transitions"][t]["certificate"]["segments"];
      for (std::size_t k = 1; k < segs.size() && !cont; ++k) {
        if (segs[k].contains("rows_continue")) {
          cont = &segs[k];
          where = "transitions[" + std::to_string(t) + "].certificate.segments[" + std::to_string(k) + "]";
        }
      }
    }
    ASSERT_NE(cont, nullptr) << "no segment continues the rows of the one before it";
    json keep = *cont;
    cont->erase("rows_continue");
    expect_input_error(g.dump(), where + ".rows[");
    *cont = keep;
    (*cont)["rows_continue"] = "yes";
    expect_input_error(g.dump(), where + ".rows_continue");
    *cont = keep;
    (*cont)["rows"].erase((*cont)["rows"].size() - 1);
    expect_input_error(g.dump(), where + ".rows_continue: no previous segment with as many rows to continue");
    json h = original;
    h["transitions"][0]["certificate"]["segments"][0]["rows_continue"] = true;
    expect_input_error(h.dump(), "segments[0].rows_continue: no previous segment");
  }
  {
    std::string deep(100000, '[');
    expect_input_error(deep, "");
  }
  {
    // A kind spelled wrong is unreadable input (exit 2), not a refutation.
    json g = original;
    g["transitions"][0]["kind"] = "Arrival";
    expect_input_error(g.dump(), "transitions[0].kind: expected \"arrival\" or \"departure\", got \"Arrival\"");
  }
}

TEST(Verify, DuplicatesAndEmptyGraphsAreRefuted) {
  // Issue 15: a transition given twice verified; an empty graph printed
  // "verified 0 states". Both are refutations now, naming what is wrong.
  std::ifstream in(generated("segment_triangle.json"));
  const json original = json::parse(in);
  const std::string path = temp_path("duplicates");
  {
    json g = original;
    json copy = g["transitions"][3];
    copy["id"] = g["transitions"].size();
    g["transitions"].push_back(copy);
    write(path, g.dump());
    const proofs::VerifyReport r = verify(path);
    ASSERT_FALSE(r.ok);
    EXPECT_EQ(r.failures[0].reason, "duplicates transition 3 (a transition is identified by its two states)");
  }
  {
    json g = original;
    g["states"] = json::array();
    g["transitions"] = json::array();
    write(path, g.dump());
    const proofs::VerifyReport r = verify(path);
    ASSERT_FALSE(r.ok);
    EXPECT_EQ(r.failures[0].item, "graph");
    EXPECT_EQ(r.failures[0].reason, "the file has no state: it certifies nothing");
  }
  std::remove(path.c_str());
}

// The checker reads a graph file as a stream: when the transitions come
// after the format, the scene and the states (as csgen writes them, and as
// nlohmann writes keys: sorted), each is checked as soon as it is read.
// JSON members may come in any order, though: a file whose transitions
// come first is checked whole, with the same verdicts.
TEST(Verify, TheFilesMembersMayComeInAnyOrder) {
  std::ifstream in(generated("segment_triangle.json"));
  const json original = json::parse(in);
  const std::string path = temp_path("order");
  auto transitions_first = [](const json& g) {
    std::string text = "{\"transitions\": " + g["transitions"].dump();
    for (const char* key : {"stats", "states", "scene", "format"}) text += ", \"" + std::string(key) + "\": " + g[key].dump();
    return text + "}";
  };
  write(path, original.dump());
  const proofs::VerifyReport streamed = verify(path);
  write(path, transitions_first(original));
  const proofs::VerifyReport whole = verify(path);
  ASSERT_TRUE(streamed.ok);
  ASSERT_TRUE(whole.ok) << whole.failures[0].item << ": " << whole.failures[0].reason;
  EXPECT_EQ(whole.states, streamed.states);
  EXPECT_EQ(whole.transitions, original["transitions"].size());
  EXPECT_EQ(whole.transitions, streamed.transitions);
  EXPECT_EQ(whole.pieces, streamed.pieces);
  // A duplicate: the same refutation either way.
  json g = original;
  json copy = g["transitions"][3];
  copy["id"] = g["transitions"].size();
  g["transitions"].push_back(copy);
  for (const std::string& text : {g.dump(), transitions_first(g)}) {
    write(path, text);
    const proofs::VerifyReport r = verify(path);
    ASSERT_FALSE(r.ok);
    EXPECT_EQ(r.failures[0].reason, "duplicates transition 3 (a transition is identified by its two states)");
  }
  std::remove(path.c_str());
}

TEST(Verify, TheEmbeddedSceneMustBeTheUsersScene) {
  // --scene: the segment-triangle graph checked against its own scene file
  // (equal), against the same scene with its numbers written otherwise
  // (2.5 as 5/2, 6 as 6.0: equal values), and against the paper (another
  // polygon: the first difference named).
  const std::string graph = generated("segment_triangle.json");
  proofs::VerifyOptions o;
  o.scene = std::string(CSGEN_SOURCE_DIR) + "/scenes/segment_triangle.json";
  EXPECT_TRUE(proofs::verify_graph_file(graph, o).ok);
  const std::string respelled = temp_path("respelled_scene");
  write(respelled, R"({"name": "another name", "polygon": {"vertices": [["0", "0"], ["6.0", "0"], [2, "3"]]},
                       "chain": {"links": ["5/2"]}, "seeds": [{"cf": ["v2-e0"]}]})");
  o.scene = respelled;
  EXPECT_TRUE(proofs::verify_graph_file(graph, o).ok);
  o.scene = "paper";
  const proofs::VerifyReport r = proofs::verify_graph_file(graph, o);
  ASSERT_FALSE(r.ok);
  EXPECT_EQ(r.failures[0].item, "scene");
  EXPECT_EQ(r.failures[0].reason,
            "the file's scene is not paper: polygon vertex 0: (0, 0) in the file, (1.996667, 2.99555) in the scene");
  std::remove(respelled.c_str());
}

TEST(Verify, RejectsReversalsThatAreNotTheOppositeMotion) {
  // The notch graph records two arrivals as the opposite departure run
  // backwards (`reverse_of`; issue 12). Such a transition has no witness of
  // its own, so everything rests on the one it names: that one must go the
  // other way (to -> from), be of the other kind, and verify. Edited by text
  // (one transition per line) to keep the 70 MB file out of a JSON tree.
  std::ifstream in(generated("notch_two_links.json"));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t at = text.find("\"reverse_of\":");
  ASSERT_NE(at, std::string::npos);
  const std::size_t line = text.rfind('\n', at) + 1, digits = at + std::string("\"reverse_of\":").size();
  const std::size_t digits_end = text.find_first_not_of("0123456789", digits);
  const std::size_t id_at = text.find("\"id\":", line) + 5;
  const std::string id = text.substr(id_at, text.find_first_not_of("0123456789", id_at) - id_at);
  auto expect_rejected = [&](const std::string& mutant, const std::string& reason) {
    const std::string path = temp_path("reversal");
    write(path, mutant);
    const proofs::VerifyReport r = verify(path);
    std::remove(path.c_str());
    ASSERT_FALSE(r.ok) << reason;
    EXPECT_EQ(r.failures[0].item.rfind("transition " + id + " ", 0), 0u) << r.failures[0].item;
    EXPECT_NE(r.failures[0].reason.find(reason), std::string::npos) << r.failures[0].reason;
  };
  // Naming transition 0 (the seed's first motion, not this one's opposite).
  expect_rejected(text.substr(0, digits) + "0" + text.substr(digits_end), "is not the opposite motion");
  // Naming one beyond the last (known only once the whole file is read:
  // the checker reads the transitions as a stream).
  expect_rejected(text.substr(0, digits) + "999999" + text.substr(digits_end), "reverse_of names no transition");
  // Claiming it leaves a region: it starts where its reverse ended, at no
  // representative.
  const std::size_t brace = text.find('{', line) + 1;
  expect_rejected(text.substr(0, brace) + "\"from_region\":0," + text.substr(brace), "leaves no known region");
  // Drawing it elsewhere: its samples are its reverse's, backwards (issue 15).
  const std::size_t samples = text.find("\"samples\":[[", line) + std::string("\"samples\":[[").size();
  ASSERT_LT(samples, text.find('\n', line));
  const std::size_t number_end = text.find_first_of(",]", samples);
  expect_rejected(text.substr(0, samples) + "99" + text.substr(number_end), "its samples (drawn) are not those of its reverse");
}

TEST(Verify, CommandLineExitCodes) {
  auto code = [](const std::string& args) {
    const int status = std::system((std::string(CSGEN_BINARY) + " verify " + args + " > /dev/null 2>&1").c_str());
    return WEXITSTATUS(status);
  };
  EXPECT_EQ(code(generated("segment_triangle.json")), 0);
  std::ifstream in(generated("segment_triangle.json"));
  json g = json::parse(in);
  g["transitions"][0]["kind"] = g["transitions"][0]["kind"] == "arrival" ? "departure" : "arrival";
  const std::string path = temp_path("cli_mutant");
  write(path, g.dump());
  EXPECT_EQ(code(path), 1);
  EXPECT_EQ(code(path + ".missing"), 2);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace csgen

// LN contact state graphs: the segment-against-triangle graph against its
// hand derivation, the notch scene's consistency, certified vs float-only,
// and the paper's example end to end.

#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <stdexcept>
#include <thread>
#include <vector>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "csgen/kernel/rational.h"
#include "csgen/graph/contact_state_graph.h"
#include "csgen/graph/graph_io.h"
#include "csgen/motion/certificate_json.h"
#include "csgen/kernel/scene_io.h"
#include "csgen/topology/hypotheses.h"
#include "csgen/topology/neighbours.h"
#include "csgen/topology/unrealizable.h"
#include "../../graph/src/parallel_for.h"

namespace csgen {
namespace {

Scene scene(const std::string& file) { return read_scene_file(std::string(CSGEN_SOURCE_DIR) + "/scenes/" + file); }

using Edge = std::pair<std::string, std::string>;  // CFs as text, from -> to

std::set<std::string> state_cfs(const ContactStateGraph& g) {
  std::set<std::string> out;
  for (const auto& s : g.states) out.insert(to_string(s.cf));
  return out;
}
std::set<Edge> edges(const ContactStateGraph& g) {
  std::set<Edge> out;
  for (const auto& t : g.transitions) out.insert({to_string(g.states[t.from].cf), to_string(g.states[t.to].cf)});
  return out;
}

// Re-checks a certified graph with the generator's own checks: each state's
// CF re-derived from its certificate (exactly, or over its Krawczyk box with
// the CF's forced zeros), each witness path re-verified from its data.
void expect_certified_graph_rechecks(const ContactStateGraph& g) {
  std::map<int, ConstraintSystem> systems;
  auto expect_certifies = [&](const ContactState& s, const StateCertificate& c) {
    ConstraintSystem sys(g.scene, s.cf);
    if (c.kind == StateCertificate::Kind::Exact) {
      const Classification cl = classify_exact(g.scene, Configuration::from_vertices(g.scene.chain, c.exact_vertices));
      EXPECT_TRUE(cl.decided && cl.free) << to_string(s.cf);
      EXPECT_EQ(cl.cf, s.cf) << "state " << s.id;
    } else {
      const SquareSystem square = make_square(sys, c.slices);
      EXPECT_TRUE(krawczyk_test_double(square, c.box, c.centre, c.preconditioner).passed ||
                  krawczyk_test_mpfi(square, c.box, c.centre, c.preconditioner, c.precision_bits).passed)
          << to_string(s.cf);
      const BoxClassification bc = classify_box_double(g.scene, sys.incidences(), c.box, false);
      EXPECT_TRUE(bc.classification.decided && bc.classification.free) << to_string(s.cf);
      EXPECT_EQ(bc.classification.cf, s.cf) << "state " << s.id;
    }
    EXPECT_EQ(s.dimension, sys.dimension());
    systems.emplace(s.id, std::move(sys));
  };
  for (const auto& s : g.states) {
    ASSERT_TRUE(s.certificate.has_value()) << to_string(s.cf);
    expect_certifies(s, *s.certificate);
    for (const auto& r : s.representatives) {
      ASSERT_TRUE(r.certificate.has_value()) << to_string(s.cf);
      expect_certifies(s, *r.certificate);
    }
    // Each join a witness within the CF from one representative (its end's
    // identity with the other is the checker's, proofs/).
    auto rep = [&](int k) -> const StateCertificate& {
      return k == 0 ? *s.certificate : *s.representatives[std::size_t(k - 1)].certificate;
    };
    for (const auto& j : s.joins) {
      ASSERT_TRUE(j.witness.has_value()) << to_string(s.cf);
      ASSERT_LT(std::size_t(std::max(j.from, j.to)), s.representative_count());
      const WitnessCheck w = recheck_witness(g.scene, StateAnchor{&rep(j.from), &systems.at(s.id)}, s.cf, *j.witness);
      EXPECT_TRUE(w.ok) << to_string(s.cf) << " join " << j.from << " -> " << j.to << ": " << w.failure;
    }
  }
  for (const auto& t : g.transitions) {
    if (t.reverse_of >= 0) {
      // Certified as the opposite motion run backwards: that one goes the
      // other way and has its own witness (re-checked in its turn).
      ASSERT_LT(std::size_t(t.reverse_of), g.transitions.size());
      const Transition& r = g.transitions[std::size_t(t.reverse_of)];
      EXPECT_TRUE(r.from == t.to && r.to == t.from && r.reverse_of < 0 && r.witness.has_value()) << t.id;
      continue;
    }
    ASSERT_TRUE(t.certified && t.witness.has_value()) << t.id;
    const ContactState& from = g.states[t.from];
    ASSERT_GE(t.from_representative, 0);
    ASSERT_LE(std::size_t(t.from_representative), from.representatives.size());
    const StateCertificate& start =
        t.from_representative == 0 ? *from.certificate : *from.representatives[std::size_t(t.from_representative - 1)].certificate;
    const WitnessCheck w = recheck_witness(g.scene, StateAnchor{&start, &systems.at(from.id)}, g.states[t.to].cf, *t.witness);
    EXPECT_TRUE(w.ok) << to_string(from.cf) << " -> " << to_string(g.states[t.to].cf) << ": " << w.failure;
  }
}

// segment_triangle: A = v0 (0,0), v1 (6,0), v2 (2,3), counterclockwise, all
// vertices convex, edges e0 = v0v1 (6), e1 = v1v2 (5), e2 = v2v0 (sqrt 13);
// B is one link e0 = p0p1 of 2.5, shorter than every edge. (PC names are
// A's element first: "v2-e0" is A's vertex v2 against the link.)
//
// States. Two PCs never coexist: two A vertices are at least sqrt 13 > 2.5
// apart, so the link cannot touch two of them; it cannot touch one edge's
// line at two points without lying on it (then that is one e-e PC); p0 on one
// edge and p1 on another (or the link on one vertex and an end on a non-
// incident edge) would put the link inside the convex A or need it longer
// than the distance involved. So the realizable CFs are the 18 single PCs:
//   vi-e0 (3: the link through a vertex)     dimension 3 - 1 = 2
//   ei-vj (6: a link end on an edge)          dimension 3 - 1 = 2
//   vi-vj (6: a link end at a vertex)         dimension 3 - 2 = 1 (turning about it)
//   ei-e0 (3: the link along an edge)         dimension 3 - 2 = 1 (sliding)
// (3 = the link's x, y and angle.)
//
// Transitions (paper §IV, one PC changing to a neighbouring PC; nothing else
// is hypothesised from a single PC: keep and remove cannot apply to all PCs):
//   vi-e0 <-> vi-v0, vi-v1      the link slides until an end is at vi
//   vi-e0 <-> e(i-1)-e0, ei-e0  the link turns about vi onto an edge at vi
//   ei-vj <-> ei-e0             the link lies down along the edge
//   ei-vj <-> vi-vj, v(i+1)-vj  the end slides to the edge's ends
// 6 + 6 + 6 + 12 = 30 pairs; every motion exists in both directions (a
// convex corner lets the link slide past and turn either way, and the link
// is short enough to lie within every edge), so 60 directed transitions.
TEST(ParallelFor, AWorkersExceptionIsTheCallersAfterAllJoin) {
  // Issue 15: an exception on a worker thread (an exhausted resource, an
  // internal error) ended the process through std::terminate (exit 134)
  // instead of reaching main's one-line exit 3; so did one on the calling
  // thread, whose unwinding destroyed the still-joinable workers. Item 7 of
  // 100 throws, on whichever thread takes it: the call rethrows it after
  // joining, and the process goes on.
  std::atomic<int> ran{0};
  EXPECT_THROW(parallel_for(100, 2,
                            [&](std::size_t i) {
                              if (i == 7) throw std::length_error("item 7");
                              ++ran;
                            }),
               std::length_error);
  EXPECT_GE(ran.load(), 7);  // items 0-6 were taken before item 7
  // And with no exception every item runs once.
  std::vector<std::atomic<int>> seen(50);
  parallel_for(50, 2, [&](std::size_t i) { ++seen[i]; });
  for (const auto& s : seen) EXPECT_EQ(s.load(), 1);
}

TEST(ParallelFor, NestedAndConcurrentLoopsRunEveryItemOnce) {
  // The helpers are a pool's threads: a loop inside a loop's item, or one
  // started from another thread while the pool is busy, must not wait for
  // the pool (it would wait for itself) but run on threads of its own.
  // 8 outer items x 16 inner: each of the 128 (outer, inner) pairs once.
  std::vector<std::atomic<int>> pair(8 * 16);
  parallel_for(8, 2, [&](std::size_t o) { parallel_for(16, 2, [&](std::size_t i) { ++pair[o * 16 + i]; }); });
  for (const auto& p : pair) EXPECT_EQ(p.load(), 1);
  // Two callers at once, each with 200 items: 400 runs, none lost.
  std::vector<std::atomic<int>> a(200), b(200);
  std::thread other([&] { parallel_for(200, 2, [&](std::size_t i) { ++b[i]; }); });
  parallel_for(200, 2, [&](std::size_t i) { ++a[i]; });
  other.join();
  for (std::size_t i = 0; i < 200; ++i) {
    EXPECT_EQ(a[i].load(), 1);
    EXPECT_EQ(b[i].load(), 1);
  }
  // begin_worker / end_worker once per participating thread: with 3
  // threads and 100 items, 3 begins and 3 ends (this thread and two
  // helpers; a loop reuses the pool's threads, so thread ids may repeat
  // across loops but not within one).
  for (int round = 0; round < 3; ++round) {
    std::atomic<int> begins{0}, ends{0};
    parallel_for(100, 3, [](std::size_t) {}, [&] { ++begins; }, [&] { ++ends; });
    EXPECT_EQ(begins.load(), 3);
    EXPECT_EQ(ends.load(), 3);
  }
}

TEST(Graph, SegmentAgainstTriangleIsTheHandDerivedGraph) {
  const Scene s = scene("segment_triangle.json");
  std::set<std::string> expected_states;
  std::map<std::string, int> expected_dimension;
  std::set<Edge> expected_edges;
  auto pc = [](char a, int i, char b, int j) {
    return "{" + std::string(1, a) + std::to_string(i) + "-" + std::string(1, b) + std::to_string(j) + "}";
  };
  auto both = [&](const std::string& x, const std::string& y) {
    expected_edges.insert({x, y});
    expected_edges.insert({y, x});
  };
  for (int i = 0; i < 3; ++i) {
    const int prev = (i + 2) % 3, next = (i + 1) % 3;
    expected_dimension[pc('v', i, 'e', 0)] = 2;
    expected_dimension[pc('e', i, 'e', 0)] = 1;
    for (int j = 0; j < 2; ++j) {
      expected_dimension[pc('e', i, 'v', j)] = 2;
      expected_dimension[pc('v', i, 'v', j)] = 1;
      both(pc('v', i, 'e', 0), pc('v', i, 'v', j));
      both(pc('e', i, 'v', j), pc('e', i, 'e', 0));
      both(pc('e', i, 'v', j), pc('v', i, 'v', j));
      both(pc('e', i, 'v', j), pc('v', next, 'v', j));
    }
    both(pc('v', i, 'e', 0), pc('e', prev, 'e', 0));
    both(pc('v', i, 'e', 0), pc('e', i, 'e', 0));
  }
  for (const auto& [cf, d] : expected_dimension) expected_states.insert(cf);
  ASSERT_EQ(expected_states.size(), 18u);
  ASSERT_EQ(expected_edges.size(), 60u);

  GenerateOptions o;
  o.threads = 2;
  const ContactStateGraph g = generate_graph(s, o);
  EXPECT_EQ(state_cfs(g), expected_states);
  for (const auto& st : g.states) EXPECT_EQ(st.dimension, expected_dimension[to_string(st.cf)]) << to_string(st.cf);
  EXPECT_EQ(edges(g), expected_edges);
  EXPECT_EQ(g.stats.uncertified, 0u);
  EXPECT_EQ(g.stats.geometrically_valid, 60u);
  expect_certified_graph_rechecks(g);
  // Regions. vi-vj: the link turning about a corner of A, free except in A's
  // wedge there: one arc of directions, one region; several representatives
  // must be joined (the long way round where the wedge lies between them).
  // vi-e0 and ei-e0: the link's direction along its line through the vertex
  // or along the edge is one of two opposite arcs (turning it round sweeps it
  // through A): at most two regions.
  for (const auto& st : g.states) {
    const std::string cf = to_string(st.cf);
    const std::size_t regions = st.regions().size();
    if (cf[1] == 'v' && cf.find("-v") != std::string::npos) {
      EXPECT_EQ(regions, 1u) << cf;
    }
    if (cf.find("-e0") != std::string::npos) {
      EXPECT_LE(regions, 2u) << cf;
    }
  }
}

TEST(Graph, SegmentAgainstTriangleFloatOnlyFindsTheSameGraph) {
  const Scene s = scene("segment_triangle.json");
  GenerateOptions c, f;
  f.certify = false;
  const ContactStateGraph gc = generate_graph(s, c), gf = generate_graph(s, f);
  EXPECT_EQ(state_cfs(gf), state_cfs(gc));
  EXPECT_EQ(edges(gf), edges(gc));
  for (const auto& t : gf.transitions) EXPECT_FALSE(t.certified || t.witness.has_value());
  for (const auto& st : gf.states) EXPECT_FALSE(st.certificate.has_value());
  // And the same regions where the geometry fixes them: vi-vj (the link
  // turning about a corner of A, one arc of directions outside A's wedge)
  // is one region, although the straight route between its two
  // representatives turns the link the short way, through A's wedge: they
  // are joined the long way round, through a detour. Float-only
  // runs the certified run's route search, detours included (before, it
  // tried only the straight route and left each such state two regions).
  for (const auto& st : gf.states) {
    const std::string cf = to_string(st.cf);
    if (cf[1] == 'v' && cf.find("-v") != std::string::npos) {
      EXPECT_EQ(st.regions().size(), 1u) << cf;
    }
  }
}

TEST(Graph, AutoSeedsWithoutASeedFindTheSameGraph) {
  // The segment-triangle graph is connected (every one of its 18 single-PC
  // states reaches every other), so seeding automatically from the first
  // realizable single PC finds the same 18 states and the same 60 edges as
  // the scene's seed, although most states get other representatives. (One
  // of them, {v2-e0} with the link steep through v2, needs its turn onto e1
  // to go the long way round from the fold of the turn's progress function:
  // this test is where that was found and fixed.)
  Scene unseeded = scene("segment_triangle.json");
  unseeded.seeds.clear();
  GenerateOptions plain, automatic;
  automatic.auto_seeds = true;
  EXPECT_TRUE(generate_graph(unseeded, plain).states.empty());  // nothing to start from
  const ContactStateGraph g = generate_graph(unseeded, automatic);
  const ContactStateGraph seeded = generate_graph(scene("segment_triangle.json"), plain);
  EXPECT_EQ(state_cfs(g), state_cfs(seeded));
  for (const auto& e : edges(seeded)) EXPECT_TRUE(edges(g).count(e)) << "missing " << e.first << " -> " << e.second;
  for (const auto& e : edges(g)) EXPECT_TRUE(edges(seeded).count(e)) << "unexpected " << e.first << " -> " << e.second;
  ASSERT_EQ(g.stats.seeds.size(), 1u);
  EXPECT_TRUE(g.stats.seeds[0].automatic);
}

TEST(Graph, GenerationIsTheSameWithOneOrTwoThreads) {
  // Hypotheses are checked in parallel but merged in order: the graph (and
  // every count) must not depend on the thread count.
  const Scene s = scene("notch_two_links.json");
  GenerateOptions one, two;
  one.certify = two.certify = false;
  two.threads = 2;
  const ContactStateGraph a = generate_graph(s, one), b = generate_graph(s, two);
  ASSERT_EQ(a.states.size(), b.states.size());
  for (std::size_t i = 0; i < a.states.size(); ++i) EXPECT_EQ(a.states[i].cf, b.states[i].cf);
  ASSERT_EQ(a.transitions.size(), b.transitions.size());
  for (std::size_t i = 0; i < a.transitions.size(); ++i) {
    EXPECT_EQ(a.transitions[i].from, b.transitions[i].from);
    EXPECT_EQ(a.transitions[i].to, b.transitions[i].to);
  }
  EXPECT_EQ(a.stats.rejected, b.stats.rejected);
}

// A graph file's JSON without the run's timings (every other field kept).
nlohmann::json without_seconds(nlohmann::json j) {
  nlohmann::json& st = j.at("stats");
  st.erase("seconds");
  st.at("witness").erase("seconds_search");
  st.at("witness").erase("seconds_certify");
  for (auto& [family, tally] : st.at("search_variants").items()) tally.erase("seconds");
  return j;
}

TEST(Graph, TheCertifiedGraphFileIsTheSameForOneTwoAndThreeThreads) {
  // Issue 16: the file does not depend on the thread count apart from its
  // timings. Every hypothesis' search is deterministic and the results are
  // merged in batch order, so states, transitions, witnesses and every
  // counter (the search's tried/tracked included) are equal; only the
  // seconds differ. The channel scene: 45 certified states in about 0.3 s.
  const Scene s = scene("channel.json");
  auto file_of = [&s](int threads) {
    GenerateOptions o;
    o.threads = threads;
    return without_seconds(nlohmann::json::parse(graph_file_text(generate_graph(s, o), threads)));
  };
  const nlohmann::json one = file_of(1);
  ASSERT_GT(one.at("transitions").size(), 0u);
  EXPECT_TRUE(one.at("transitions").at(0).at("certificate").contains("segments"));  // witnesses are compared too
  EXPECT_EQ(file_of(2), one);
  EXPECT_EQ(file_of(3), one);
}

TEST(Graph, TheGraphFileIsTheSameTextWrittenOnSeveralThreads) {
  // The transitions' lines (witnesses spliced in as text) are built in
  // parallel and joined in order: byte for byte the same file.
  const ContactStateGraph g = generate_graph(scene("segment_triangle.json"), {});
  ASSERT_FALSE(g.transitions.empty());
  const std::string one = graph_file_text(g, 1);
  EXPECT_EQ(graph_file_text(g, 3), one);
  EXPECT_NE(one.find("\"certificate\":{\"segments\""), std::string::npos);  // witnesses are in it
}

TEST(Graph, CompactWitnessesWriteTheSameFile) {
  // Issue 16: with compact_witnesses (what `csgen generate` uses) each
  // witness is kept only as its graph-file text, compressed into the
  // graph's witness spool (a temporary file), once its BFS
  // round is merged, and its drawing samples in another frame. The file
  // must not change: the same JSON, timings aside, witnesses and their
  // drawing samples included (the channel scene, 140 transitions); nor
  // what witness_samples() reads for each transition.
  const Scene s = scene("channel.json");
  std::vector<std::vector<std::vector<double>>> drawn[2];
  auto text = [&s, &drawn](bool compact) {
    GenerateOptions o;
    o.compact_witnesses = compact;
    const ContactStateGraph g = generate_graph(s, o);
    std::size_t kept = 0, packed = 0, samples_packed = 0;
    for (const auto& t : g.transitions) {
      kept += t.witness.has_value();
      packed += t.witness_spooled.has_value();
      samples_packed += t.witness_samples_spooled.has_value();
      drawn[compact].push_back(witness_samples(g, t));
    }
    // Every certified transition's witness is in the one form asked for.
    EXPECT_EQ(compact ? kept : packed, 0u);
    EXPECT_GT(compact ? packed : kept, 0u);
    EXPECT_EQ(samples_packed, packed);
    return without_seconds(nlohmann::json::parse(graph_file_text(g, 2)));
  };
  const nlohmann::json full = text(false);
  EXPECT_EQ(full.at("transitions").size(), 140u);
  EXPECT_EQ(text(true), full);
  EXPECT_EQ(drawn[1], drawn[0]);
  // (A witness's 12 samples are drawn inside its tubes: none is empty.)
  for (std::size_t i = 0; i < drawn[0].size(); ++i)
    if (full["transitions"][i]["certified"].get<bool>() && !full["transitions"][i].contains("reverse_of"))
      EXPECT_FALSE(drawn[0][i].empty()) << i;
}

TEST(Graph, WitnessTextHoldsTheSegmentsAsTheirJsonForms) {
  // The witnesses are written as text by hand (most of a graph file; a JSON
  // tree of them cost more than the search). Read back, each segment's rows
  // are polynomial_to_json's form of its rows, its CFs and box their
  // strings, for every witness of a generated graph (the channel scene:
  // approach, change and departure segments, tightened ends among them).
  GenerateOptions o;
  const ContactStateGraph g = generate_graph(scene("channel.json"), o);
  std::size_t checked = 0, tightened = 0, moving_rows = 0, length_rows = 0, endpoint_boxes = 0, radius_ends = 0,
              continued_rows = 0;
  auto cf_strings = [](const ContactFormation& cf) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& pc : cf) a.push_back(to_string(pc));
    return a;
  };
  for (const auto& t : g.transitions) {
    if (!t.witness) continue;
    std::string text;
    append_witness_text(text, *t.witness);
    const nlohmann::json w = nlohmann::json::parse(text);
    ASSERT_EQ(w.at("segments").size(), t.witness->segments.size());
    for (std::size_t k = 0; k < t.witness->segments.size(); ++k) {
      const CertifiedSegment& cs = t.witness->segments[k];
      const nlohmann::json& sj = w["segments"][k];
      ASSERT_EQ(sj.at("rows").size(), cs.segment.rows.size());
      for (std::size_t r = 0; r < cs.segment.rows.size(); ++r) {
        // Link k's length row ("length ek", constant in s) is given by its
        // link alone; the checker writes the polynomial from the scene.
        const std::string& label = cs.segment.rows[r].label;
        if (label.rfind("length e", 0) == 0) {
          EXPECT_EQ(sj["rows"][r], nlohmann::json({{"link", std::stoi(label.substr(8))}}));
          ++length_rows;
          continue;
        }
        EXPECT_EQ(sj["rows"][r].at("label"), cs.segment.rows[r].label);
        // In a segment marked rows_continue, a row that starts where the
        // previous segment's row at its place ends (p0 = that p1) gives no p0.
        const bool continues = k > 0 && t.witness->segments[k - 1].segment.rows.size() == cs.segment.rows.size() &&
                               cs.segment.rows[r].p0 == t.witness->segments[k - 1].segment.rows[r].p1;
        if (continues) EXPECT_TRUE(sj.value("rows_continue", false)) << "segment " << k;
        EXPECT_EQ(sj["rows"][r].contains("p0"), !continues) << "segment " << k << " row " << r;
        if (!continues) {
          EXPECT_EQ(sj["rows"][r].at("p0"), polynomial_to_json(cs.segment.rows[r].p0));
        }
        continued_rows += continues;
        // A row constant in s gives p0 only (the checker reads p1 = p0).
        const bool moving = !(cs.segment.rows[r].p1 == cs.segment.rows[r].p0);
        EXPECT_EQ(sj["rows"][r].contains("p1"), moving);
        if (moving) {
          EXPECT_EQ(sj["rows"][r].at("p1"), polynomial_to_json(cs.segment.rows[r].p1));
        }
        moving_rows += moving;
      }
      EXPECT_EQ(sj.at("holds"), cf_strings(cs.segment.holds));
      EXPECT_EQ(sj.at("kind"), to_string(cs.segment.kind));
      EXPECT_EQ(sj.contains("end_cf"), cs.segment.end_cf.has_value());
      if (cs.segment.end_cf) {
        EXPECT_EQ(sj["end_cf"], cf_strings(*cs.segment.end_cf));
      }
      // A tightened end's box c +- r is given as end_centre and end_radius.
      if (sj.contains("end_radius")) {
        EXPECT_FALSE(sj.contains("end_box"));
        const Rational r = *parse_exact_number(sj["end_radius"].get<std::string>()).value;
        for (std::size_t i = 0; i < cs.end_box.size(); ++i) {
          const Rational c = *parse_exact_number(sj["end_centre"][i].get<std::string>()).value;
          EXPECT_EQ(c - r, cs.end_box.lo[i]);
          EXPECT_EQ(c + r, cs.end_box.hi[i]);
        }
        ++radius_ends;
      } else {
        ASSERT_EQ(sj.at("end_box").size(), cs.end_box.size());
        EXPECT_EQ(sj["end_box"][0][1], to_exact_string(cs.end_box.hi[0]));
      }
      EXPECT_EQ(sj.at("end_tightened"), cs.end_tightened);
      EXPECT_EQ(sj.at("pieces").size(), cs.pieces.size());
      tightened += cs.end_tightened;
    }
    EXPECT_EQ(w.at("endpoint").at("tightened"), t.witness->endpoint_tightened);
    // The endpoint's box is left out where it is the last segment's end box.
    const CertifiedSegment& last = t.witness->segments.back();
    const bool same_box = last.end_tightened && t.witness->endpoint.lo == last.end_box.lo && t.witness->endpoint.hi == last.end_box.hi;
    EXPECT_EQ(w["endpoint"].contains("box"), t.witness->endpoint_tightened || !same_box);
    endpoint_boxes += w["endpoint"].contains("box");
    ++checked;
  }
  EXPECT_GT(checked, 100u);
  EXPECT_GT(tightened, 0u);
  EXPECT_GT(radius_ends, 0u);
  EXPECT_EQ(length_rows, [&] {  // the channel's chain is one link: one length row a segment
    std::size_t segments = 0;
    for (const auto& t : g.transitions) segments += t.witness ? t.witness->segments.size() : 0;
    return segments;
  }());
  EXPECT_LT(endpoint_boxes, checked);  // (most endpoints are their last end box: on the channel, all)
  EXPECT_GT(moving_rows, checked);  // every segment has a moving row (its progress), most have one
  EXPECT_GT(continued_rows, 0u);   // (a change after an approach continues the CF's rows and its slices)
}

// The notch scene: non-convex A (a V-shaped notch with its reflex bottom v4)
// and a two-link chain with joint limits.
struct NotchRun {
  std::map<Edge, TransitionOutcome::Status> outcome;  // every hypothesis checked (the last word)
  ContactStateGraph graph;
};
NotchRun run_notch(bool certify) {
  std::map<Edge, TransitionOutcome::Status> outcome;
  GenerateOptions o;
  o.certify = certify;
  o.threads = 2;
  o.on_outcome = [&](const ContactState& from, const ContactFormation& to, const TransitionOutcome& t) {
    outcome[{to_string(from.cf), to_string(to)}] = t.status;
  };
  ContactStateGraph g = generate_graph(scene("notch_two_links.json"), o);
  return NotchRun{std::move(outcome), std::move(g)};
}

TEST(Graph, NotchGraphIsConsistent) {
  const NotchRun run = run_notch(true);
  const ContactStateGraph& g = run.graph;
  ASSERT_GT(g.states.size(), 1u);
  // Every certificate re-checks and every state's CF is re-derived.
  expect_certified_graph_rechecks(g);
  const std::set<Edge> e = edges(g);
  for (const auto& t : g.transitions) {
    const ContactFormation &a = g.states[t.from].cf, &b = g.states[t.to].cf;
    // Every edge joins LN neighbours (paper §IV) and is no self-loop.
    EXPECT_TRUE(is_ln_neighbour(g.scene, a, b)) << to_string(a) << " -> " << to_string(b);
    // The reverse of a motion that removes no PC is again keep/change only:
    // the rules must hypothesise it from b (a realizable LN CF pruned by a
    // rule would be a wrong rule), and if it is missing from the graph the
    // search for it was run and came out rejected or uncertified.
    bool removes = false;
    for (const auto& c : t.assignment.changes) removes = removes || c.action == PcChange::Action::Remove;
    if (removes || e.count({to_string(b), to_string(a)})) continue;
    const HypothesisReport h = hypothesize(g.scene, b);
    EXPECT_NE(std::find(h.hypotheses.begin(), h.hypotheses.end(), a), h.hypotheses.end())
        << "the rules prune " << to_string(a) << " from " << to_string(b) << ", yet the opposite motion exists";
    auto it = run.outcome.find({to_string(b), to_string(a)});
    ASSERT_NE(it, run.outcome.end()) << to_string(b) << " -> " << to_string(a) << " was never checked";
    EXPECT_NE(it->second, TransitionOutcome::Status::Valid);
  }
  // The undirected adjacency is symmetric and holds exactly the edges.
  const auto adj = g.adjacency();
  for (std::size_t i = 0; i < adj.size(); ++i)
    for (int j : adj[i]) EXPECT_TRUE(std::binary_search(adj[std::size_t(j)].begin(), adj[std::size_t(j)].end(), int(i)));
}

TEST(Graph, NotchCertifiedAgainstFloatOnlyEveryDifferenceExplained) {
  // Both modes run the same BFS; they differ where certification refuses a
  // numeric motion, and (since a state's representative configuration is the
  // certified one in one mode and the float one in the other) where the
  // search from a different representative finds a different set. Each
  // difference must be one of:
  //  (a) the edge's from-state is not reached in the other mode;
  //  (b) certified mode found the motion numerically but could not certify
  //      it (uncertified: a predicate undecided over the smallest pieces,
  //      typically a link grazing a vertex on the numeric path);
  //  (c) the other mode's search, from its own representative, found no motion
  //      (rejected) — search incompleteness, not a disagreement about a motion.
  const NotchRun c = run_notch(true), f = run_notch(false);
  const std::set<std::string> sc = state_cfs(c.graph), sf = state_cfs(f.graph);
  const std::set<Edge> ec = edges(c.graph), ef = edges(f.graph);
  int a = 0, b = 0, cc = 0;
  auto explain = [&](const Edge& edge, const NotchRun& other, const std::set<std::string>& other_states, bool other_certified) {
    if (!other_states.count(edge.first)) return ++a, true;
    auto it = other.outcome.find(edge);
    if (it == other.outcome.end()) return false;  // hypothesis never checked: unexplained
    if (other_certified && it->second == TransitionOutcome::Status::Uncertified) return ++b, true;
    return it->second == TransitionOutcome::Status::Rejected ? (++cc, true) : false;
  };
  for (const Edge& edge : ef) {
    if (ec.count(edge)) continue;
    EXPECT_TRUE(explain(edge, c, sc, true)) << "float-only edge " << edge.first << " -> " << edge.second;
  }
  for (const Edge& edge : ec) {
    if (ef.count(edge)) continue;
    EXPECT_TRUE(explain(edge, f, sf, false)) << "certified edge " << edge.first << " -> " << edge.second;
  }
  // A state of one mode missing from the other is reached only by such edges.
  for (const auto& s : sf) {
    if (sc.count(s)) continue;
    for (const Edge& edge : ef)
      if (edge.second == s) {
        EXPECT_FALSE(ec.count(edge));
      }
  }
  // What certification refused is a numeric motion, never found valid there.
  for (const auto& [edge, status] : c.outcome) {
    if (status == TransitionOutcome::Status::Uncertified) {
      EXPECT_FALSE(ec.count(edge)) << edge.first << " -> " << edge.second;
    }
  }
  std::printf("notch: certified %zu states / %zu edges, float-only %zu / %zu; differences: %d unreached, "
              "%d uncertified, %d rejected from the other representative\n",
              sc.size(), ec.size(), sf.size(), ef.size(), a, b, cc);
}

TEST(Graph, PapersExampleEndToEnd) {
  // The built-in paper example (what `csgen generate` runs without a scene):
  // from the seed {v0-e0, v1-e1, v2-e2}, BFS with certified states and
  // witness paths. Known answers: the seed is a state and reaches its
  // Fig. 8 neighbour {v0-v0, v1-e1, v2-e2}; Fig. 11's states (1) and (7),
  // two v-e PCs plus a v-v in one and an e-v in the other, both occur (the
  // paper's (1) is the seed's Fig. 8 neighbour, its (7) has the pattern
  // {vi-ej, vk-el, em-vn}); every state and witness re-checks.
  const Scene& s = builtin_paper_scene();
  GenerateOptions o;
  o.threads = 2;
  const ContactStateGraph g = generate_graph(s, o);
  const int seed = g.find(parse_contact_formation("{v0-e0, v1-e1, v2-e2}", s, "", ""));
  ASSERT_GE(seed, 0);
  EXPECT_TRUE(g.states[std::size_t(seed)].seed);
  const int fig8 = g.find(parse_contact_formation("{v0-v0, v1-e1, v2-e2}", s, "", ""));
  ASSERT_GE(fig8, 0);
  bool seed_to_fig8 = false;
  for (const auto& t : g.transitions) seed_to_fig8 = seed_to_fig8 || (t.from == seed && t.to == fig8);
  EXPECT_TRUE(seed_to_fig8);
  bool has_state_7 = false;
  for (const auto& st : g.states) {
    if (st.cf.cardinality() != 3) continue;
    int ve = 0, ev = 0;
    for (const auto& p : st.cf) {
      ve += p.type() == PrincipalContact::Type::VE;
      ev += p.type() == PrincipalContact::Type::EV;
    }
    has_state_7 = has_state_7 || (ve == 2 && ev == 1);
  }
  EXPECT_TRUE(has_state_7);
  // Counting identities (docs/statistics.md): every hypothesis ends as
  // exactly one of valid, rejected, uncertified; the valid ones are the
  // transitions (uncertified ones are left out); states by cardinality sum up.
  const GraphStats& st = g.stats;
  EXPECT_EQ(st.geometrically_valid + st.rejected + st.uncertified + st.state_certificate_failed, st.hypothesized);
  EXPECT_EQ(st.transitions, st.geometrically_valid);
  std::uint64_t by_card = 0;
  for (const auto& [k, v] : st.states_by_cardinality) by_card += v;
  EXPECT_EQ(by_card, st.states);
  // Hypotheses into CFs no free configuration has (topology/unrealizable.h) are
  // rejected without a search, and no certified state is one of them (417
  // realizable CFs, among them e-e with a vertex of A inside the next link,
  // {e2-e0, v1-e1}, where that vertex does not bound the edge).
  EXPECT_GT(st.unrealizable, 0u);
  EXPECT_LE(st.unrealizable + st.mixed, st.rejected);
  for (const auto& state : g.states) EXPECT_FALSE(unrealizable(RuleContext(s), state.cf).has_value()) << to_string(state.cf);
  expect_certified_graph_rechecks(g);
}

}  // namespace
}  // namespace csgen

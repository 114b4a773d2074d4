// Certified neighbouring transitions: known answers, every change category,
// removals, keep-motions, failures with an obstacle, and soundness.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "csgen/testing/construct.h"
#include "certify_guess.h"
#include "csgen/kernel/scene_io.h"
#include "csgen/motion/tracking.h"
#include "csgen/motion/transition.h"
#include "csgen/topology/hypotheses.h"
#include "csgen/topology/neighbours.h"
#include "../../motion/src/path_certification.h"

namespace csgen {
namespace {

Scene scene(const std::string& file) { return read_scene_file(std::string(CSGEN_SOURCE_DIR) + "/scenes/" + file); }
ContactFormation cf(const Scene& s, const std::string& text) { return parse_contact_formation(text, s, "", ""); }

// A certified state kept alive with its system, as a transition's start.
struct State {
  StateCertificate cert;
  ConstraintSystem sys;
  StateAnchor anchor() const { return {&cert, &sys}; }
};
State certified(const Scene& s, const ContactFormation& c, CertifyOptions o = {}) {
  CertifyResult r = certify_state(s, c, o);
  EXPECT_TRUE(r.certified) << to_string(c) << ": " << r.reason;
  return State{*r.certificate, ConstraintSystem(s, c)};
}
// f(from, to) for every hypothesis of the state of CF `text` (certified
// first): the CheapRejection tests compare searches over all of them.
template <class F>
void for_each_hypothesis(const Scene& s, const char* text, F&& f) {
  const ContactFormation c = cf(s, text);
  CertifyResult r = certify_state(s, c, {});
  ASSERT_TRUE(r.certified) << text << ": " << r.reason;
  const State from{*r.certificate, ConstraintSystem(s, c)};
  for (const auto& to : hypothesize(s, c).hypotheses) f(from, to);
}

using testing::guess_at;

TEST(Transitions, SegmentAgainstTriangleEveryNeighbourIsReachable) {
  // segment_triangle: A = v0 (0,0), v1 (6,0), v2 (2,3), all convex; one link
  // of 2.5, shorter than every edge (6, 5, 3.6). The 18 PCs are all
  // realizable single-PC CFs (two PCs cannot coexist: rules 1, 2, 8 and the
  // chord argument), so every hypothesis is a single neighbouring PC:
  //   vi-e0 (3)  <-> vi-v0, vi-v1 (category 7/8) and e(i-1)-e0, ei-e0 (1/2)
  //   ei-vj (6)  <-> ei-e0 (3/4) and vi-vj, v(i+1)-vj (6/5)
  // i.e. 6 + 6 + 6 + 12 = 30 neighbouring pairs, 60 directed transitions.
  // All are feasible: a link through a convex vertex can slide to either end
  // and turn onto either edge there; a link end on an edge can slide to either
  // end vertex and the link can lie down along the edge in both directions;
  // and back, after a CF-compliant approach where needed (a link lying within
  // an edge first slides to overhang the vertex it will tilt about; a v-v
  // link first turns so the slide is free).
  Scene s = scene("segment_triangle.json");
  std::set<int> categories;
  int directed = 0;
  for (int i = 0; i < 3; ++i) {
    for (const std::string& pc : {"v" + std::to_string(i) + "-e0", "v" + std::to_string(i) + "-v0",
                                  "v" + std::to_string(i) + "-v1", "e" + std::to_string(i) + "-v0",
                                  "e" + std::to_string(i) + "-v1", "e" + std::to_string(i) + "-e0"}) {
      const ContactFormation from = cf(s, pc);
      State st = certified(s, from);
      HypothesisReport h = hypothesize(s, from);
      EXPECT_EQ(h.hypotheses.size(), neighbouring_pcs(s, from.pcs()[0]).size()) << pc;
      for (const auto& to : h.hypotheses) {
        TransitionOutcome t = find_transition(s, st.anchor(), to);
        EXPECT_EQ(t.status, TransitionOutcome::Status::Valid) << pc << " -> " << to_string(to) << ": " << t.reason;
        ++directed;
        if (t.assignment)
          for (const auto& c : t.assignment->changes) categories.insert(c.category);
        if (t.path) {
          WitnessCheck w = recheck_witness(s, st.anchor(), to, *t.path);
          EXPECT_TRUE(w.ok) << pc << " -> " << to_string(to) << ": " << w.failure;
        }
      }
    }
  }
  EXPECT_EQ(directed, 60);
  // Every one of the paper's eight categories occurs among them.
  EXPECT_EQ(categories, (std::set<int>{1, 2, 3, 4, 5, 6, 7, 8}));
}

TEST(Transitions, ThePapersFigure8Transition) {
  // From the seed {v0-e0, v1-e1, v2-e2}: v0-e0 -> v0-v0 (category 7, the end
  // p0 slides to A's apex v0 along link 0) while v1-e1 and v2-e2 are kept.
  const Scene& s = builtin_paper_scene();
  CertifyOptions o;
  o.guess = s.seeds[0].guess;
  State st = certified(s, cf(s, "{v0-e0, v1-e1, v2-e2}"), o);
  const ContactFormation to = cf(s, "{v0-v0, v1-e1, v2-e2}");
  TransitionOutcome t = find_transition(s, st.anchor(), to);
  ASSERT_EQ(t.status, TransitionOutcome::Status::Valid) << t.reason;
  ASSERT_TRUE(t.path.has_value());
  EXPECT_EQ(t.assignment->direction, ChangeAssignment::Direction::Arrival);
  EXPECT_EQ(t.path->segments.back().segment.kind, PathSegment::Kind::Change);
  EXPECT_TRUE(recheck_witness(s, st.anchor(), to, *t.path).ok);
  // The endpoint: p0 exactly at A's v0 (the endpoint box holds v0's coordinates).
  EXPECT_TRUE(t.path->endpoint.lo[0] <= s.polygon.vertex(0).x && s.polygon.vertex(0).x <= t.path->endpoint.hi[0]);
  EXPECT_TRUE(t.path->endpoint.lo[1] <= s.polygon.vertex(0).y && s.polygon.vertex(0).y <= t.path->endpoint.hi[1]);
}

// The drawing samples of a witness: spread over its pieces, each within a
// quarter of its tube's radius of the piece's centre line (inside the
// tube: what verify checks), with short decimal text: a coordinate rounded
// on a grid 10^-p of at most half the radius has at most p places,
// and its shortest round-trip text is that decimal (at most 15 significant
// digits).
TEST(Transitions, DrawingSamplesLieInTheirTubesAndAreShort) {
  const Scene& s = builtin_paper_scene();
  CertifyOptions o;
  o.guess = s.seeds[0].guess;
  State st = certified(s, cf(s, "{v0-e0, v1-e1, v2-e2}"), o);
  TransitionOutcome t = find_transition(s, st.anchor(), cf(s, "{v0-v0, v1-e1, v2-e2}"));
  ASSERT_EQ(t.status, TransitionOutcome::Status::Valid) << t.reason;
  std::vector<const Tube*> tubes;
  for (const auto& seg : t.path->segments)
    for (const auto& piece : seg.pieces) tubes.push_back(&piece.tube);
  const std::vector<std::vector<double>> samples = drawing_samples(*t.path, 12);
  ASSERT_EQ(samples.size(), 12u);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    // Sample k sits at x = P k / 11 pieces along: piece floor(x) (the last for k = 11).
    const double x = double(tubes.size()) * double(k) / 11.0;
    const Tube& tube = *tubes[std::min(tubes.size() - 1, std::size_t(x))];
    const double sk = tube.s_lo + (x - std::floor(std::min(x, double(tubes.size() - 1)))) * (tube.s_hi - tube.s_lo);
    for (std::size_t v = 0; v < samples[k].size(); ++v) {
      const double line = tube.centre[v] + (sk - tube.s_mid()) * tube.tangent[v];
      EXPECT_LE(std::fabs(samples[k][v] - line), tube.radius[v] / 4 * (1 + 1e-9) + 1e-15) << "sample " << k << ", coordinate " << v;
      char text[32];
      std::snprintf(text, sizeof text, "%.15g", samples[k][v]);
      EXPECT_EQ(std::strtod(text, nullptr), samples[k][v]) << text << ": not a decimal of at most 15 digits";
    }
  }
}

TEST(Transitions, RemovingAContactFromThePapersSeed) {
  // Lifting link 0 off A's v0 while links 1 and 2 keep their contacts.
  const Scene& s = builtin_paper_scene();
  CertifyOptions o;
  o.guess = s.seeds[0].guess;
  State st = certified(s, cf(s, "{v0-e0, v1-e1, v2-e2}"), o);
  const ContactFormation to = cf(s, "{v1-e1, v2-e2}");
  TransitionOutcome t = find_transition(s, st.anchor(), to);
  ASSERT_EQ(t.status, TransitionOutcome::Status::Valid) << t.reason;
  EXPECT_EQ(t.assignment->direction, ChangeAssignment::Direction::Departure);
  EXPECT_EQ(t.path->segments.back().segment.kind, PathSegment::Kind::Departure);
  EXPECT_TRUE(recheck_witness(s, st.anchor(), to, *t.path).ok);
}

TEST(Transitions, KeepMotions) {
  // Keeping a v-v: from {v0-v0, v1-e1, v2-e2} (link 0's end pinned at A's
  // apex) lift link 2 off v2: the chain turns about the pinned vertex.
  const Scene& s = builtin_paper_scene();
  CertifyOptions o;
  o.guess = std::vector<std::array<double, 2>>{{1.996667, 2.99555}, {-2.69637, 1.98790}, {0.716398, -0.528164}, {6.27868, 0.0278573}};
  State vv = certified(s, cf(s, "{v0-v0, v1-e1, v2-e2}"), o);
  TransitionOutcome t = find_transition(s, vv.anchor(), cf(s, "{v0-v0, v1-e1}"));
  EXPECT_EQ(t.status, TransitionOutcome::Status::Valid) << t.reason;
  // Keeping e-e: the rotation of link 1 about A's v1 in the DESIGN example
  // {e1-e0, e1-e1, v1-v2} is impossible without passing through another CF:
  // sliding the corner joint into e1 turns it convex first (e1-e1 then covers
  // v1-v2), so that hypothesis is rejected.
  CertifyOptions e;
  e.guess = std::vector<std::array<double, 2>>{{9.04, 0}, {4.24, 0}, {0, 0}, {-3.354, 4.472}};
  State ee = certified(s, cf(s, "{e1-e0, e1-e1, v1-v2}"), e);
  TransitionOutcome u = find_transition(s, ee.anchor(), cf(s, "{e1-e0, e1-e1, e1-v2}"));
  EXPECT_NE(u.status, TransitionOutcome::Status::Valid) << u.reason;
  // Removing the corner contact instead: the joint slides along e1 off the
  // corner, links 0 and 1 staying on e1; inside the edge, with link 2
  // turning away from A, the joint is convex and e1-e1 covers it, so the CF
  // becomes {e1-e0, e1-e1}. The removal loses one constraint, not the two of
  // a v-v: the joint's other coordinate stays fixed by the line both links
  // lie on (7 independent constraints become 6).
  const ContactFormation covered = cf(s, "{e1-e0, e1-e1}");
  TransitionOutcome w = find_transition(s, ee.anchor(), covered);
  ASSERT_EQ(w.status, TransitionOutcome::Status::Valid) << w.reason;
  EXPECT_EQ(w.path->segments.back().segment.kind, PathSegment::Kind::Departure);
  EXPECT_TRUE(recheck_witness(s, ee.anchor(), covered, *w.path).ok);
  EXPECT_EQ(ConstraintSystem(s, cf(s, "{e1-e0, e1-e1, v1-v2}")).equations().size(), 7u);
  EXPECT_EQ(ConstraintSystem(s, covered).equations().size(), 6u);
}

TEST(Transitions, TwoChangesArrivingTogetherNextToAnEdgeLineCertify) {
  // On the paper's example, from {e0-v3, v0-e1} (p3 on e0, A's apex v0 on
  // link 1) both PCs change at once: p3 slides along e0 to A's v1 = (0,0)
  // (category 6) while link 1 turns about v0 onto e2 (category 1), arriving
  // at {e2-e1, v1-v3}. As link 1 comes down onto e2's line, p1 approaches
  // that line too, so "p1 off e2" is tiny on the pieces just before s = 1:
  // with pieces down to 2^-16 the boxes could not see it apart and the
  // motion stayed uncertified; it certifies with thinner pieces (2^-24, the
  // retry of paths left uncertified by an undecided predicate).
  const Scene& s = builtin_paper_scene();
  CertifyOptions o;
  o.guess = std::vector<std::array<double, 2>>{
      {6.4609533984754988, 1.1967091168934858}, {2.0075933182347763, 2.9876820356497547},
      {-1.4331606874202663, 5.465344618119123}, {0.050555237974281894, 0.075846770199467478}};
  State st = certified(s, cf(s, "{e0-v3, v0-e1}"), o);
  const ContactFormation to = cf(s, "{e2-e1, v1-v3}");
  TransitionOutcome t = find_transition(s, st.anchor(), to);
  ASSERT_EQ(t.status, TransitionOutcome::Status::Valid) << t.reason;
  EXPECT_EQ(t.assignment->direction, ChangeAssignment::Direction::Arrival);
  EXPECT_TRUE(recheck_witness(s, st.anchor(), to, *t.path).ok);
}

TEST(Transitions, AFailedPieceTriesAnotherPiece) {
  using transition_detail::shorter_step;
  const double h_min = std::ldexp(1.0, -16);
  // Not cut back: [0, 0.5] failed, [0, 0.25] next.
  EXPECT_EQ(shorter_step(0.5, 0.5, h_min), 0.25);
  // s_a = 0.875, h = 0.5: the try was [0.875, 1] (span 1/8). h = 1/4 and
  // 1/8 would try [0.875, 1] again; 1/16 tries [0.875, 0.9375].
  EXPECT_EQ(shorter_step(0.5, 0.125, h_min), 0.0625);
  // s_a = 1 - 2^-16 after a piece of 2^-16, h doubled to 2^-15: the try was
  // [s_a, 1] (span 2^-16), too fat. At h = h_min = 2^-16 it is tried all the
  // same (too fat is waived at the smallest step): not skipped.
  EXPECT_EQ(shorter_step(std::ldexp(1.0, -15), h_min, h_min), h_min);
  // And below h_min the segment gives up: one halving past it.
  EXPECT_EQ(shorter_step(h_min, h_min, h_min), h_min / 2);
}

TEST(Transitions, MixedChangesPassThroughAnotherCf) {
  // {v3-e0, v5-e1} -> {e2-e0} on the notch: v3-e0 -> e2-e0 gains a
  // constraint while v5-e1 is removed: not a neighbouring transition.
  Scene s = scene("notch_two_links.json");
  CertifyOptions o;
  o.guess = s.seeds[0].guess;
  State st = certified(s, cf(s, "{v3-e0, v5-e1}"), o);
  TransitionOutcome t = find_transition(s, st.anchor(), cf(s, "{e2-e0}"));
  EXPECT_EQ(t.status, TransitionOutcome::Status::Rejected);
  EXPECT_NE(t.reason.find("passes through another CF"), std::string::npos) << t.reason;
  EXPECT_EQ(t.rejection, TransitionOutcome::Rejection::Mixed);
}

TEST(Transitions, NoSearchIntoACfNoFreeConfigurationHas) {
  // The paper's seed {v0-e0, v1-e1, v2-e2} -> {e0-e0, e0-e1, e1-e2}: e0-e1
  // and e1-e2 lay links e1 and e2 along A's edges e0 and e1, which meet at
  // A's convex corner v1, so their joint v2 is at v1, where it is concave:
  // v1-v2 would be a PC, and no free configuration has this CF
  // (topology/unrealizable.h). Rejected as such, with no search run.
  const Scene& s = builtin_paper_scene();
  CertifyOptions o;
  o.guess = s.seeds[0].guess;
  State st = certified(s, cf(s, "{v0-e0, v1-e1, v2-e2}"), o);
  TransitionOutcome t = find_transition(s, st.anchor(), cf(s, "{e0-e0, e0-e1, e1-e2}"));
  EXPECT_EQ(t.status, TransitionOutcome::Status::Rejected);
  EXPECT_EQ(t.rejection, TransitionOutcome::Rejection::Unrealizable);
  EXPECT_NE(t.reason.find("no free configuration has"), std::string::npos) << t.reason;
  EXPECT_FALSE(t.path.has_value());
  // A searched hypothesis that finds a motion is no rejection at all.
  TransitionOutcome v = find_transition(s, st.anchor(), cf(s, "{v0-v0, v1-e1, v2-e2}"));
  EXPECT_EQ(v.status, TransitionOutcome::Status::Valid) << v.reason;
  EXPECT_EQ(v.rejection, TransitionOutcome::Rejection::None);
}

// The V notch with rational walls (0,0) (8,0) (8,4) (5,4) (3.5,2) (2,4) (0,4):
// its tip v4 = (3.5, 2) is reflex. A link through a reflex vertex always
// enters A (the exterior there is a wedge narrower than 180 degrees, so no
// line through the vertex stays outside): v4-e0 is not realizable, and every
// transition to it must fail.
Scene notch_scene(Rational link) { return testing::make_scene(testing::base_polygon(2), {link}); }

TEST(Transitions, TiltingAboutAReflexCornerFails) {
  // Category 2: the link along the right wall e3 (from (5,4) to the tip) must
  // overhang the tip to tilt about it; the left wall e4 is in the way.
  Scene s = notch_scene(Rational(1));
  CertifyOptions o;
  o.guess = std::vector<std::array<double, 2>>{{4.7, 3.6}, {4.1, 2.8}};
  State st = certified(s, cf(s, "{e3-e0}"), o);
  TransitionOutcome t = find_transition(s, st.anchor(), cf(s, "{v4-e0}"));
  EXPECT_NE(t.status, TransitionOutcome::Status::Valid) << t.reason;
}

TEST(Transitions, SlidingOffAReflexCornerIntoTheLinkFails) {
  // Category 8: the link's end at the tip, the link up the V; sliding the tip
  // into the open link would put the tip on a line through a reflex vertex.
  Scene s = notch_scene(Rational(1));
  CertifyOptions o;
  o.guess = std::vector<std::array<double, 2>>{{3.5, 2}, {3.5, 3}};
  State st = certified(s, cf(s, "{v4-v0}"), o);
  TransitionOutcome t = find_transition(s, st.anchor(), cf(s, "{v4-e0}"));
  EXPECT_NE(t.status, TransitionOutcome::Status::Valid) << t.reason;
  // Sliding the end up a wall instead (category 5) works.
  TransitionOutcome u = find_transition(s, st.anchor(), cf(s, "{e3-v0}"));
  EXPECT_EQ(u.status, TransitionOutcome::Status::Valid) << u.reason;
}

TEST(Transitions, LiftingOffIntoAIsRejectedByTheTracker) {
  // Removing e0-v0 on segment_triangle by moving p0 to A's interior side of
  // e0 (cross(e0, p0 - v0) > 0): the tracker stops at the penetration.
  Scene s = scene("segment_triangle.json");
  CertifyOptions o;
  o.guess = std::vector<std::array<double, 2>>{{3, 0}, {3, -2.5}};
  State st = certified(s, cf(s, "{e0-v0}"), o);
  PathSegment seg;
  seg.kind = PathSegment::Kind::Departure;
  seg.holds = ContactFormation{};
  seg.end_cf = cf(s, "{e0-v0}");
  seg.end_side = -1;
  seg.rows = constant_rows(ConstraintSystem(s, ContactFormation{}));  // the link length
  QuadraticPolynomial lift;  // cross((6,0), p0 - (0,0)) = 6 y0
  lift.add_linear(y_var(0), Rational(6));
  seg.rows.push_back({lift, lift + [] { QuadraticPolynomial c; c.add_constant(Rational(-3, 10)); return c; }(), "lift into A"});
  seg.rows.push_back(moving_row([] { QuadraticPolynomial x; x.add_linear(x_var(0), Rational(1)); return x; }(), Rational(3),
                                [] { QuadraticPolynomial x; x.add_linear(x_var(0), Rational(1)); return x; }(), Rational(3), "x0"));
  seg.rows.push_back(moving_row([] { QuadraticPolynomial x; x.add_linear(x_var(1), Rational(1)); return x; }(), Rational(3),
                                [] { QuadraticPolynomial x; x.add_linear(x_var(1), Rational(1)); return x; }(), Rational(3), "x1"));
  std::vector<double> q0;
  for (const auto& v : st.cert.vertices_float) {
    q0.push_back(v[0]);
    q0.push_back(v[1]);
  }
  TrackResult tr = track_segment(s, seg, q0);
  EXPECT_FALSE(tr.reached);
  EXPECT_NE(tr.stop_reason.find("not free"), std::string::npos) << tr.stop_reason;
  // The search itself lifts off to the exterior side (the complete loss of
  // contact is no LN hypothesis, but the motion exists).
  TransitionOutcome t = find_transition(s, st.anchor(), ContactFormation{});
  EXPECT_EQ(t.status, TransitionOutcome::Status::Valid) << t.reason;
}

// A one-link segment of segment_triangle (A: (0,0), (6,0), (2,3), its
// interior above e0 = v0 v1 near x = 3; the link 2.5 long) holding the
// length, x0 = x1 = 3 and moving y0 from -1 to `to`: at s = 1 the link hangs
// straight down from (3, to) to (3, to - 2.5).
PathSegment hanging_link(const Scene& s, const Rational& to, const ContactFormation& end) {
  auto var = [](int v) {
    QuadraticPolynomial p;
    p.add_linear(v, Rational(1));
    return p;
  };
  PathSegment seg;
  seg.kind = PathSegment::Kind::Change;
  seg.holds = ContactFormation{};
  seg.end_cf = end;
  seg.end_side = +1;
  seg.rows = constant_rows(ConstraintSystem(s, ContactFormation{}));
  seg.rows.push_back(moving_row(var(y_var(0)), Rational(-1), var(y_var(0)), to, "y0"));
  seg.rows.push_back(moving_row(var(x_var(0)), Rational(3), var(x_var(0)), Rational(3), "x0"));
  seg.rows.push_back(moving_row(var(x_var(1)), Rational(3), var(x_var(1)), Rational(3), "x1"));
  return seg;
}

TEST(CheapRejection, AnEndCheckedFromNearItIsTheEndTheTrackerChecks) {
  // check_end_near lands, from a point near the segment's end, where the
  // tracker's corrector lands at s = 1, and makes the tracker's check there.
  const Scene s = scene("segment_triangle.json");
  const std::vector<double> start{3, -1, 3, -3.5};
  // To y0 = -1/2: free, no contact, the CF expected ({}). From an aim off
  // the rows (x0 = 3.1, x1 = 2.9, y0 = -0.4) the corrector still lands at
  // (3, -0.5, 3, -3): the check passes there, as the tracker's does.
  const PathSegment free_end = hanging_link(s, Rational(-1, 2), ContactFormation{});
  const IncidenceStructure none(s, ContactFormation{});
  std::optional<FloatCheck> c = check_end_near(s, free_end, {3.1, -0.4, 2.9, -3.0}, none);
  ASSERT_TRUE(c.has_value());
  EXPECT_TRUE(c->ok) << c->problem;
  EXPECT_TRUE(track_segment(s, free_end, start).reached);
  // To y0 = 0: p0 = (3, 0) lies inside e0 (0 < 3 < 6), an arrival at
  // {e0-v0}: the tracker ends there, and the end checks out against that
  // CF. Against the empty CF the touching is undecided: a zero is known
  // only from a CF's equations, never from intervals (so an undecided end
  // check fails nothing: the tracked end, a rounding away, may decide).
  const ContactFormation touch = cf(s, "{e0-v0}");
  const PathSegment arrival = hanging_link(s, Rational(0), touch);
  const IncidenceStructure touching(s, touch);
  c = check_end_near(s, arrival, {3, 0.01, 3, -2.49}, touching);
  ASSERT_TRUE(c.has_value());
  EXPECT_TRUE(c->ok) << c->problem;
  EXPECT_TRUE(track_segment(s, arrival, start).reached);
  c = check_end_near(s, hanging_link(s, Rational(0), ContactFormation{}), {3, 0.01, 3, -2.49}, none);
  ASSERT_TRUE(c.has_value());
  EXPECT_FALSE(c->decided);
  EXPECT_EQ(c->problem, "undecided: touching e0-v0");
  // To y0 = 1/2: p0 = (3, 0.5) is inside the triangle (at y = 0.5 it spans
  // x in (1/3, 35/6)), the link crosses e0: decided, not free.
  c = check_end_near(s, hanging_link(s, Rational(1, 2), touch), {3, 0.5, 3, -2}, touching);
  ASSERT_TRUE(c.has_value());
  EXPECT_TRUE(c->decided);
  EXPECT_EQ(c->problem.rfind("not free: link e0", 0), 0u) << c->problem;
  // A departure's changing end is at s = 0: nothing to check at s = 1.
  PathSegment departure = free_end;
  departure.end_side = -1;
  EXPECT_FALSE(check_end_near(s, departure, {3, -0.5, 3, -3}, none).has_value());
}

// The channel: a C-shaped A whose floor (y <= 0) and ceiling (2 <= y <= 3)
// leave a slot 2 high and 10 deep, open to the left at x = 0, closed by the
// back wall x = 10; one link of length 3, longer than the slot is high.
//   v0 (0,0) mouth, floor   v1 (0,-1)   v2 (12,-1)   v3 (12,3)   v4 (0,3)
//   v5 (0,2) mouth, ceiling v6 (10,2) and v7 (10,0): the slot's back corners (reflex)
//   e4 = v4v5 the ceiling's front face, e5 = v5v6 the ceiling's underside,
//   e6 = v6v7 the back wall, e7 = v7v0 the floor's top.
// Inside the slot the link can never stand upright (3 > 2): a link with one
// end on the floor or the ceiling keeps pointing the way it points, left or
// right, on every motion that keeps that contact. So the same change is
// possible from one side and blocked by an edge of A from the other: each
// test below checks both, so it is the obstacle, not the search, that fails.
// A one-link scene (link 3) from A's vertices (halves are exact doubles).
Scene slot_scene(std::initializer_list<std::pair<double, double>> vertices) {
  std::vector<ExactPoint> a;
  for (auto [x, y] : vertices) a.push_back({Rational(x), Rational(y)});
  return testing::make_scene(a, {Rational(3)});
}
Scene channel_scene() { return slot_scene({{0, 0}, {0, -1}, {12, -1}, {12, 3}, {0, 3}, {0, 2}, {10, 2}, {10, 0}}); }
State certified_near(const Scene& s, const std::string& c, std::vector<std::array<double, 2>> guess) {
  CertifyOptions o;
  o.guess = std::move(guess);
  return certified(s, cf(s, c), o);
}
int category_of(const TransitionOutcome& t) {
  if (!t.assignment) return 0;
  for (const auto& c : t.assignment->changes)
    if (c.action == PcChange::Action::Change) return c.category;
  return 0;
}

TEST(ObstacleTransitions, SlidingAnEndIntoTheBackCornerIsBlockedByTheBackWall) {
  // Category 6, {e7-v0} -> {v7-v0}: p0 slides along the floor into the back
  // corner v7 = (10,0). Pointing left (p1 = p0 + 3(-cos t, sin t)) the link
  // then lies in the slot: possible. Pointing right it would have to leave
  // v7 to the right, into the block x > 10 behind the back wall e6; and it
  // cannot turn round on the way (upright it would reach y = 3 > 2).
  const Scene s = channel_scene();
  const State left = certified_near(s, "{e7-v0}", {{8, 0}, {5.181, 1.026}});
  TransitionOutcome ok = find_transition(s, left.anchor(), cf(s, "{v7-v0}"));
  EXPECT_EQ(ok.status, TransitionOutcome::Status::Valid) << ok.reason;
  EXPECT_EQ(category_of(ok), 6);
  const State right = certified_near(s, "{e7-v0}", {{5, 0}, {7.819, 1.026}});
  TransitionOutcome blocked = find_transition(s, right.anchor(), cf(s, "{v7-v0}"));
  EXPECT_NE(blocked.status, TransitionOutcome::Status::Valid) << blocked.reason;
  EXPECT_EQ(category_of(blocked), 6);
}

TEST(ObstacleTransitions, SlidingAnEndUpTheCeilingsFrontIsBlockedByTheCeiling) {
  // Category 5, {v5-v0} -> {e4-v0}: p0 at the ceiling's mouth corner v5 =
  // (0,2) slides up its front face e4 (x = 0, 2 < y < 3). With the link out
  // in the open (up and to the left) that is free. With the link in the slot
  // (down and to the right) p0 above y = 2 puts the link through the
  // ceiling (0 < x, 2 < y < 3 is inside A), and the link cannot swing out of
  // the slot while p0 stays at v5 (straight down it would reach the floor,
  // level it would lie along the ceiling's underside: another CF).
  const Scene s = channel_scene();
  const State out = certified_near(s, "{v5-v0}", {{0, 2}, {-2.598, 3.5}});
  TransitionOutcome ok = find_transition(s, out.anchor(), cf(s, "{e4-v0}"));
  EXPECT_EQ(ok.status, TransitionOutcome::Status::Valid) << ok.reason;
  EXPECT_EQ(category_of(ok), 5);
  const State in = certified_near(s, "{v5-v0}", {{0, 2}, {2.819, 0.974}});
  TransitionOutcome blocked = find_transition(s, in.anchor(), cf(s, "{e4-v0}"));
  EXPECT_NE(blocked.status, TransitionOutcome::Status::Valid) << blocked.reason;
  EXPECT_EQ(category_of(blocked), 5);
}

TEST(ObstacleTransitions, LyingDownOnTheBackWallIsBlockedByFloorAndCeiling) {
  // Category 3, {e6-v1} -> {e6-e0}: p1 on the back wall, the link turning
  // about it onto the wall's line. The wall is 2 long and the link 3, and
  // beyond both ends of the wall the line x = 10 runs inside A (the floor
  // below v7, the ceiling above v6): no configuration has the CF {e6-e0}, so
  // no motion reaches it. The same change onto the floor, {e7-v0} ->
  // {e7-e0}, has room (the floor is 10 long).
  const Scene s = channel_scene();
  const State wall = certified_near(s, "{e6-v1}", {{7.046, 0.479}, {10, 1}});
  TransitionOutcome blocked = find_transition(s, wall.anchor(), cf(s, "{e6-e0}"));
  EXPECT_NE(blocked.status, TransitionOutcome::Status::Valid) << blocked.reason;
  EXPECT_EQ(category_of(blocked), 3);
  EXPECT_FALSE(certify_state(s, cf(s, "{e6-e0}"), {}).certified);
  const State floor = certified_near(s, "{e7-v0}", {{5, 0}, {7.819, 1.026}});
  TransitionOutcome ok = find_transition(s, floor.anchor(), cf(s, "{e7-e0}"));
  EXPECT_EQ(ok.status, TransitionOutcome::Status::Valid) << ok.reason;
  EXPECT_EQ(category_of(ok), 3);
}

// The cheap rejection (TransitionOptions::reject_penetrating_ends, issue 16):
// an arrival whose numeric path reaches its targets where a box around the
// configuration is not free is given up before any candidate is built.
long candidates_given_up() {
  long n = 0;
  for (const auto& [family, tally] : transition_stats().variants) n += tally.ended_not_free;
  return n;
}
long candidates_tracked() {
  long n = 0;
  for (const auto& [family, tally] : transition_stats().variants) n += tally.tracked;
  return n;
}

TEST(CheapRejection, AnArrivalWhoseEveryTargetFoldsBuildsNoCandidate) {
  // The paper's example, {e0-v0, e0-v2} -> {e0-e0, e0-e2}: links e0 and e2
  // both along A's edge e0 = v0 v1, from (1.996667, 2.99555) to (0, 0),
  // 3.6 long (3.6^2 = 1.996667^2 + 2.99555^2 = 12.96). Then v1 and v2 are on
  // that line, so link e1 is too: the chain lies on one line. Put v1 at a
  // and v2 at a + 4.24 on it (the other orientation is the mirror image),
  // the edge at [0, 3.6]. Without a fold at v1 link e0 covers [a - 4.8, a],
  // so overlapping the edge needs a > 0; without a fold at v2 link e2
  // covers [a + 4.24, a + 9.83], overlapping it needs a < -0.64. So every
  // configuration of the target folds two links onto each other, a fact of
  // its equations (decided from them over any box): the numeric end is not
  // free, and no candidate can end free. (topology's unrealizable() knows
  // this CF from the CF alone, a link between two points of an edge line:
  // it is off here, to test the search's own rejection.)
  const Scene& s = builtin_paper_scene();
  CertifyResult r = certify_state(s, cf(s, "{e0-v0, e0-v2}"), {});
  ASSERT_TRUE(r.certified) << r.reason;
  const State from{*r.certificate, ConstraintSystem(s, cf(s, "{e0-v0, e0-v2}"))};
  TransitionOptions on;
  on.reject_unrealizable = false;
  transition_stats() = {};
  TransitionOutcome with = find_transition(s, from.anchor(), cf(s, "{e0-e0, e0-e2}"), on);
  EXPECT_EQ(with.status, TransitionOutcome::Status::Rejected) << with.reason;
  EXPECT_GT(candidates_given_up(), 0) << with.reason;
  EXPECT_EQ(candidates_tracked(), 0);
  EXPECT_NE(with.reason.find("where the targets are reached: not free: links e0 and e1 fold"), std::string::npos)
      << with.reason;
  // Without it the candidates are built and tracked, and fail all the same.
  TransitionOptions off = on;
  off.reject_penetrating_ends = false;
  transition_stats() = {};
  TransitionOutcome without = find_transition(s, from.anchor(), cf(s, "{e0-e0, e0-e2}"), off);
  EXPECT_EQ(without.status, TransitionOutcome::Status::Rejected) << without.reason;
  EXPECT_EQ(candidates_given_up(), 0);
}

TEST(CheapRejection, TwoStatesOfThePapersExampleEndTheSameWithAndWithoutIt) {
  // Soundness for the search: every hypothesis from these states ends the
  // same (status, and the variant that found it) whether or not such ends
  // are given up early, while the check fires on several of them (measured:
  // 5 and 11 candidates), so the two searches differ. (Unrealizable
  // targets are searched too: most of the ends given up are theirs.)
  const Scene& s = builtin_paper_scene();
  TransitionOptions on;
  on.reject_unrealizable = false;
  TransitionOptions off = on;
  off.reject_penetrating_ends = false;
  for (const char* text : {"{e0-v0, e0-v2}", "{e0-v3, v0-e0}"}) {
    long given_up = 0;
    for_each_hypothesis(s, text, [&](const State& from, const ContactFormation& to) {
      transition_stats() = {};
      TransitionOutcome with = find_transition(s, from.anchor(), to, on);
      given_up += candidates_given_up();
      TransitionOutcome without = find_transition(s, from.anchor(), to, off);
      EXPECT_EQ(with.status, without.status) << text << " -> " << to_string(to) << ": " << with.reason << " / "
                                             << without.reason;
      EXPECT_EQ(with.variant, without.variant) << text << " -> " << to_string(to);
    });
    EXPECT_GT(given_up, 0) << text;
  }
}

TEST(CheapRejection, UnrealizableTargetsFindNoMotionWhenSearched) {
  // Soundness of topology's unrealizable() for the search, beyond the
  // property test over constructed configurations: every hypothesis of
  // these states of the paper's example that it rejects, searched in full
  // (every variant, certified), finds no motion either; and it rejects
  // some of each state's (measured: 3, 1 and 46).
  const Scene& s = builtin_paper_scene();
  TransitionOptions searched;
  searched.reject_unrealizable = false;
  for (const char* text : {"{e0-v0, e0-v2}", "{e0-v3, v0-e0}", "{v0-e0, v1-e1, v2-e2}"}) {
    int rejected = 0;
    for_each_hypothesis(s, text, [&](const State& from, const ContactFormation& to) {
      const TransitionOutcome quick = find_transition(s, from.anchor(), to);
      if (quick.rejection != TransitionOutcome::Rejection::Unrealizable) return;
      ++rejected;
      const TransitionOutcome full = find_transition(s, from.anchor(), to, searched);
      EXPECT_NE(full.status, TransitionOutcome::Status::Valid) << text << " -> " << to_string(to) << ": " << quick.reason;
    });
    EXPECT_GT(rejected, 0) << text;
  }
}

TEST(CheapRejection, FarEndsCheckedFirstChangeNoOutcome) {
  // Soundness for the search, as above: with the far ends checked before
  // tracking (an arrival's end, a departure's first steps from the numeric
  // approach's end), every hypothesis from these states of the paper's
  // example ends the same (status and variant) as when every candidate is
  // tracked whole, while the check fires on some (measured: 81, 41 and 15
  // candidates).
  const Scene& s = builtin_paper_scene();
  TransitionOptions off;
  off.check_ends_before_tracking = false;
  for (const char* text : {"{e0-e0, v1-v1}", "{e1-e1, v0-e0}", "{v0-e0, v2-v3}"}) {
    long checked_first = 0;
    for_each_hypothesis(s, text, [&](const State& from, const ContactFormation& to) {
      transition_stats() = {};
      TransitionOutcome with = find_transition(s, from.anchor(), to);
      for (const auto& [family, tally] : transition_stats().variants) checked_first += tally.failed_before_tracking;
      transition_stats() = {};
      TransitionOutcome without = find_transition(s, from.anchor(), to, off);
      for (const auto& [family, tally] : transition_stats().variants) EXPECT_EQ(tally.failed_before_tracking, 0);
      EXPECT_EQ(with.status, without.status) << text << " -> " << to_string(to) << ": " << with.reason << " / "
                                             << without.reason;
      EXPECT_EQ(with.variant, without.variant) << text << " -> " << to_string(to);
    });
    EXPECT_GT(checked_first, 0) << text;
  }
}

TEST(CheapRejection, AGivenTargetSystemMustBeTheTargetsOwn) {
  // find_transition checks what it is handed (a shared per-CF system).
  const Scene s = channel_scene();
  const State wall = certified_near(s, "{e6-v1}", {{7.046, 0.479}, {10, 1}});
  const ConstraintSystem floor(s, cf(s, "{e7-e0}"));
  EXPECT_THROW(find_transition(s, wall.anchor(), cf(s, "{e6-e0}"), {}, &floor), std::invalid_argument);
  const ConstraintSystem own(s, cf(s, "{e6-e0}"));
  EXPECT_EQ(find_transition(s, wall.anchor(), cf(s, "{e6-e0}"), {}, &own).status, TransitionOutcome::Status::Rejected);
}

TEST(ObstacleTransitions, KeepingAContactWhileTheOtherSlidesIsBlockedByTheBackWall) {
  // A keep-motion: {e7-v0, e5-v1} -> {e7-v0, v6-v1}. The link spans the slot
  // from the floor (p0) to the ceiling (p1), 2 up and sqrt(9 - 4) = 2.236
  // across; keeping p0 on the floor, p1 slides along the ceiling into the
  // back corner v6 = (10,2). It cannot turn the other way across on the way
  // (upright it would need 3 of the slot's 2). Leaning right (p1 ahead of
  // p0) the whole link translates right until p1 is at v6, p0 at (7.764,0):
  // free. Leaning left, p1 at v6 would put p0 at x = 12.236, behind the back
  // wall e6 (and on the way p0 reaches v7 first).
  const Scene s = channel_scene();
  const State right = certified_near(s, "{e7-v0, e5-v1}", {{5, 0}, {7.236, 2}});
  TransitionOutcome ok = find_transition(s, right.anchor(), cf(s, "{e7-v0, v6-v1}"));
  EXPECT_EQ(ok.status, TransitionOutcome::Status::Valid) << ok.reason;
  EXPECT_EQ(category_of(ok), 6);
  const State left = certified_near(s, "{e7-v0, e5-v1}", {{7.236, 0}, {5, 2}});
  TransitionOutcome blocked = find_transition(s, left.anchor(), cf(s, "{e7-v0, v6-v1}"));
  EXPECT_NE(blocked.status, TransitionOutcome::Status::Valid) << blocked.reason;
  ASSERT_TRUE(blocked.assignment.has_value());
  EXPECT_EQ(blocked.assignment->changes.size(), 2u);
  EXPECT_TRUE(std::any_of(blocked.assignment->changes.begin(), blocked.assignment->changes.end(),
                          [](const PcChange& c) { return c.action == PcChange::Action::Keep; }));
}

TEST(ObstacleTransitions, SlidingTheLinkIntoAShortSlotIsBlockedByItsWalls) {
  // Category 7, {v0-e0} -> {v0-v1}: the channel made short (back wall at
  // x = 2, A = (0,0) (0,-1) (4,-1) (4,3) (0,3) (0,2) (2,2) (2,0)). The link
  // rests on the mouth corner v0 = (0,0), p0 up in the slot, p1 out in the
  // open. While v0 stays inside the link its direction stays strictly between
  // level (it would lie on the floor e7) and upright (on the front face e0),
  // so p0 stays the end in the slot. Sliding the link in until p1 reaches v0
  // would put all 3 of it on a ray from v0 into the slot, which meets the
  // ceiling or the back wall within 2 sqrt 2 < 3. Sliding it out until p0
  // reaches v0 is free.
  const Scene s = slot_scene({{0, 0}, {0, -1}, {4, -1}, {4, 3}, {0, 3}, {0, 2}, {2, 2}, {2, 0}});
  const State st = certified_near(s, "{v0-e0}", {{1.149, 0.964}, {-1.149, -0.964}});  // 40 degrees, 1.5 each side
  TransitionOutcome blocked = find_transition(s, st.anchor(), cf(s, "{v0-v1}"));
  EXPECT_NE(blocked.status, TransitionOutcome::Status::Valid) << blocked.reason;
  EXPECT_EQ(category_of(blocked), 7);
  TransitionOutcome ok = find_transition(s, st.anchor(), cf(s, "{v0-v0}"));
  EXPECT_EQ(ok.status, TransitionOutcome::Status::Valid) << ok.reason;
  EXPECT_EQ(category_of(ok), 7);
}

TEST(ObstacleTransitions, TurningOntoTheFrontFaceIsBlockedByTheCeilingsFront) {
  // Category 1, {v0-e0} -> {e0-e0}: the channel with a step in front,
  // A = (0,0) (0,-0.5) (-2,-0.5) (-2,-1) (12,-1) (12,3) (0,3) (0,2) (10,2)
  // (10,0); e0 = the floor's front face x = 0, -0.5 <= y <= 0, e6 = the
  // ceiling's front face x = 0, 2 <= y <= 3, e9 = the floor's top. A link on
  // the line x = 0 overlapping e0 cannot dip below y = -0.5 (the step is
  // inside A there), so it reaches y >= 2.5 and lies on e6 as well: no
  // configuration has the CF {e0-e0} alone (csgen classify finds
  // {e0-e0, e6-e0, v1-v0} for the link from (0,-0.5) to (0,2.5)). Turning the
  // same link about v0 onto the floor instead, {v0-e0} -> {e9-e0}, is free.
  const Scene s = slot_scene({{0, 0}, {0, -0.5}, {-2, -0.5}, {-2, -1}, {12, -1}, {12, 3}, {0, 3}, {0, 2}, {10, 2}, {10, 0}});
  const State st = certified_near(s, "{v0-e0}", {{1.970, 0.347}, {-0.985, -0.174}});  // 10 degrees, 2 in the slot
  TransitionOutcome blocked = find_transition(s, st.anchor(), cf(s, "{e0-e0}"));
  EXPECT_NE(blocked.status, TransitionOutcome::Status::Valid) << blocked.reason;
  EXPECT_EQ(category_of(blocked), 1);
  EXPECT_FALSE(certify_state(s, cf(s, "{e0-e0}"), {}).certified);
  TransitionOutcome ok = find_transition(s, st.anchor(), cf(s, "{e9-e0}"));
  EXPECT_EQ(ok.status, TransitionOutcome::Status::Valid) << ok.reason;
  EXPECT_EQ(category_of(ok), 1);
}

TEST(ObstacleTransitions, TiltingOffAboutTheOverhangingEndIsBlockedByTheBackWall) {
  // Category 4, {e7-e0} -> {e7-v1}: the link lies on the floor e7 of a short
  // slot (back wall e6 at x = 2.5, A = (0,0) (0,-1) (4.5,-1) (4.5,3) (0,3)
  // (0,2) (2.5,2) (2.5,0)), p0 = (2.4,0) at the back and p1 = (-0.6,0)
  // overhanging the mouth. Tilting it off about p1 needs p1 inside the
  // floor first (DESIGN §5: an overhanging e-e slides back before it tilts),
  // which puts p0 = p1 + (3,0) at x > 3, behind the back wall; and the link
  // cannot reverse its direction while it lies on the floor. {e7-v1} itself
  // is realizable (p1 = (0.1,0), the link at 40 degrees: p0 = (2.40,1.93)
  // inside the slot). In the 10-deep channel the same start slides back and
  // tilts off; and in the short slot it tilts off about p0, which is on the
  // floor already ({e7-v0}).
  const Scene s = slot_scene({{0, 0}, {0, -1}, {4.5, -1}, {4.5, 3}, {0, 3}, {0, 2}, {2.5, 2}, {2.5, 0}});
  const State st = certified_near(s, "{e7-e0}", {{2.4, 0}, {-0.6, 0}});
  TransitionOutcome blocked = find_transition(s, st.anchor(), cf(s, "{e7-v1}"));
  EXPECT_NE(blocked.status, TransitionOutcome::Status::Valid) << blocked.reason;
  EXPECT_EQ(category_of(blocked), 4);
  CertifyOptions tilted;
  tilted.guess = {{2.398, 1.928}, {0.1, 0}};
  EXPECT_TRUE(certify_state(s, cf(s, "{e7-v1}"), tilted).certified);
  TransitionOutcome about_p0 = find_transition(s, st.anchor(), cf(s, "{e7-v0}"));
  EXPECT_EQ(about_p0.status, TransitionOutcome::Status::Valid) << about_p0.reason;
  EXPECT_EQ(category_of(about_p0), 4);
  const Scene deep = channel_scene();
  const State deep_st = certified_near(deep, "{e7-e0}", {{2.4, 0}, {-0.6, 0}});
  TransitionOutcome ok = find_transition(deep, deep_st.anchor(), cf(deep, "{e7-v1}"));
  EXPECT_EQ(ok.status, TransitionOutcome::Status::Valid) << ok.reason;
  EXPECT_EQ(category_of(ok), 4);
}

TEST(ObstacleTransitions, KeepingALinkOnTheFloorOfAPocketItFillsBlocksItsRemovals) {
  // A keep-e-e motion with removals: a pocket 2 deep in a block, A = (0,2)
  // (0,0) (w,0) (w,2) (w+1,2) (w+1,-1) (-1,-1) (-1,2); e1 = its floor, v1 =
  // (0,0) and v2 = (w,0) its bottom corners (reflex: a v-v there is
  // principal even under the link lying on e1). With w = 3 the link of 3
  // fills the floor, {e1-e0, v1-v0, v2-v1}. Keeping it on the floor line
  // (e1-e0 kept) it can only slide along it, and either way one end goes
  // into a wall (e0 at x = 0 or e2 at x = 3): removing both corner contacts
  // is blocked by the pocket's walls. With w = 4 the same removal of the
  // corner contact, {e1-e0, v1-v0} -> {e1-e0}, slides the link right: free.
  auto pocket = [](double w) { return slot_scene({{0, 2}, {0, 0}, {w, 0}, {w, 2}, {w + 1, 2}, {w + 1, -1}, {-1, -1}, {-1, 2}}); };
  const Scene tight = pocket(3);
  const State full = certified_near(tight, "{e1-e0, v1-v0, v2-v1}", {{0, 0}, {3, 0}});
  TransitionOutcome blocked = find_transition(tight, full.anchor(), cf(tight, "{e1-e0}"));
  EXPECT_NE(blocked.status, TransitionOutcome::Status::Valid) << blocked.reason;
  ASSERT_TRUE(blocked.assignment.has_value());
  EXPECT_EQ(std::count_if(blocked.assignment->changes.begin(), blocked.assignment->changes.end(),
                          [](const PcChange& c) { return c.action == PcChange::Action::Remove; }),
            2);
  const Scene wide = pocket(4);
  const State corner = certified_near(wide, "{e1-e0, v1-v0}", {{0, 0}, {3, 0}});
  TransitionOutcome ok = find_transition(wide, corner.anchor(), cf(wide, "{e1-e0}"));
  EXPECT_EQ(ok.status, TransitionOutcome::Status::Valid) << ok.reason;
}

// Motions the minimum-norm search step used to miss (motion/README, "Known
// misses"): it mixes a slide into every turn and a turn into every slide.
// Each start is the representative the channel's BFS had.

TEST(SearchPreparations, SlideTheLinkAlongTheCornerBeforeTurningUpright) {
  // Category 1, {v0-e0} -> {e0-e0}: the link rests on the mouth corner v0 =
  // (0,0), nearly level, 2.27 of it in the slot. Turning it upright about v0
  // directly swings that end to height 2.27 sin(a) at x = 2.27 cos(a) > 0,
  // through the ceiling (y = 2) at a = 62 degrees. Slid first (v0 staying
  // inside the link) to 1.5 on each side, the slot end sweeps a quarter disc
  // of radius 1.5 < 2 inside the slot and the other end the open quadrant
  // x, y < 0; upright, the link runs from (0,1.5) to (0,-1.5) and lies on
  // the front face e0 (x = 0, -1 <= y <= 0) over its whole length, its ends
  // in the open: exactly {e0-e0} (v0 and v1 lie inside the link, covered by
  // e0-e0: both are convex corners of A).
  const Scene s = channel_scene();
  const State st = certified_near(s, "{v0-e0}", {{-0.734694, -0.0151499}, {2.26467, 0.0466992}});
  TransitionOutcome t = find_transition(s, st.anchor(), cf(s, "{e0-e0}"));
  EXPECT_EQ(t.status, TransitionOutcome::Status::Valid) << t.reason;
  EXPECT_EQ(category_of(t), 1);
}

TEST(SearchPreparations, TurnTheLongWayRoundAboutAFixedEnd) {
  // Category 3, {e0-v1} -> {e0-e0}: p1 = (0,-0.615) on the front face e0
  // (x = 0, -1 < y < 0), the link up and to the left. Lying down upwards puts
  // its top at y = p1.y + 3 in (2,3), on the ceiling's front face e4 as well:
  // {e0-e0, e4-e0}, for every position of p1 on e0. Downwards (the long way,
  // through the empty half-plane x < 0) it lies on e0 from p1 to (0,-1) and
  // reaches (0,-3.615) in the open: {e0-e0}. Sliding p1 on the way takes it
  // off e0 (0.385 from its end), so the turn must keep p1 where it is.
  const Scene s = channel_scene();
  const State st = certified_near(s, "{e0-v1}", {{-1.17448, 2.14545}, {0, -0.615088}});
  TransitionOutcome t = find_transition(s, st.anchor(), cf(s, "{e0-e0}"));
  EXPECT_EQ(t.status, TransitionOutcome::Status::Valid) << t.reason;
  EXPECT_EQ(category_of(t), 3);
}

TEST(SearchPreparations, SlideAnEndToTheMouthWithoutTurning) {
  // Category 6, {e5-v1} -> {v5-v1}: p1 = (9.585,2) on the ceiling, p0 =
  // (7.2,0.18) below and behind it. Translated 9.585 to the left the link
  // keeps its ends at heights 2 and 0.18, above the floor, and ends with p1
  // at the mouth corner v5 = (0,2), p0 at (-2.385,0.18) in the open: free.
  // Turning while sliding (the minimum-norm step moves p0 along the link)
  // drives p0 into the floor on the way.
  const Scene s = channel_scene();
  const State st = certified_near(s, "{e5-v1}", {{7.2, 0.179811}, {9.58472, 2}});
  TransitionOutcome t = find_transition(s, st.anchor(), cf(s, "{v5-v1}"));
  EXPECT_EQ(t.status, TransitionOutcome::Status::Valid) << t.reason;
  EXPECT_EQ(category_of(t), 6);
}

TEST(SearchPreparations, HeldFunctionsStayAtTheirStartingValues) {
  // seek_targets with every link's direction held: the slide of p1 along the
  // ceiling to x = 0 is then a translation (the direction (2.385, 1.820) / 3
  // at every point, up to the float tolerance of the projection).
  const Scene s = channel_scene();
  const ContactFormation c = cf(s, "{e5-v1}");
  const ConstraintSystem sys(s, c);
  const std::vector<double> q0{7.2, 2 - std::sqrt(9 - 2.38472 * 2.38472), 9.58472, 2};
  SeekStyle style;
  QuadraticPolynomial direction;  // cross(p1 - p0 at q0, p1 - p0), zero at q0 up to rounding
  const double uy = 2 - q0[1];
  direction.add_linear(x_var(0), rational_from_double(uy));
  direction.add_linear(x_var(1), Rational(0) - rational_from_double(uy));
  direction.add_linear(y_var(0), Rational(0) - rational_from_double(2.38472));
  direction.add_linear(y_var(1), rational_from_double(2.38472));
  style.held.push_back(direction);
  QuadraticPolynomial x1;
  x1.add_linear(x_var(1), Rational(1));
  NumericPath np = seek_targets(s, sys, {x1}, {Rational(0)}, q0, scene_size(s), style);
  ASSERT_TRUE(np.ok) << np.reason;
  EXPECT_NEAR(np.points.back()[2], 0.0, 1e-9);
  for (const auto& q : np.points) {
    EXPECT_NEAR(q[2] - q[0], 2.38472, 1e-9);
    EXPECT_NEAR(q[3] - q[1], uy, 1e-9);
  }
}

TEST(WitnessSoundness, MutatedPathsAreRejected) {
  Scene s = scene("segment_triangle.json");
  State st = certified(s, cf(s, "{v2-e0}"));
  const ContactFormation to = cf(s, "{v2-v0}");
  TransitionOutcome t = find_transition(s, st.anchor(), to);
  ASSERT_EQ(t.status, TransitionOutcome::Status::Valid) << t.reason;
  ASSERT_TRUE(recheck_witness(s, st.anchor(), to, *t.path).ok);
  ASSERT_GE(t.path->segments.back().pieces.size(), 2u);
  {  // Pieces that do not chain: move one piece's centre line off the path by 10 tube radii.
    WitnessPath w = *t.path;
    auto& tube = w.segments.back().pieces[1].tube;
    for (std::size_t i = 0; i < tube.centre.size(); ++i) tube.centre[i] += 10 * tube.radius[i];
    EXPECT_FALSE(recheck_witness(s, st.anchor(), to, w).ok);
  }
  {  // A gap in s: drop a piece.
    WitnessPath w = *t.path;
    auto& pieces = w.segments.back().pieces;
    pieces.erase(pieces.begin() + 1);
    WitnessCheck c = recheck_witness(s, st.anchor(), to, w);
    EXPECT_FALSE(c.ok);
    EXPECT_NE(c.failure.find("in order"), std::string::npos) << c.failure;
  }
  {  // A different end CF claimed.
    EXPECT_FALSE(recheck_witness(s, st.anchor(), cf(s, "{v2-v1}"), *t.path).ok);
  }
  {  // A tube too thin to hold the path.
    WitnessPath w = *t.path;
    auto& tube = w.segments.back().pieces[0].tube;
    for (auto& r : tube.radius) r /= 1000000;
    EXPECT_FALSE(recheck_witness(s, st.anchor(), to, w).ok);
  }
}

// ---- certified CF-compliant joins between two configurations of one CF
// (DESIGN §6 regions)

TEST(Joins, ALinkTurningAboutACornerGoesTheLongWayRound) {
  // segment_triangle: A = (0,0), (6,0), (2,3); one link of 2.5. {v1-v0}:
  // the link's end p0 at A's corner v1 = (6,0), the link turning about it.
  // The directions of e0 (180 deg) and e1 (143.13 deg) bound the wedge of A
  // at v1; everything else is free, so {v1-v0}'s configurations are one arc
  // of 323 degrees: one region. p1 = (4.5, 2) (126.87 deg) and p1 = (4.5, -2)
  // (233.13 deg) lie on either side of the wedge: the short way between them
  // crosses A, the long way (through 0 deg, right of v1) joins them.
  const Scene s = scene("segment_triangle.json");
  const ContactFormation c = cf(s, "{v1-v0}");
  for (bool exact : {true, false}) {
    const State a = certified(s, c, guess_at("6,0 4.5,2", exact)), b = certified(s, c, guess_at("6,0 4.5,-2", exact));
    const JoinOutcome j = join_representatives(s, a.anchor(), b.anchor());
    ASSERT_TRUE(j.joined) << (exact ? "exact: " : "boxes: ") << j.reason;
    // Every sample keeps p0 at v1; some pass right of it (x > 6): the long way.
    bool right = false;
    for (const auto& q : j.path->samples) {
      EXPECT_NEAR(q[0], 6.0, 1e-9);
      EXPECT_NEAR(q[1], 0.0, 1e-9);
      right = right || q[2] > 6.5;
    }
    EXPECT_TRUE(right);
  }
}

TEST(Joins, TheTwoOrientationsOfALinkThroughACornerAreNotJoined) {
  // {v2-e0}: A's top corner v2 = (2,3) inside the link. The link's line
  // through v2 must stay out of A's wedge at v2, so the link's direction
  // lies in one of two opposite arcs: pointing right (p0 left of v2) or
  // left; turning from one to the other would sweep the link through A. Two
  // regions: no CF-compliant path may join them.
  const Scene s = scene("segment_triangle.json");
  const ContactFormation c = cf(s, "{v2-e0}");
  // p0 = (0.5, 3), p1 = (3, 3): horizontal to the right, v2 at 0.6 of the link;
  // p0 = (3.5, 3), p1 = (1, 3): horizontal to the left.
  const State a = certified(s, c, guess_at("0.5,3 3,3")), b = certified(s, c, guess_at("3.5,3 1,3"));
  const JoinOutcome j = join_representatives(s, a.anchor(), b.anchor());
  EXPECT_FALSE(j.joined) << j.reason;
}

}  // namespace
}  // namespace csgen

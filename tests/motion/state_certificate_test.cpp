// Certified contact states: known answers and soundness.

#include <gtest/gtest.h>

#include "csgen/testing/construct.h"
#include "certify_guess.h"
#include "csgen/kernel/scene_io.h"
#include "csgen/motion/state_certificate.h"

namespace csgen {
namespace {

Scene scene(const std::string& file) { return read_scene_file(std::string(CSGEN_SOURCE_DIR) + "/scenes/" + file); }
ContactFormation cf(const Scene& s, const std::string& text) { return parse_contact_formation(text, s, "", ""); }

using testing::guess_at;

TEST(CertifyState, ThePapersSeedFromItsGuess) {
  const Scene& s = builtin_paper_scene();
  CertifyOptions o;
  o.guess = s.seeds[0].guess;
  CertifyResult r = certify_state(s, cf(s, "{v0-e0, v1-e1, v2-e2}"), o);
  ASSERT_TRUE(r.certified) << r.reason;
  const StateCertificate& c = *r.certificate;
  EXPECT_EQ(c.dimension, 2);  // see constraint_system_test
  // Three v-e contacts through A's irrational-length edges: no exact
  // rational configuration is found, so the certificate is a Krawczyk box.
  EXPECT_EQ(c.kind, StateCertificate::Kind::Box);
  EXPECT_EQ(c.slices.size(), 2u);
  EXPECT_EQ(c.precision_bits, 53);
  EXPECT_GT(c.box_radius(), 0);
  // The box contains the snapped guess: within 0.01 of (3.359, 3.782).
  EXPECT_NEAR(c.vertices_float[0][0], 3.359, 0.01);
  EXPECT_NEAR(c.vertices_float[0][1], 3.782, 0.01);
  // Every predicate was decided: 3 incidences forced zero, the rest strict
  // over the box (pairs whose bounding boxes are apart need no sign at all).
  EXPECT_EQ(c.predicates.undecided, 0u);
  EXPECT_GT(c.predicates.interval, 0u);
  EXPECT_GE(c.predicates.from_equations, 3u);
}

TEST(CertifyState, ThePapersSeedWithoutAGuess) {
  const Scene& s = builtin_paper_scene();
  CertifyOptions o;
  o.seed = 7;
  CertifyResult r = certify_state(s, cf(s, "{v0-e0, v1-e1, v2-e2}"), o);
  ASSERT_TRUE(r.certified) << r.reason;
  EXPECT_EQ(r.certificate->dimension, 2);
  EXPECT_GE(r.candidates_tried, 1);
  // Deterministic for a given seed.
  CertifyResult again = certify_state(s, cf(s, "{v0-e0, v1-e1, v2-e2}"), o);
  EXPECT_EQ(again.candidates_tried, r.candidates_tried);
  EXPECT_EQ(again.certificate->centre, r.certificate->centre);
}

TEST(CertifyState, LongChainSeedsWithoutAGuess) {
  // Issue 12's long chains: two and three PCs held by 5 to 8 links against
  // non-convex gears and combs, no guess. Each contact's random place inside
  // its element and the free tails drawn again keep the candidates from
  // losing a contact or poking a tail into A (before: "the certified
  // configuration has CF {v2-e4}, not {v0-e2, v2-e4}" after 400 tries).
  // Dimension = (n + 2) - independent incidence rows:
  //   gear, 6 links, {v0-e2, v2-e4}: 8 - 2 = 6;
  //   gear, 8 links, {v0-e1, v2-e3, v4-e5}: 10 - 3 = 7;
  //   comb, 5 links, {v3-e1, v6-e2, v7-e4}: 7 - 3 = 4;
  //   comb, 7 links, {e2-e1, v6-e3}: 9 - (2 + 1) = 6 (an e-e holds two rows).
  const std::vector<std::pair<std::string, int>> scenes = {
      {"gear_six_links.json", 6}, {"gear_eight_links.json", 7}, {"comb_five_links.json", 4}, {"comb_seven_links.json", 6}};
  for (const auto& [file, dimension] : scenes) {
    const Scene s = scene(file);
    ASSERT_EQ(s.seeds.size(), 1u);
    ASSERT_FALSE(s.seeds[0].guess) << file;
    const ContactFormation seed = parse_contact_formation(s.seeds[0].pcs, s, "", "");
    for (std::uint64_t rng_seed : {1, 2, 3, 4, 5}) {
      CertifyOptions o;
      o.seed = rng_seed;
      CertifyResult r = certify_state(s, seed, o);
      ASSERT_TRUE(r.certified) << file << " seed " << rng_seed << ": " << r.reason;
      EXPECT_EQ(r.certificate->dimension, dimension) << file;
      EXPECT_LT(r.candidates_tried, o.max_candidates) << file;
    }
  }
}

TEST(CertifyState, SingleVertexVertexContactIsExactRational) {
  // segment_triangle, {v2-v0}: the link's end at the apex (2,3), pointing up
  // and away: rational directions exist, so the certificate is exact.
  Scene s = scene("segment_triangle.json");
  CertifyResult r = certify_state(s, cf(s, "{v2-v0}"), guess_at("2,3 2.3,5.48"));
  ASSERT_TRUE(r.certified) << r.reason;
  EXPECT_EQ(r.certificate->kind, StateCertificate::Kind::Exact);
  EXPECT_EQ(r.certificate->dimension, 1);  // 4 unknowns - (length + 2 pins)
  EXPECT_EQ(r.certificate->exact_vertices[0], (ExactPoint{2, 3}));
  // Checked exactly: the configuration has this CF and is free.
  Configuration cfg = Configuration::from_vertices(s.chain, r.certificate->exact_vertices);
  Classification c = classify_exact(s, cfg);
  EXPECT_EQ(to_string(c.cf), "{v2-v0}");
  EXPECT_TRUE(c.free);
}

TEST(CertifyState, ExactAndBoxCertificatesForTheSameState) {
  // {e0-v0} on segment_triangle: exact when allowed, a box when not.
  Scene s = scene("segment_triangle.json");
  CertifyResult exact = certify_state(s, cf(s, "{e0-v0}"), guess_at("3,0 3.1,-2.4"));
  ASSERT_TRUE(exact.certified);
  EXPECT_EQ(exact.certificate->kind, StateCertificate::Kind::Exact);
  CertifyResult box = certify_state(s, cf(s, "{e0-v0}"), guess_at("3,0 3.1,-2.4", false));
  ASSERT_TRUE(box.certified) << box.reason;
  EXPECT_EQ(box.certificate->kind, StateCertificate::Kind::Box);
  EXPECT_EQ(box.certificate->dimension, 2);  // slide along e0 and turn
}

TEST(CertifyState, NotchSeedAsABoxCertifiesTheJointLimits) {
  // The notch seed as a box: the joint limits [-150, 150] are certified over
  // the box by MPFI atan2 enclosures (the turn is about -106 degrees).
  Scene s = scene("notch_two_links.json");
  CertifyOptions o;
  o.guess = s.seeds[0].guess;
  o.prefer_exact = false;
  CertifyResult r = certify_state(s, cf(s, "{v3-e0, v5-e1}"), o);
  ASSERT_TRUE(r.certified) << r.reason;
  EXPECT_EQ(r.certificate->kind, StateCertificate::Kind::Box);
  EXPECT_EQ(r.certificate->dimension, 2);  // 6 unknowns - (2 lengths + 2 incidences)
  // The joint at the V's reflex tip v4 with link 0 straight up the V and
  // link 1 back up along (-7/25, 24/25): a turn of -163.7 degrees (see
  // topology/classify_test), below the lower limit; small moves do not help.
  CertifyResult t = certify_state(s, cf(s, "{v4-v1}"), guess_at("3,4.5 3,1.5 2.44,3.42"));
  EXPECT_FALSE(t.certified);
  EXPECT_EQ(t.reason, "the certified configuration is not free: joint v1 turns below its lower limit -150 deg");
}

TEST(CertifyState, CornerWrapIsRigidAndCertifies) {
  Scene sq = testing::make_scene({{0, 0}, {2, 0}, {2, 2}, {0, 2}}, {Rational(1), Rational(1)});
  CertifyResult r = certify_state(sq, cf(sq, "{e0-e0, e1-e1, v1-v1}"), guess_at("1.1,0.01 2,0 2.01,0.9", false));
  ASSERT_TRUE(r.certified) << r.reason;
  EXPECT_EQ(r.certificate->dimension, 0);
  EXPECT_TRUE(r.certificate->slices.empty());
}

TEST(CertifySoundness, ABoxThatMissesTheZeroIsRejected) {
  const Scene& s = builtin_paper_scene();
  const ContactFormation seed = cf(s, "{v0-e0, v1-e1, v2-e2}");
  CertifyOptions o;
  o.guess = s.seeds[0].guess;
  CertifyResult r = certify_state(s, seed, o);
  ASSERT_TRUE(r.certified);
  const StateCertificate& c = *r.certificate;
  ConstraintSystem sys(s, seed);
  SquareSystem square = make_square(sys, c.slices);
  EXPECT_TRUE(krawczyk_test_double(square, c.box, c.centre, c.preconditioner).passed);
  // Its preconditioner is the float inverse's doubles only (each double is
  // its entry's exact value: the run keeps every state's certificate, and
  // n^2 rationals were most of one); the MPFI test reads them exactly and
  // decides as with the rationals filled in.
  EXPECT_TRUE(c.preconditioner.a.empty());
  ASSERT_EQ(c.preconditioner.doubles.size(), square.size() * square.size());
  RationalMatrix with_rationals = c.preconditioner;
  for (double y : c.preconditioner.doubles) with_rationals.a.push_back(Rational(y));
  EXPECT_TRUE(krawczyk_test_mpfi(square, c.box, c.centre, c.preconditioner, 128).passed);
  EXPECT_TRUE(krawczyk_test_mpfi(square, c.box, c.centre, with_rationals, 128).passed);
  EXPECT_EQ(c.preconditioner.at(0, 1), with_rationals.a[1]);
  // Shift the box by three radii in x0: it no longer contains the zero.
  Box shifted = c.box;
  Rational shift = 3 * c.box.max_radius();
  shifted.lo[0] += shift;
  shifted.hi[0] += shift;
  std::vector<Rational> centre = shifted.midpoint();
  EXPECT_FALSE(krawczyk_test_double(square, shifted, centre, c.preconditioner).passed);
  EXPECT_FALSE(krawczyk_test_mpfi(square, shifted, centre, c.preconditioner, 256).passed);
  // Shrink the box below the solution's distance from the centre.
  Box tiny;
  std::vector<Rational> off = c.centre;
  off[0] += c.box.max_radius() / 2;  // the zero is near the old centre
  for (const auto& v : off) {
    tiny.lo.push_back(v - c.box.max_radius() / 1000);
    tiny.hi.push_back(v + c.box.max_radius() / 1000);
  }
  EXPECT_FALSE(krawczyk_test_double(square, tiny, off, c.preconditioner).passed);
}

TEST(CertifySoundness, ACfWhoseSolutionsPenetrateIsNotCertifiedAndSaysWhy) {
  // segment_triangle {e0-v0, e1-v1}: p0 on e0 (y = 0) and p1 on e1 at distance
  // 2.5. Both ends must lie on the edges themselves (else they do not touch),
  // and then the link is a chord across the corner v1: inside A. From the guess
  // p0 = (5,0), p1 = (3.42, 1.936) (on e1, |p1 - p0| = 2.5).
  Scene s = scene("segment_triangle.json");
  CertifyResult r = certify_state(s, cf(s, "{e0-v0, e1-v1}"), guess_at("5,0 3.42,1.936"));
  EXPECT_FALSE(r.certified);
  EXPECT_NE(r.reason.find("not free"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("link e0"), std::string::npos) << r.reason;
}

// A pocket whose walls lean outwards: (0,0) (10,0) (10,5) (6,5) (7,2) (3,2)
// (4,5) (0,5). Chain vertex v0 at A's v3 = (6,5), v1 on the pocket's floor e4
// (y = 2, from x = 7 to 3), one link of length 3 + 10^-24: the circle of radius
// 3 + 10^-24 about (6,5) meets y = 2 at x = 6 +- sqrt(6e-24 + 1e-48) = 6 +- 2.45e-12,
// two zeros so close that the Jacobian (d/dx1 = 2 (x1 - 6)) is nearly singular.
Scene pocket_scene() {
  Rational len = Rational(3) + Rational(1, mpz_class("1000000000000000000000000"));
  return testing::make_scene({{0, 0}, {10, 0}, {10, 5}, {6, 5}, {7, 2}, {3, 2}, {4, 5}, {0, 5}}, {len});
}

TEST(CertifySoundness, NearSingularSystemEscalatesToMpfi) {
  Scene s = pocket_scene();
  CertifyResult r = certify_state(s, cf(s, "{v3-v0, e4-v1}"), guess_at("6,5 6.000001,2", false));
  ASSERT_TRUE(r.certified) << r.reason;
  const StateCertificate& c = *r.certificate;
  EXPECT_EQ(c.dimension, 0);
  EXPECT_GE(c.precision_bits, 128);  // double intervals cannot separate the two zeros
  EXPECT_LT(c.box_radius(), 2.45e-12);
  EXPECT_NEAR(c.vertices_float[1][0], 6 + 2.449e-12, 1e-15);
}

TEST(CertifySoundness, ExactlySingularFailsHonestly) {
  // From exactly between the two zeros the Jacobian is singular everywhere Newton looks.
  Scene s = pocket_scene();
  CertifyResult r = certify_state(s, cf(s, "{v3-v0, e4-v1}"), guess_at("6,5 6,2", false));
  EXPECT_FALSE(r.certified);
  EXPECT_NE(r.reason.find("singular"), std::string::npos) << r.reason;
}

TEST(CertifySoundness, OverDeterminedAndContradictoryCfsAreReported) {
  const Scene& s = builtin_paper_scene();
  CertifyResult r = certify_state(s, cf(s, "{v0-v1, v1-v1}"));
  EXPECT_FALSE(r.certified);
  EXPECT_NE(r.reason.find("contradict"), std::string::npos) << r.reason;
  // {v0-v0, v1-v1}: link 0 would join A's v0 and v1, 3.6 apart, but has length 4.8.
  CertifyResult t = certify_state(s, cf(s, "{v0-v0, v1-v1}"));
  EXPECT_FALSE(t.certified);
}

TEST(ApproximateRational, ContinuedFractions) {
  EXPECT_EQ(approximate_rational(0.75, 1e-9), ratio(3, 4));
  EXPECT_EQ(approximate_rational(3.14159265358979, 2e-3), ratio(22, 7));
  EXPECT_EQ(approximate_rational(-0.5, 1e-12), ratio(-1, 2));
}

}  // namespace
}  // namespace csgen

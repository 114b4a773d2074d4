// Property tests of state certificates over configurations built by construction.

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "csgen/testing/construct.h"
#include "csgen/motion/box_classification.h"
#include "csgen/motion/state_certificate.h"

namespace csgen {
namespace {

std::vector<double> float_view(const std::vector<ExactPoint>& vs) {
  std::vector<double> q;
  for (const auto& p : vs) {
    q.push_back(to_double(p.x));
    q.push_back(to_double(p.y));
  }
  return q;
}

RC_GTEST_PROP(StateCertificates, MpfiNewtonFromTheBoxCentreConvergesInsideTheBox, ()) {
  const auto recipe = *rc::gen::container<std::vector<int>>(rc::gen::inRange(0, 1000));
  const testing::Constructed c = testing::build_from_recipe(recipe);
  const Classification cl = classify_exact(c.scene, Configuration::from_vertices(c.scene.chain, c.vertices));
  if (!cl.free || cl.cf.empty()) return;
  const ConstraintSystem sys(c.scene, cl.cf);
  RC_CLASSIFY(sys.dimension() < 0, "over-determined by coincidence");
  if (sys.dimension() < 0) return;
  // The exact configuration, rounded to doubles, is the guess; certify a box.
  const CertifyResult r = certify_near(c.scene, sys, float_view(c.vertices), /*prefer_exact=*/false, 256);
  RC_CLASSIFY(r.certified, "certified");
  if (!r.certified) {
    RC_TAG(r.reason.substr(0, 60));
    return;
  }
  const StateCertificate& cert = *r.certificate;
  const SquareSystem square = make_square(sys, cert.slices);
  auto hp = refine_centre_mpfi(square, cert.centre, 256);
  RC_ASSERT(hp.has_value());
  RC_ASSERT(cert.box.contains(hp->centre));
  // An exact rational point found near the certified one has the claimed CF.
  if (auto exact = find_exact_configuration(c.scene, cl.cf, float_view(c.vertices))) {
    const Classification e = classify_exact(c.scene, *exact);
    RC_ASSERT(e.cf == cl.cf);
    RC_ASSERT(e.free);
  }
}

// The search's check of a float configuration (classify_near_point: a box
// of radius 1e-10 * scale around it, with the CF's forced facts) is sound:
// the exact configuration the doubles round lies in that box (rounding
// moves it by about 1e-16 * scale) and satisfies its own CF's equations, so
// wherever the box source decides, it must say what the exact
// classification says there: the same CF and the same freeness. Touching
// pairs are the constructions' point (vertices on edges, at corners,
// straight joints), so a bounding-box filter that called a touching pair
// apart, or a pinned point read from the wrong slot, drops a contact here.
RC_GTEST_PROP(BoxClassification, NearPointAgreesWithTheExactClassificationWhereDecided, ()) {
  const auto recipe = *rc::gen::container<std::vector<int>>(rc::gen::inRange(0, 1000));
  const testing::Constructed c = testing::build_from_recipe(recipe);
  const Classification exact = classify_exact(c.scene, Configuration::from_vertices(c.scene.chain, c.vertices));
  const IncidenceStructure inc(c.scene, exact.cf);
  const std::vector<double> q = float_view(c.vertices);
  double scale = 1;
  for (double v : q) scale = std::max(scale, std::fabs(v));
  const Classification near = classify_near_point(c.scene, inc, q, 1e-10 * scale);
  RC_CLASSIFY(near.decided, "decided");
  RC_CLASSIFY(!exact.cf.empty(), "in contact");
  if (!near.decided) return;
  RC_ASSERT(near.cf == exact.cf);
  RC_ASSERT(near.free == exact.free);
  // Its touching pairs are certain ones; a pair it leaves undecided must be
  // covered by a certain line contact (so the CF cannot depend on it).
  for (const auto& pc : near.touching) RC_ASSERT(std::binary_search(exact.touching.begin(), exact.touching.end(), pc));
}

}  // namespace
}  // namespace csgen

namespace csgen {
namespace {

TEST(StateCertificates, NearlyAllFreeConstructedConfigurationsCertify) {
  // Over a fixed sample of constructed free configurations, certification
  // from the configuration itself succeeds except where the construction made
  // a metric coincidence the CF's incidences do not force (a link exactly as
  // long as the edge it spans from a pinned vertex puts its other end exactly
  // at A's other vertex: a covered v-v pair that no box can separate), or a
  // singular point of the CF's equations (a tangency the construction hit).
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> d(0, 999);
  int tried = 0, certified = 0, coincidences = 0, singular = 0;
  for (int it = 0; it < 1500; ++it) {
    std::vector<int> recipe(24);
    for (auto& v : recipe) v = d(rng);
    const testing::Constructed c = testing::build_from_recipe(recipe);
    const Classification cl = classify_exact(c.scene, Configuration::from_vertices(c.scene.chain, c.vertices));
    if (!cl.free || cl.cf.empty()) continue;
    const ConstraintSystem sys(c.scene, cl.cf);
    if (sys.dimension() < 0) continue;
    ++tried;
    const CertifyResult r = certify_near(c.scene, sys, float_view(c.vertices), false, 256);
    if (r.certified) ++certified;
    else if (r.reason.find("do not force it") != std::string::npos) ++coincidences;
    else if (r.reason.find("singular") != std::string::npos) ++singular;
    else ADD_FAILURE() << r.reason << " | " << c.recipe << " | " << format_vertex_list(c.vertices);
  }
  std::cout << "  certified " << certified << " of " << tried << ", metric coincidences " << coincidences
            << ", singular " << singular << "\n";
  EXPECT_GE(tried, 500);
  EXPECT_GE(certified, tried * 95 / 100);
}

}  // namespace
}  // namespace csgen

// "My float classifier agrees with csgen's exact one wherever every
// predicate is farther than 1e-9 from zero, and says 'uncertain' elsewhere."
//
// float_classify is the kind of code this checks: a chain against a
// polygon in doubles. It evaluates distances (chain vertex to A's vertices
// and edges, A's vertex to links) and orientations (for crossings and
// inside tests); when any is within kBand of zero it says "uncertain";
// otherwise it reports the touching pairs (distance below its tolerance)
// and whether the chain penetrates A or itself. The property is checked
// at configurations near every kind of contact (csgen::testing), where
// float code goes wrong: csgen classifies the same doubles exactly.

#include <csgen/csgen.h>
#include <csgen/testing/generators.h>
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <optional>
#include <set>
#include <string>

namespace {

constexpr double kBand = 1e-9;

using P = std::array<double, 2>;

struct FloatResult {
  std::set<std::string> cf;  // PC names, csgen's notation
  bool free = true;
};

double cross(P o, P a, P b) { return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]); }
double distance(P a, P b) { return std::hypot(a[0] - b[0], a[1] - b[1]); }
// Distance from p to the closed segment ab, and whether the foot is inside it.
double distance_to_segment(P p, P a, P b, bool* inside) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double t = ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy);
  *inside = t > 0 && t < 1;
  const double u = std::min(1.0, std::max(0.0, t));
  return std::hypot(p[0] - a[0] - u * dx, p[1] - a[1] - u * dy);
}

// nullopt: uncertain.
std::optional<FloatResult> float_classify(const std::vector<P>& a, const std::vector<P>& b, double touch) {
  FloatResult r;
  bool uncertain = false;
  auto check = [&](double predicate) {
    uncertain = uncertain || std::fabs(predicate) < kBand;
    return predicate;
  };
  const std::size_t m = a.size(), n = b.size() - 1;
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = 0; j <= n; ++j) {
      if (check(distance(a[i], b[j])) < touch) r.cf.insert("v" + std::to_string(i) + "-v" + std::to_string(j));
      bool in = false;
      if (check(distance_to_segment(b[j], a[i], a[(i + 1) % m], &in)) < touch && in)
        r.cf.insert("e" + std::to_string(i) + "-v" + std::to_string(j));
    }
    for (std::size_t k = 0; k < n; ++k) {
      bool in = false;
      if (check(distance_to_segment(a[i], b[k], b[k + 1], &in)) < touch && in)
        r.cf.insert("v" + std::to_string(i) + "-e" + std::to_string(k));
    }
  }
  // Penetration: a link properly crossing an edge, or a chain vertex inside A.
  auto properly_cross = [&](P p, P q, P s, P t) {
    const double o1 = check(cross(p, q, s)), o2 = check(cross(p, q, t)), o3 = check(cross(s, t, p)), o4 = check(cross(s, t, q));
    return o1 * o2 < 0 && o3 * o4 < 0;
  };
  double area = 0;
  for (std::size_t i = 0; i < m; ++i) area += cross({0, 0}, a[i], a[(i + 1) % m]);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t i = 0; i < m; ++i) r.free = r.free && !properly_cross(b[k], b[k + 1], a[i], a[(i + 1) % m]);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t l = k + 2; l < n; ++l) r.free = r.free && !properly_cross(b[k], b[k + 1], b[l], b[l + 1]);
  for (const P& p : b) {  // crossing number, the ray to +x
    bool in = false;
    for (std::size_t i = 0; i < m; ++i) {
      const P s = a[i], t = a[(i + 1) % m];
      if ((s[1] > p[1]) != (t[1] > p[1]) && check(cross(s, t, p)) * (t[1] - s[1]) > 0) in = !in;
    }
    r.free = r.free && !in;
  }
  (void)area;
  if (uncertain) return std::nullopt;
  return r;
}

std::vector<P> polygon_of(const csgen::Scene& s) {
  std::vector<P> a;
  for (const auto& v : s.polygon.vertices()) a.push_back({csgen::to_double(v.x), csgen::to_double(v.y)});
  return a;
}

// The property, for a classifier with touching tolerance `touch`.
void check_property(double touch) {
  const csgen::Scene scene = *rc::gen::arbitrary<csgen::Scene>();
  const auto kind = *rc::gen::element(csgen::testing::ContactKind::VertexOnEdge, csgen::testing::ContactKind::VertexOfAOnLink,
                                      csgen::testing::ContactKind::VertexAtVertex);
  const auto c = *csgen::testing::near_contact(scene, kind, 1e-7);
  const std::optional<FloatResult> f = float_classify(polygon_of(scene), c.vertices, touch);
  RC_CLASSIFY(!f, "uncertain");
  if (!f) return;
  std::vector<csgen::ExactPoint> exact;  // the same doubles, exactly
  for (const auto& p : c.vertices) exact.push_back({csgen::rational_from_double(p[0]), csgen::rational_from_double(p[1])});
  const csgen::ClassifyReport e = csgen::classify_configuration(scene, exact, /*check_lengths=*/false);
  std::set<std::string> exact_cf;
  for (const auto& pc : e.cf) exact_cf.insert(csgen::to_string(pc));
  RC_ASSERT(f->cf == exact_cf);
  RC_ASSERT(f->free == e.free);
}

RC_GTEST_PROP(FloatClassifier, AgreesWithCsgenWhereverItIsCertain, ()) { check_property(kBand); }

// A touching tolerance larger than the band (the classic bug): a contact
// 1e-8 away is "touching" for the float code, not for csgen. RapidCheck
// finds such a configuration; here its failure is the expected outcome.
TEST(FloatClassifier, ATouchingToleranceWiderThanTheBandIsCaught) {
  const auto result = rc::check("tolerance 1e-6", [] { check_property(1e-6); });
  EXPECT_FALSE(result) << "the planted bug was not found";
}

}  // namespace

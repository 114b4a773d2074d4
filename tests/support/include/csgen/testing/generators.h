#pragma once
// RapidCheck generators for property tests against csgen (csgen::testing):
// scenes of a polygon family moved by rational rigid motions, exact free
// configurations with a chosen kind of contact (built by construction, so
// they touch exactly), and floating-point configurations near such a
// contact (rounded and moved by at most a given offset: what float code
// meets in practice). Recipes are lists of small integers, so a failing
// case shrinks to a short one.
//
//   RC_GTEST_PROP(MyClassifier, AgreesWithCsgen, ()) {
//     const csgen::Scene scene = *rc::gen::arbitrary<csgen::Scene>();
//     const auto c = *csgen::testing::near_contact(scene, csgen::testing::ContactKind::VertexAtVertex);
//     ...
//   }

#include <rapidcheck.h>

#include <array>
#include <iosfwd>
#include <string>
#include <vector>

#include "csgen/testing/construct.h"

namespace csgen::testing {

// A polygon of base_polygon's family under a rational rigid motion, with a
// chain of 1..max_links links of rational lengths in [1/2, 4].
rc::Gen<Scene> scenes(int max_links = 3);

enum class ContactKind {
  Any,
  VertexOnEdge,     // e-v: a chain vertex in an edge of A
  VertexOfAOnLink,  // v-e: a vertex of A in a link
  VertexAtVertex,   // v-v
  LinkAlongEdge,    // e-e
};
std::string to_string(ContactKind k);

struct ExactConfiguration {
  std::vector<ExactPoint> vertices;  // chain vertices p0..pn, exact link lengths
  std::string how;                   // the recipe, for failure messages
};
// A free configuration of the scene's chain whose exact CF has a PC of the
// kind (classified exactly).
rc::Gen<ExactConfiguration> configurations(const Scene& scene, ContactKind kind = ContactKind::Any);

struct FloatConfiguration {
  std::vector<std::array<double, 2>> vertices;  // as float code sees it
  ExactConfiguration origin;                    // the exact contact it was made from
  double offset = 0;                            // the largest coordinate move
};
// An exact configuration of the kind, rounded to doubles, each coordinate
// then moved by at most max_offset (0: just rounded).
rc::Gen<FloatConfiguration> near_contact(const Scene& scene, ContactKind kind = ContactKind::Any,
                                         double max_offset = 1e-7);

// How RapidCheck prints them in a failure report.
void showValue(const ContactKind& k, std::ostream& os);
void showValue(const ExactConfiguration& c, std::ostream& os);
void showValue(const FloatConfiguration& c, std::ostream& os);

}  // namespace csgen::testing

namespace csgen {
void showValue(const Scene& s, std::ostream& os);
}  // namespace csgen

namespace rc {
template <>
struct Arbitrary<csgen::Scene> {
  static Gen<csgen::Scene> arbitrary() { return csgen::testing::scenes(); }
};
}  // namespace rc

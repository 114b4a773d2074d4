#include "csgen/testing/generators.h"

#include <cmath>
#include <cstdio>
#include <ostream>

#include "csgen/topology/classify.h"

namespace csgen::testing {

std::string to_string(ContactKind k) {
  switch (k) {
    case ContactKind::Any: return "any";
    case ContactKind::VertexOnEdge: return "e-v";
    case ContactKind::VertexOfAOnLink: return "v-e";
    case ContactKind::VertexAtVertex: return "v-v";
    case ContactKind::LinkAlongEdge: return "e-e";
  }
  return "?";
}

rc::Gen<Scene> scenes(int max_links) {
  return rc::gen::exec([max_links]() -> Scene {
    const int which = *rc::gen::inRange(0, base_polygon_count());
    const RigidMotion g{ratio(*rc::gen::inRange(-20, 21), *rc::gen::inRange(1, 12)),
                        {ratio(*rc::gen::inRange(-50, 50), 7), ratio(*rc::gen::inRange(-50, 50), 3)}};
    const int links = *rc::gen::inRange(1, max_links + 1);
    std::vector<Rational> lengths;
    for (int k = 0; k < links; ++k) lengths.push_back(ratio(*rc::gen::inRange(2, 17), 4));
    return make_scene(testing::apply(g, base_polygon(which)), lengths);
  });
}

namespace {

bool has_kind(const ContactFormation& cf, ContactKind kind) {
  if (kind == ContactKind::Any) return !cf.empty();
  for (const auto& pc : cf) {
    const PrincipalContact::Type t = pc.type();
    if ((kind == ContactKind::VertexOnEdge && t == PrincipalContact::Type::EV) ||
        (kind == ContactKind::VertexOfAOnLink && t == PrincipalContact::Type::VE) ||
        (kind == ContactKind::VertexAtVertex && t == PrincipalContact::Type::VV) ||
        (kind == ContactKind::LinkAlongEdge && t == PrincipalContact::Type::EE))
      return true;
  }
  return false;
}

}  // namespace

rc::Gen<ExactConfiguration> configurations(const Scene& scene, ContactKind kind) {
  auto built = rc::gen::map(rc::gen::container<std::vector<int>>(24, rc::gen::inRange(0, 1000)), [scene](const std::vector<int>& recipe) {
    ExactConfiguration c;
    if (auto v = construct_on(scene, recipe, &c.how)) c.vertices = std::move(*v);
    return c;
  });
  return rc::gen::suchThat(std::move(built), [scene, kind](const ExactConfiguration& c) {
    if (c.vertices.empty()) return false;
    const Classification cl = classify_exact(scene, Configuration::from_vertices(scene.chain, c.vertices));
    return cl.free && has_kind(cl.cf, kind);
  });
}

rc::Gen<FloatConfiguration> near_contact(const Scene& scene, ContactKind kind, double max_offset) {
  return rc::gen::exec([scene, kind, max_offset]() -> FloatConfiguration {
    FloatConfiguration f;
    f.origin = *configurations(scene, kind);
    for (const auto& p : f.origin.vertices) {
      std::array<double, 2> q{to_double(p.x), to_double(p.y)};
      for (double& c : q) {
        const double move = max_offset * double(*rc::gen::inRange(-1000, 1001)) / 1000.0;
        c += move;
        f.offset = std::max(f.offset, std::fabs(move));
      }
      f.vertices.push_back(q);
    }
    return f;
  });
}

void showValue(const ContactKind& k, std::ostream& os) { os << to_string(k); }

void showValue(const ExactConfiguration& c, std::ostream& os) {
  os << format_vertex_list(c.vertices) << " (" << c.how << ")";
}

void showValue(const FloatConfiguration& c, std::ostream& os) {
  char buf[64];
  for (std::size_t k = 0; k < c.vertices.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%s%.17g,%.17g", k ? " " : "", c.vertices[k][0], c.vertices[k][1]);
    os << buf;
  }
  os << " (moved by at most " << c.offset << " from " << format_vertex_list(c.origin.vertices) << ")";
}

}  // namespace csgen::testing

namespace csgen {
void showValue(const Scene& s, std::ostream& os) {
  os << "A " << format_vertex_list(s.polygon.vertices()) << "; links";
  for (const auto& l : s.chain.lengths()) os << " " << to_exact_string(l);
}
}  // namespace csgen

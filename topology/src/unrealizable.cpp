#include "csgen/topology/unrealizable.h"

namespace csgen {
namespace {

using Type = PrincipalContact::Type;

std::size_t idx(const Element& e) { return static_cast<std::size_t>(e.index); }

std::string vertex_name(std::size_t i) { return "v" + std::to_string(i); }
std::string edge_name(std::size_t i) { return "e" + std::to_string(i); }

}  // namespace

std::optional<std::string> vertex_of_an_edge_inside_a_link_on_its_line(const RuleContext& ctx,
                                                                       const ContactFormation& cf) {
  const Polygon& poly = ctx.polygon();
  for (const auto& inside : cf) {
    if (inside.type() != Type::VE) continue;
    const std::size_t a = idx(inside.a), k = idx(inside.b);
    for (const std::size_t edge : {a, poly.prev(a)}) {
      const std::size_t b = edge == a ? poly.next(a) : edge;  // the edge's other end
      std::optional<PrincipalContact> holder;
      for (const auto& pc : cf) {
        const bool line_contact = pc.type() == Type::EE && idx(pc.a) == edge && idx(pc.b) + 1 >= k && idx(pc.b) <= k + 1;
        const bool end_at_b = pc.type() == Type::VV && idx(pc.a) == b && (idx(pc.b) == k || idx(pc.b) == k + 1);
        const bool b_inside = pc.type() == Type::VE && idx(pc.a) == b && idx(pc.b) == k;
        if (line_contact || end_at_b || b_inside) holder = pc;
      }
      if (!holder) continue;
      const PrincipalContact line{Element::edge(int(edge)), Element::edge(int(k))};
      return to_string(inside) + " with " + to_string(*holder) + " puts link " + edge_name(k) + " on " +
             edge_name(edge) + "'s line across A's " + vertex_name(a) + ": " + to_string(line) + " touches" +
             (poly.vertex_convex(a) ? " and would be a PC covering " + to_string(inside)
                                    : ", and the link runs into A past the reflex vertex");
    }
  }
  return std::nullopt;
}

std::optional<std::string> links_along_two_edges_without_their_corner(const RuleContext& ctx,
                                                                       const ContactFormation& cf) {
  const Polygon& poly = ctx.polygon();
  for (const auto& first : cf) {
    if (first.type() != Type::EE) continue;
    for (const auto& second : cf) {
      if (second.type() != Type::EE || idx(second.b) != idx(first.b) + 1) continue;
      const std::size_t e = idx(first.a), l = idx(second.a);
      if (e == l) continue;
      std::size_t corner;
      if (poly.next(e) == l) corner = l;       // e ends where l starts
      else if (poly.next(l) == e) corner = e;  // l ends where e starts
      else continue;
      const std::size_t joint = idx(second.b);
      const PrincipalContact at_corner{Element::vertex(int(corner)), Element::vertex(int(joint))};
      if (cf.contains(at_corner)) continue;
      return to_string(first) + " and " + to_string(second) + " put joint " + vertex_name(joint) + " at A's corner " +
             vertex_name(corner) + (poly.vertex_convex(corner) ? ", where it is concave" : ", a reflex vertex") + ": " +
             to_string(at_corner) + " would be a PC";
    }
  }
  return std::nullopt;
}

std::optional<std::string> unrealizable(const RuleContext& ctx, const ContactFormation& cf) {
  if (auto why = vertex_of_an_edge_inside_a_link_on_its_line(ctx, cf)) return why;
  return links_along_two_edges_without_their_corner(ctx, cf);
}

}  // namespace csgen

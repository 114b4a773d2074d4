#include "csgen/topology/unrealizable.h"

#include <algorithm>
#include <cmath>
#include <vector>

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

namespace {

// A PC of the CF that puts chain vertex v on edge `edge`'s line, and the end
// of the edge it puts v at (v-v), or -1 (on the line elsewhere).
struct OnLine {
  PrincipalContact by;
  long at_end;
};

// What holds chain vertex v on the line of A's edge `edge`; `neighbour` is the
// link next to v on the far side of the link in question (v's other link),
// or -1 when v is an end of the chain on that side.
std::vector<OnLine> holders_on_line(const Polygon& poly, const ContactFormation& cf, std::size_t edge, int v,
                                    int neighbour) {
  std::vector<OnLine> out;
  const PrincipalContact line{Element::edge(int(edge)), Element::edge(neighbour)};
  if (neighbour >= 0 && cf.contains(line)) out.push_back({line, -1});
  const PrincipalContact inside{Element::edge(int(edge)), Element::vertex(v)};
  if (cf.contains(inside)) out.push_back({inside, -1});
  for (const std::size_t end : {edge, poly.next(edge)}) {
    const PrincipalContact at{Element::vertex(int(end)), Element::vertex(v)};
    if (cf.contains(at)) out.push_back({at, long(end)});
  }
  return out;
}

}  // namespace

std::optional<std::string> link_between_two_points_of_an_edge_line(const RuleContext& ctx,
                                                                    const ContactFormation& cf) {
  const Polygon& poly = ctx.polygon();
  const int links = int(ctx.chain().links());
  for (std::size_t edge = 0; edge < poly.size(); ++edge) {
    for (int k = 0; k < links; ++k) {
      const PrincipalContact missing{Element::edge(int(edge)), Element::edge(k)};
      if (cf.contains(missing)) continue;
      const std::vector<OnLine> low = holders_on_line(poly, cf, edge, k, k - 1);
      const std::vector<OnLine> high = holders_on_line(poly, cf, edge, k + 1, k + 1 < links ? k + 1 : -1);
      for (const OnLine& l : low) {
        for (const OnLine& h : high) {
          if (l.at_end >= 0 && l.at_end == h.at_end) continue;  // one point for both ends: no such configuration
          return to_string(l.by) + " and " + to_string(h.by) + " put both ends of link " + edge_name(std::size_t(k)) +
                 " on " + edge_name(edge) + "'s line, overlapping " + edge_name(edge) + ": " + to_string(missing) +
                 " would be a PC";
        }
      }
    }
  }
  return std::nullopt;
}

namespace {

// |p - (closed segment a b)|^2 and |p - (line a b)|^2, exactly.
Rational squared_distance_to_line(const ExactPoint& p, const ExactPoint& a, const ExactPoint& b) {
  const Rational c = orientation_det(a, b, p);
  return c * c / squared_distance(a, b);
}
Rational squared_distance_to_segment(const ExactPoint& p, const ExactPoint& a, const ExactPoint& b) {
  const Rational len2 = squared_distance(a, b);
  const Rational t = ((p.x - a.x) * (b.x - a.x) + (p.y - a.y) * (b.y - a.y)) / len2;
  if (sgn(t) <= 0) return squared_distance(p, a);
  if (t >= Rational(1)) return squared_distance(p, b);
  return squared_distance_to_line(p, a, b);
}

// The sum of the lengths of links lo .. hi - 1.
Rational chain_length(const Chain& chain, std::size_t lo, std::size_t hi) {
  Rational r(0);
  for (std::size_t m = lo; m < hi; ++m) r += chain.length(m);
  return r;
}
// How far chain vertex j reaches: to vertex k, and to any point of link k.
Rational reach_to_vertex(const Chain& chain, std::size_t j, std::size_t k) {
  return chain_length(chain, std::min(j, k), std::max(j, k));
}
Rational reach_to_link(const Chain& chain, std::size_t j, std::size_t k) {
  return j <= k ? chain_length(chain, j, k + 1) : chain_length(chain, k, j);
}

}  // namespace

std::optional<std::string> pinned_vertex_out_of_reach(const RuleContext& ctx, const ContactFormation& cf) {
  const Polygon& poly = ctx.polygon();
  const Chain& chain = ctx.chain();
  for (const auto& pin : cf) {
    if (pin.type() != Type::VV) continue;
    const ExactPoint& p = poly.vertex(idx(pin.a));
    const std::size_t j = idx(pin.b);
    std::optional<std::string> why;
    // `what` needs a point at squared distance d2 from p within `reach` of vj.
    auto check = [&](const PrincipalContact& other, const std::string& what, const Rational& d2, const Rational& reach) {
      if (why || d2 <= reach * reach) return;
      why = to_string(pin) + " holds " + vertex_name(j) + " at A's " + vertex_name(idx(pin.a)) + ", and " +
            to_string(other) + " needs " + what + " " + std::to_string(std::sqrt(to_double(d2))) +
            " from there, beyond the chain's reach of " + std::to_string(to_double(reach));
    };
    for (const auto& pc : cf) {
      if (pc == pin) continue;
      const std::size_t a = idx(pc.a), b = idx(pc.b);
      switch (pc.type()) {
        case Type::VV:
          check(pc, vertex_name(b), squared_distance(p, poly.vertex(a)), reach_to_vertex(chain, j, b));
          break;
        case Type::EV:
          check(pc, vertex_name(b), squared_distance_to_segment(p, poly.vertex(a), poly.vertex(a + 1)),
                reach_to_vertex(chain, j, b));
          break;
        case Type::VE:
          check(pc, "a point of link " + edge_name(b), squared_distance(p, poly.vertex(a)), reach_to_link(chain, j, b));
          break;
        case Type::EE: {
          const Rational line = squared_distance_to_line(p, poly.vertex(a), poly.vertex(a + 1));
          check(pc, vertex_name(b), line, reach_to_vertex(chain, j, b));
          check(pc, vertex_name(b + 1), line, reach_to_vertex(chain, j, b + 1));
          check(pc, "a point of link " + edge_name(b), squared_distance_to_segment(p, poly.vertex(a), poly.vertex(a + 1)),
                reach_to_link(chain, j, b));
          break;
        }
      }
      if (why) return why;
    }
  }
  return std::nullopt;
}

std::optional<std::string> line_contact_with_its_links_end_inside_the_edge(const RuleContext&,
                                                                            const ContactFormation& cf) {
  for (const auto& line : cf) {
    if (line.type() != Type::EE) continue;
    for (const int end : {line.b.index, line.b.index + 1}) {
      const PrincipalContact inside{line.a, Element::vertex(end)};
      if (cf.contains(inside))
        return to_string(line) + " covers " + to_string(inside) + " (a convex end of the link, or the next link runs into A)";
    }
  }
  return std::nullopt;
}

std::optional<std::string> unrealizable(const RuleContext& ctx, const ContactFormation& cf) {
  if (auto why = vertex_of_an_edge_inside_a_link_on_its_line(ctx, cf)) return why;
  if (auto why = links_along_two_edges_without_their_corner(ctx, cf)) return why;
  if (auto why = link_between_two_points_of_an_edge_line(ctx, cf)) return why;
  if (auto why = line_contact_with_its_links_end_inside_the_edge(ctx, cf)) return why;
  return pinned_vertex_out_of_reach(ctx, cf);
}

}  // namespace csgen

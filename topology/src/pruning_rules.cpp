#include "csgen/topology/pruning_rules.h"

#include <cstdlib>

namespace csgen {
namespace {

using Type = PrincipalContact::Type;

std::size_t idx(const Element& e) { return static_cast<std::size_t>(e.index); }

// Calls f(p, q) for every unordered pair of distinct PCs; true if any call is.
template <class F>
bool any_pair(const ContactFormation& cf, F&& f) {
  const auto& pcs = cf.pcs();
  for (std::size_t i = 0; i < pcs.size(); ++i)
    for (std::size_t j = i + 1; j < pcs.size(); ++j)
      if (f(pcs[i], pcs[j]) || f(pcs[j], pcs[i])) return true;
  return false;
}

// The A vertices vi and vl are the two ends of one edge of A.
bool polygon_vertices_share_edge(const Polygon& poly, std::size_t i, std::size_t l) {
  return i != l && (poly.next(i) == l || poly.next(l) == i);
}

// The index of the A edge bounded by vertices vi and vl (they share one).
std::size_t polygon_edge_between(const Polygon& poly, std::size_t i, std::size_t l) {
  return poly.next(i) == l ? i : l;
}

// B element y belongs to the closed link ek (ek itself or one of its ends).
bool in_closed_link(const Element& y, std::size_t k) {
  return y.is_edge() ? idx(y) == k : (idx(y) == k || idx(y) == k + 1);
}

// A element x belongs to the closed edge ei of A.
bool in_closed_edge(const Polygon& poly, const Element& x, std::size_t i) {
  return x.is_edge() ? idx(x) == i : (idx(x) == i || idx(x) == poly.next(i));
}

bool edges_of_polygon_adjacent(const Polygon& poly, std::size_t i1, std::size_t i2) {
  return i1 != i2 && (poly.next(i1) == i2 || poly.next(i2) == i1);
}

}  // namespace

bool rule1_vertex_contacts_two_elements(const RuleContext&, const ContactFormation& cf) {
  return any_pair(cf, [](const PrincipalContact& p, const PrincipalContact& q) {
    if (p.a.is_vertex() && p.a == q.a && p.b != q.b) return true;
    if (p.b.is_vertex() && p.b == q.b && p.a != q.a) return true;
    return false;
  });
}

bool rule2_link_contacts_two_edges_or_apart_vertices(const RuleContext& ctx, const ContactFormation& cf) {
  const Polygon& poly = ctx.polygon();
  if (!poly.is_convex()) return false;
  return any_pair(cf, [&](const PrincipalContact& p, const PrincipalContact& q) {
    if (!p.b.is_edge() || p.b != q.b || p.a == q.a) return false;
    if (p.a.is_edge() && q.a.is_edge()) return true;
    if (p.a.is_vertex() && q.a.is_vertex()) return !polygon_vertices_share_edge(poly, idx(p.a), idx(q.a));
    return false;
  });
}

bool rule3_vv_pair_lengths_differ(const RuleContext& ctx, const ContactFormation& cf) {
  const Polygon& poly = ctx.polygon();
  return any_pair(cf, [&](const PrincipalContact& p, const PrincipalContact& q) {
    if (p.type() != Type::VV || q.type() != Type::VV) return false;
    if (!polygon_vertices_share_edge(poly, idx(p.a), idx(q.a))) return false;
    if (std::abs(p.b.index - q.b.index) != 1) return false;
    const std::size_t edge = polygon_edge_between(poly, idx(p.a), idx(q.a));
    const std::size_t link = static_cast<std::size_t>(std::min(p.b.index, q.b.index));
    return poly.edge_length_squared(edge) != ctx.chain().length_squared(link);
  });
}

bool rule4_edge_of_A_longer_than_link(const RuleContext& ctx, const ContactFormation& cf) {
  const Polygon& poly = ctx.polygon();
  const Chain& chain = ctx.chain();
  return any_pair(cf, [&](const PrincipalContact& p, const PrincipalContact& q) {
    if (!p.a.is_vertex() || !q.a.is_vertex() || poly.next(idx(p.a)) != idx(q.a)) return false;
    const std::size_t edge = idx(p.a);  // p.a = vi, q.a = v(i+1) bound ei
    for (std::size_t k = 0; k < chain.links(); ++k) {
      if (in_closed_link(p.b, k) && in_closed_link(q.b, k) && poly.edge_length_squared(edge) > chain.length_squared(k)) {
        return true;
      }
    }
    return false;
  });
}

bool rule5_link_longer_than_edge_of_A(const RuleContext& ctx, const ContactFormation& cf) {
  const Polygon& poly = ctx.polygon();
  const Chain& chain = ctx.chain();
  return any_pair(cf, [&](const PrincipalContact& p, const PrincipalContact& q) {
    if (!p.b.is_vertex() || !q.b.is_vertex() || q.b.index != p.b.index + 1) return false;
    const std::size_t link = idx(p.b);  // p.b = vk, q.b = v(k+1) bound ek
    for (std::size_t i = 0; i < poly.size(); ++i) {
      if (in_closed_edge(poly, p.a, i) && in_closed_edge(poly, q.a, i) &&
          chain.length_squared(link) > poly.edge_length_squared(i)) {
        return true;
      }
    }
    return false;
  });
}

bool rule6_line_contact_next_to_vertex_contacts(const RuleContext& ctx, const ContactFormation& cf) {
  const Polygon& poly = ctx.polygon();
  for (const auto& v1 : cf) {
    if (v1.type() != Type::VE) continue;
    for (const auto& v2 : cf) {
      if (v2.type() != Type::VE || idx(v2.a) != poly.next(idx(v1.a))) continue;
      const std::size_t edge = idx(v1.a);  // v1.a = vi and v2.a = v(i+1) bound ei
      for (const auto& ee : cf) {
        if (ee.type() != Type::EE || idx(ee.a) != edge) continue;
        if (std::abs(ee.b.index - v1.b.index) == 1 || std::abs(ee.b.index - v2.b.index) == 1) return true;
      }
    }
  }
  return false;
}

bool rule7_corner_contact_off_shared_vertex(const RuleContext& ctx, const ContactFormation& cf) {
  const Polygon& poly = ctx.polygon();
  for (const auto& p : cf) {
    if (p.type() != Type::EE) continue;
    for (const auto& q : cf) {
      // q's edge follows p's edge around A: they share the corner v = next(p.a).
      if (q.type() != Type::EE || idx(q.a) != poly.next(idx(p.a))) continue;
      const std::size_t corner = idx(q.a);
      const int lo = std::min(p.b.index, q.b.index), gap = std::abs(p.b.index - q.b.index);
      if (gap > 2) continue;
      const Element middle = Element::edge(lo + 1);
      if (gap == 2 && (cf.contains({p.a, middle}) || cf.contains({q.a, middle}))) continue;
      for (const auto& vv : cf) {
        if (vv.type() != Type::VV || idx(vv.a) != corner) continue;
        const int w = vv.b.index;
        if (gap <= 1 && !(gap == 1 && w == lo + 1)) return true;      // not the shared vertex
        if (gap == 2 && (w == lo + 1 || w == lo + 2)) return true;     // a vertex of the middle link
      }
    }
  }
  return false;
}

bool rule8_vertex_on_link_and_link_end_on_edge(const RuleContext& ctx, const ContactFormation& cf) {
  const Polygon& poly = ctx.polygon();
  for (const auto& ve : cf) {
    if (ve.type() != Type::VE) continue;
    for (const auto& ev : cf) {
      if (ev.type() != Type::EV || !in_closed_link(ev.b, idx(ve.b))) continue;
      if (poly.is_convex() || in_closed_edge(poly, ve.a, idx(ev.a))) return true;
    }
  }
  return false;
}

bool rule9_line_contact_and_vertex_contact_on_next_link(const RuleContext& ctx, const ContactFormation& cf) {
  const Polygon& poly = ctx.polygon();
  const int n = static_cast<int>(ctx.chain().links());
  for (const auto& ee : cf) {
    if (ee.type() != Type::EE) continue;
    const int k = ee.b.index;
    for (const auto& vv : cf) {
      if (vv.type() != Type::VV || !in_closed_edge(poly, vv.a, idx(ee.a))) continue;
      const int w = vv.b.index;
      // w bounds link k-1 (w = k-1) or link k+1 (w = k+2), but not link k.
      int adjacent_link = -1;
      if (w == k - 1 && k - 1 >= 0) adjacent_link = k - 1;
      if (w == k + 2 && k + 1 < n) adjacent_link = k + 1;
      if (adjacent_link < 0) continue;
      if (cf.contains({ee.a, Element::edge(adjacent_link)})) continue;  // that link lies on ei too
      return true;
    }
  }
  return false;
}

bool rule10_line_contact_and_link_end_on_adjacent_edge(const RuleContext& ctx, const ContactFormation& cf) {
  const Polygon& poly = ctx.polygon();
  for (const auto& ee : cf) {
    if (ee.type() != Type::EE) continue;
    for (const auto& ev : cf) {
      if (ev.type() != Type::EV || !edges_of_polygon_adjacent(poly, idx(ee.a), idx(ev.a))) continue;
      if (in_closed_link(ev.b, idx(ee.b))) return true;
    }
  }
  return false;
}

const std::array<PruningRule, 10> kPruningRules = {{
    {1, "vertex contacts two elements", rule1_vertex_contacts_two_elements},
    {2, "link contacts two edges / apart vertices of convex A", rule2_link_contacts_two_edges_or_apart_vertices},
    {3, "v-v pair with unequal edge and link", rule3_vv_pair_lengths_differ},
    {4, "edge of A longer than link", rule4_edge_of_A_longer_than_link},
    {5, "link longer than edge of A", rule5_link_longer_than_edge_of_A},
    {6, "line contact next to two vertex contacts", rule6_line_contact_next_to_vertex_contacts},
    {7, "corner contact off the shared vertex", rule7_corner_contact_off_shared_vertex},
    {8, "vertex on link and link end on edge", rule8_vertex_on_link_and_link_end_on_edge},
    {9, "line contact and v-v on next link", rule9_line_contact_and_vertex_contact_on_next_link},
    {10, "line contact and link end on adjacent edge", rule10_line_contact_and_link_end_on_adjacent_edge},
}};

int first_firing_rule(const RuleContext& ctx, const ContactFormation& cf) {
  for (const auto& rule : kPruningRules) {
    if (rule.fires(ctx, cf)) return rule.number;
  }
  return 0;
}

}  // namespace csgen

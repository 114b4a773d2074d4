#include "csgen/topology/neighbours.h"

#include <algorithm>

namespace csgen {

std::vector<Element> polygon_adjacent(const Polygon& polygon, const Element& x) {
  const std::size_t i = static_cast<std::size_t>(x.index);
  if (x.is_vertex()) return {Element::edge(int(polygon.prev(i))), Element::edge(int(i))};
  return {Element::vertex(int(i)), Element::vertex(int(polygon.next(i)))};
}

std::vector<Element> chain_adjacent(const Chain& chain, const Element& y) {
  std::vector<Element> out;
  if (y.is_edge()) return {Element::vertex(y.index), Element::vertex(y.index + 1)};
  if (y.index > 0) out.push_back(Element::edge(y.index - 1));
  if (static_cast<std::size_t>(y.index) < chain.links()) out.push_back(Element::edge(y.index));
  return out;
}

std::vector<PrincipalContact> neighbouring_pcs(const Scene& scene, const PrincipalContact& pc) {
  std::vector<PrincipalContact> out;
  for (const Element& b : chain_adjacent(scene.chain, pc.b)) out.push_back({pc.a, b});
  for (const Element& a : polygon_adjacent(scene.polygon, pc.a)) out.push_back({a, pc.b});
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

bool are_neighbouring_pcs(const Scene& scene, const PrincipalContact& p, const PrincipalContact& q) {
  if (p.a == q.a) return chain_elements_adjacent(p.b, q.b);
  if (p.b == q.b) return polygon_elements_adjacent(scene.polygon, p.a, q.a);
  return false;
}

bool is_ln_neighbour(const Scene& scene, const ContactFormation& cf_i, const ContactFormation& cf_j) {
  if (cf_j.empty() || cf_j.cardinality() > cf_i.cardinality() || cf_j == cf_i) return false;
  for (const auto& pc : cf_j) {
    if (cf_i.contains(pc)) continue;
    bool neighbour = std::any_of(cf_i.begin(), cf_i.end(),
                                 [&](const PrincipalContact& q) { return are_neighbouring_pcs(scene, pc, q); });
    if (!neighbour) return false;
  }
  return true;
}

}  // namespace csgen

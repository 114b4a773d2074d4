#pragma once
// Neighbouring PCs (paper §IV): same A element and adjacent B elements, or
// the reverse; a vertex and an edge it bounds are adjacent.

#include <vector>

#include "csgen/topology/contact_formation.h"

namespace csgen {

// Elements of A adjacent to x (a vertex's two edges, an edge's two vertices).
std::vector<Element> polygon_adjacent(const Polygon& polygon, const Element& x);
// Elements of B adjacent to y (an end vertex has one link).
std::vector<Element> chain_adjacent(const Chain& chain, const Element& y);

// The neighbouring PCs of pc, sorted.
std::vector<PrincipalContact> neighbouring_pcs(const Scene& scene, const PrincipalContact& pc);
bool are_neighbouring_pcs(const Scene& scene, const PrincipalContact& p, const PrincipalContact& q);

// CF_j is a locally-defined neighbour of CF_i (paper §IV): card(CF_j) <=
// card(CF_i), CF_j != CF_i, and every PC of CF_j belongs to CF_i or
// neighbours a PC of CF_i.
bool is_ln_neighbour(const Scene& scene, const ContactFormation& cf_i, const ContactFormation& cf_j);

}  // namespace csgen

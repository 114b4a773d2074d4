#pragma once
// CFs that no free configuration has, shown from the CF alone by an exact argument
// (csgen's own, beyond the paper's ten pruning rules, which DESIGN §4 keeps
// as the definition of the hypotheses). The BFS does not search for motions
// into such a CF (issue 16: a third of the paper example's search went to
// hypotheses whose target is one of these); each test states its argument,
// and a property test checks that none fires on the CF of a free
// configuration built by construction. The first two use that a polygon has
// no three consecutive collinear vertices (Polygon rejects them): two edges
// that meet are never on one line.

#include <optional>
#include <string>

#include "csgen/topology/pruning_rules.h"

namespace csgen {

// A's vertex a inside link k (v-e (a, ek)), a bounding edge ei, and link k on
// ei's line L by another PC: a line contact (ei, em) of link k or a link
// next to it (they share a point of L, which is not a, an inner point of
// link k), a v-v (b, vj) with b the other end of ei and vj an end of link k,
// or a v-e (b, ek). Link k then lies on L with a inside it, so it overlaps
// ei: (ei, ek) touches, and an e-e pair only its own elements could cover,
// so it is a PC. With it in the CF, (ei, ek) covers (a, ek) where a is
// convex, which is then no PC; where a is reflex link k runs on past a
// along L into A (a penetration). Either way no free configuration has the CF.
std::optional<std::string> vertex_of_an_edge_inside_a_link_on_its_line(const RuleContext& ctx,
                                                                       const ContactFormation& cf);

// e-e (ei, ek) and (el, e(k+1)) with edges ei, el meeting at A's vertex a,
// and no v-v (a, v(k+1)). The joint v(k+1) lies on both edge lines, which
// meet only at a, so (a, v(k+1)) touches. Where a is convex, link k runs from
// a along ei and link k+1 along el (each overlaps its edge): A's corner is the
// links' wedge (< 180 degrees), the joint is concave (DESIGN §4) and no line
// contact covers the pair; where a is reflex, no line contact covers a pair
// with a either (only convex bounding vertices are covered). Either way
// (a, v(k+1)) is a PC the CF lacks.
std::optional<std::string> links_along_two_edges_without_their_corner(const RuleContext& ctx,
                                                                       const ContactFormation& cf);

// Link k without the line contact (ei, ek), both of whose ends lie on ei's
// line L by other PCs: vk by (ei, e(k-1)), (ei, vk) or a v-v of vk at an end
// of ei; v(k+1) likewise by (ei, e(k+1)), (ei, v(k+1)) or a v-v at an end of
// ei (not at the same end as vk). Link k then lies on L, and it overlaps ei
// over a positive length: along L a line contact's link overlaps ei and no
// joint folds back (theta = +-180 is excluded), so consecutive links on L run
// one way; a link next to link k that overlaps ei keeps link k's end on ei's
// side, an end in the open edge or at its ends is in the closed edge, and a
// link from one end of ei reaching a link on L that overlaps ei runs into ei.
// So (ei, ek) touches, and an e-e pair is covered by no other pair: it is a
// PC the CF lacks. (The paper's example: {e1-e0, e1-e2}, links 0 and 2 along
// the bottom edge, puts link 1 there too.)
std::optional<std::string> link_between_two_points_of_an_edge_line(const RuleContext& ctx,
                                                                    const ContactFormation& cf);

// A chain vertex vj held at A's vertex a (v-v) and a chain element another
// PC puts where the chain cannot reach from a: the links between vj and it
// are shorter than its distance from a (compared squared, exactly). The
// other element: a vertex vk at A's vertex b (v-v) or in edge ei (e-v; the
// distance to the closed edge), vk on ei's line (e-e of a link ending at vk;
// the distance to the line), or a link k through A's vertex b (v-e) or
// overlapping ei (e-e; the distance to the closed edge), whose points are
// within the lengths of the links from vj to link k's far end.
std::optional<std::string> pinned_vertex_out_of_reach(const RuleContext& ctx, const ContactFormation& cf);

// e-e (ei, ek) and e-v (ei, vj) with vj an end of link k: vj, in the open
// edge, is a convex bounding vertex of link k, so (ei, ek) covers (ei, vj),
// which is then no PC. An end of the chain is convex; a joint is convex
// where its other link runs on along ei's line (straight) or turns away from
// A, and where it turns towards A it enters A's interior, which lies on one
// side of ei next to a point inside it (a penetration).
std::optional<std::string> line_contact_with_its_links_end_inside_the_edge(const RuleContext& ctx,
                                                                            const ContactFormation& cf);

// The first of the tests above that applies: its argument, else nullopt.
std::optional<std::string> unrealizable(const RuleContext& ctx, const ContactFormation& cf);

}  // namespace csgen

#pragma once
// The ten pruning rules of paper §V.A. Each is a named predicate that returns
// true when it *fires*, i.e. declares the hypothesised CF impossible. Each
// function's comment restates its rule precisely, with the restriction that
// keeps it sound where the printed rule is not (DESIGN.md §4).

#include <array>
#include <string_view>

#include "csgen/topology/contact_formation.h"

namespace csgen {

// Scene facts the rules consult (computed once per scene).
struct RuleContext {
  explicit RuleContext(const Scene& scene) : scene(&scene) {}
  const Scene* scene;
  const Polygon& polygon() const { return scene->polygon; }
  const Chain& chain() const { return scene->chain; }
};

// 1. A vertex of one object cannot contact two different elements (edges or
//    vertices) of the other object: a vertex of A appears in PCs with two
//    different B elements, or a vertex of B with two different A elements.
bool rule1_vertex_contacts_two_elements(const RuleContext& ctx, const ContactFormation& cf);

// 2. (A convex only.) A link cannot contact two different edges of A (e-e
//    with both), nor two vertices of A that do not share an edge (v-e with both).
bool rule2_link_contacts_two_edges_or_apart_vertices(const RuleContext& ctx, const ContactFormation& cf);

// 3. No two v-v PCs (ai, pj), (al, pr) where ai, al bound one edge of A and
//    pj, pr bound one link, unless that edge and that link have equal length.
bool rule3_vv_pair_lengths_differ(const RuleContext& ctx, const ContactFormation& cf);

// 4. No two PCs of the two vertices of one edge ei of A with elements of one
//    closed link ek (the link or its end vertices) when |ei| > |ek|.
bool rule4_edge_of_A_longer_than_link(const RuleContext& ctx, const ContactFormation& cf);

// 5. No two PCs of the two vertices of one link ek with elements of one closed
//    edge ei of A when |ek| > |ei|.
bool rule5_link_longer_than_edge_of_A(const RuleContext& ctx, const ContactFormation& cf);

// 6. Not all three of vi-ek1, v(i+1)-ek2 (vi, v(i+1) bound ei) and ei-ek3
//    where link k3 is adjacent to link k1 or link k2.
bool rule6_line_contact_next_to_vertex_contacts(const RuleContext& ctx, const ContactFormation& cf);

// 7. Not all three of ei1-ek1, ei2-ek2 and v-w (v-v) where ei1 != ei2 share
//    A's vertex v and links k1, k2 have at most one link between them, while
//    w is not the vertex the links share.
//    Why: links on the two edge lines meet, if at all, at the corner v. For
//    |k1 - k2| = 1 the shared joint lies on both lines, so it is at v and no
//    other chain vertex can be. For k1 = k2 one link would lie on two lines.
//    Restrictions (sound as printed only in part; DESIGN §4):
//    (a) ei1 = ei2 is not a corner: the printed rule then rejects realizable
//        CFs such as {e1-e0, e1-e1, v1-v2} (two straight links along e1, the
//        next joint at the corner v1).
//    (b) |k1 - k2| = 2: w at v is impossible only when w bounds the link
//        between them (that link would then lie on an edge line and form a
//        line contact the CF lacks); the rule fires only then, and not when
//        the CF has that line contact (links 0, 1 straight along e0, link 2
//        along e1, B's v2 at the corner: the pair (link 1, link 2) is
//        adjacent and is checked on its own). With w an outer end (the
//        property test found k = 0 with its end v0 at the reflex tip of a V
//        notch, links 0 and 2 along the notch's walls, link 1 across) the CF
//        is realizable.
bool rule7_corner_contact_off_shared_vertex(const RuleContext& ctx, const ContactFormation& cf);

// 8. Not both vi-ek and el-vj where vj bounds link ek and vi bounds edge el;
//    if A is convex, not even when vi does not bound el.
bool rule8_vertex_on_link_and_link_end_on_edge(const RuleContext& ctx, const ContactFormation& cf);

// 9. Not both ei-ek and v-w (v-v) where v bounds ei and w is not a vertex of
//    link ek but of a link adjacent to it.
//    Restriction: does not fire when that adjacent link also lies on ei
//    (ei-e(adjacent) in the CF), which the printed rule wrongly rejects.
bool rule9_line_contact_and_vertex_contact_on_next_link(const RuleContext& ctx, const ContactFormation& cf);

// 10. Not both ei1-ek and ei2-vj where edges ei1, ei2 of A are adjacent and vj
//     bounds link ek.
bool rule10_line_contact_and_link_end_on_adjacent_edge(const RuleContext& ctx, const ContactFormation& cf);

struct PruningRule {
  int number;
  std::string_view name;
  bool (*fires)(const RuleContext&, const ContactFormation&);
};
extern const std::array<PruningRule, 10> kPruningRules;

// Number (1..10) of the first rule that fires on cf, or 0 when none does.
int first_firing_rule(const RuleContext& ctx, const ContactFormation& cf);

}  // namespace csgen

#pragma once
// Classification of a configuration (DESIGN.md §4): touching pairs, covering,
// principal contacts (the CF), concave/convex labels, and whether the
// configuration is free.
//
// Written once over a sign source: with ExactSigns every answer is exact; with
// motion/'s box source each predicate is certified over a whole interval box
// or the classification reports itself undecided, naming the predicate.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "csgen/kernel/contact_predicates.h"
#include "csgen/kernel/exact_signs.h"
#include "csgen/topology/contact_formation.h"

namespace csgen {

// Label of a chain vertex relative to A. End vertices and straight joints are
// convex; a bent joint touching A is concave when A lies, locally at the
// contact, inside the wedge its links form (< 180 degrees). That happens only
// at a convex vertex of A whose two edges both lie in the closed wedge; at an
// edge of A or a reflex vertex a bent joint of a free configuration is convex.
// Undecided only on a box, and only where it cannot change the CF: no line
// contact could cover the vertex's pair (a joint turning through straight at
// a vertex of A, on a path that keeps that v-v contact).
enum class VertexLabel { NotInContact, Convex, Concave, Undecided };
std::string_view to_string(VertexLabel l);

struct FreenessViolation {
  enum class Kind { Penetration, SelfContact, Fold, JointLimit };
  Kind kind;
  Penetration penetration;  // Kind::Penetration
  int link = -1;            // Penetration: the link; SelfContact/Fold: first link
  int other_link = -1;      // SelfContact/Fold: second link
  int joint = -1;           // JointLimit
  bool below = false;       // JointLimit: below the lower limit (else above)
};
std::string describe(const FreenessViolation& v, const Scene& scene);

struct Classification {
  // False only for box sources: some predicate needed here was Uncertain.
  bool decided = true;
  std::string undecided_at;

  std::vector<PrincipalContact> touching;  // every touching pair, sorted
  std::vector<bool> covered;               // per touching pair
  ContactFormation cf;                     // the principal (uncovered) pairs
  std::vector<VertexLabel> b_labels;       // per chain vertex v0..vn
  bool free = true;                        // no penetration, self-contact, limit violation
  std::vector<FreenessViolation> violations;
};

// What a classification computes; certificates need all of it, while a
// caller that only wants the CF can skip the freeness checks.
enum class ClassifyScope { Full, ContactsOnly };

namespace detail {

// Concave test for chain vertex j touching A's convex vertex i (same point).
template <class S>
Tri polygon_corner_inside_wedge(const S& s, std::size_t i, std::size_t j) {
  const Polygon& poly = s.polygon();
  const PointRef o = vertex_a(i), back = vertex_b(j - 1), fwd = vertex_b(j + 1);
  Sign wedge = s.orientation(o, back, fwd);
  if (!is_certain(wedge)) return Tri::Unknown;
  if (wedge == Sign::Zero) return Tri::False;  // straight or folded joint
  // X in the closed cone spanned by back - o and fwd - o.
  auto in_closed_wedge = [&](PointRef x) -> Tri {
    Sign c1 = s.orientation(o, back, x), c2 = s.orientation(o, x, fwd);
    Tri strictly = tri_and(sign_is(c1, wedge), sign_is(c2, wedge));
    Tri on_back = tri_and_then(sign_is(c1, Sign::Zero), [&] { return sign_is(s.dot(o, back, x), Sign::Positive); });
    Tri on_fwd = tri_and_then(sign_is(c2, Sign::Zero), [&] { return sign_is(s.dot(o, x, fwd), Sign::Positive); });
    return tri_or(strictly, tri_or(on_back, on_fwd));
  };
  return tri_and_then(in_closed_wedge(vertex_a(poly.next(i))), [&] { return in_closed_wedge(vertex_a(poly.prev(i))); });
}

inline std::string pair_name(const PrincipalContact& pc) { return to_string(pc); }

}  // namespace detail

template <class S>
Classification classify(const S& s, ClassifyScope scope = ClassifyScope::Full) {
  const Polygon& poly = s.polygon();
  const std::size_t m = poly.size(), n = s.chain().links();
  Classification out;
  auto undecided = [&](const std::string& what) {
    out.decided = false;
    out.undecided_at = what;
    return out;
  };

  // 1. Touching pairs (closed vertices, relative interiors of edges). On a
  //    box some pairs may be undecided; they are harmless only if a certain
  //    line contact would cover them whether they touch or not (a link's end
  //    sliding past A's vertex along an edge: e-v, v-v and v-e in turn, all
  //    covered by the same e-e pair, so the CF does not change).
  std::vector<PrincipalContact> maybe;
  auto record = [&](const PrincipalContact& pc, Tri t) {
    if (t == Tri::True) out.touching.push_back(pc);
    if (t == Tri::Unknown) maybe.push_back(pc);
  };
  // (Pairs whose bounding boxes are apart touch not: the sources's cheap
  // filter, before any sign.)
  for (std::size_t i = 0; i < m; ++i) {
    const PointRef a = vertex_a(i);
    for (std::size_t j = 0; j <= n; ++j) {
      if (s.apart(a, a, vertex_b(j), vertex_b(j))) continue;
      record({Element::vertex(int(i)), Element::vertex(int(j))}, s.coincide(a, vertex_b(j)));
    }
    for (std::size_t k = 0; k < n; ++k) {
      if (s.apart(a, a, vertex_b(k), vertex_b(k + 1))) continue;
      record({Element::vertex(int(i)), Element::edge(int(k))}, in_open_segment(s, a, vertex_b(k), vertex_b(k + 1)));
    }
  }
  for (std::size_t i = 0; i < m; ++i) {
    const PointRef a0 = vertex_a(i), a1 = vertex_a(poly.next(i));
    for (std::size_t j = 0; j <= n; ++j) {
      if (s.apart(a0, a1, vertex_b(j), vertex_b(j))) continue;
      record({Element::edge(int(i)), Element::vertex(int(j))}, in_open_segment(s, vertex_b(j), a0, a1));
    }
    for (std::size_t k = 0; k < n; ++k) {
      if (s.apart(a0, a1, vertex_b(k), vertex_b(k + 1))) continue;
      record({Element::edge(int(i)), Element::edge(int(k))}, collinear_overlap(s, a0, a1, vertex_b(k), vertex_b(k + 1)));
    }
  }
  std::sort(out.touching.begin(), out.touching.end());

  // 2. Labels of chain vertices that touch A.
  out.b_labels.assign(n + 1, VertexLabel::NotInContact);
  auto label_for = [&](const PrincipalContact& pc, std::size_t j) -> std::optional<VertexLabel> {
    if (j == 0 || j == n) return VertexLabel::Convex;  // end vertices are convex
    if (!pc.a.is_vertex() || !poly.vertex_convex(static_cast<std::size_t>(pc.a.index))) return VertexLabel::Convex;
    Tri concave = detail::polygon_corner_inside_wedge(s, static_cast<std::size_t>(pc.a.index), j);
    if (concave == Tri::Unknown) return std::nullopt;
    return concave == Tri::True ? VertexLabel::Concave : VertexLabel::Convex;
  };
  for (const auto& pc : out.touching) {
    if (!pc.b.is_vertex()) continue;
    const std::size_t j = static_cast<std::size_t>(pc.b.index);
    out.b_labels[j] = label_for(pc, j).value_or(VertexLabel::Undecided);
  }

  // 3. Covering: an e-e pair covers every other touching pair whose elements
  //    are its own elements or their convex bounding vertices.
  auto a_covered_by = [&](const Element& x, std::size_t edge) {
    if (x.is_edge()) return static_cast<std::size_t>(x.index) == edge;
    std::size_t v = static_cast<std::size_t>(x.index);
    return (v == edge || v == poly.next(edge)) && poly.vertex_convex(v);
  };
  auto b_covered_by = [&](const Element& y, std::size_t link, VertexLabel label) -> Tri {
    if (y.is_edge()) return static_cast<std::size_t>(y.index) == link ? Tri::True : Tri::False;
    std::size_t v = static_cast<std::size_t>(y.index);
    if (v != link && v != link + 1) return Tri::False;
    if (label == VertexLabel::Undecided) return Tri::Unknown;
    return label == VertexLabel::Convex ? Tri::True : Tri::False;
  };
  // Whether a line contact covers pc; Unknown only when the label of pc's
  // chain vertex is undecided and would decide it.
  auto covered = [&](const PrincipalContact& pc, VertexLabel b_label) -> Tri {
    Tri any = Tri::False;
    for (const auto& cover : out.touching) {
      if (cover.type() != PrincipalContact::Type::EE || cover == pc) continue;
      if (!a_covered_by(pc.a, static_cast<std::size_t>(cover.a.index))) continue;
      any = tri_or(any, b_covered_by(pc.b, static_cast<std::size_t>(cover.b.index), b_label));
    }
    return any;
  };
  for (const auto& pc : maybe) {
    // Would be covered if it touched, whatever its chain vertex's label.
    const VertexLabel label =
        pc.b.is_vertex() ? label_for(pc, static_cast<std::size_t>(pc.b.index)).value_or(VertexLabel::Undecided)
                         : VertexLabel::Convex;
    if (covered(pc, label) != Tri::True) return undecided("touching " + detail::pair_name(pc));
  }
  out.covered.assign(out.touching.size(), false);
  std::vector<PrincipalContact> principal;
  for (std::size_t t = 0; t < out.touching.size(); ++t) {
    const PrincipalContact& pc = out.touching[t];
    const VertexLabel label = pc.b.is_vertex() ? out.b_labels[static_cast<std::size_t>(pc.b.index)] : VertexLabel::Convex;
    const Tri c = covered(pc, label);
    if (c == Tri::Unknown) return undecided("concavity of chain vertex v" + std::to_string(pc.b.index));
    out.covered[t] = c == Tri::True;
    if (!out.covered[t]) principal.push_back(pc);
  }
  out.cf = ContactFormation(std::move(principal));
  if (scope == ClassifyScope::ContactsOnly) return out;

  // 4. Freeness: no link meets A's interior, no self-contact, joint limits.
  for (std::size_t k = 0; k < n; ++k) {
    Penetration p = link_meets_interior(s, k, k + 1);
    if (p.result == Tri::Unknown) return undecided("penetration of link e" + std::to_string(k) + " (" + describe_undecided(p) + ")");
    if (p.result == Tri::True) {
      FreenessViolation v{FreenessViolation::Kind::Penetration, p};
      v.link = static_cast<int>(k);
      out.violations.push_back(v);
    }
  }
  for (std::size_t k = 0; k + 1 < n; ++k) {
    Tri fold = links_fold(s, k);
    if (fold == Tri::Unknown) return undecided("fold at joint v" + std::to_string(k + 1));
    if (fold == Tri::True) {
      FreenessViolation v{FreenessViolation::Kind::Fold, {}};
      v.link = static_cast<int>(k);
      v.other_link = static_cast<int>(k + 1);
      out.violations.push_back(v);
    }
    for (std::size_t l = k + 2; l < n; ++l) {
      Tri meet = segments_intersect(s, vertex_b(k), vertex_b(k + 1), vertex_b(l), vertex_b(l + 1));
      if (meet == Tri::Unknown) {
        return undecided("self-contact of links e" + std::to_string(k) + " and e" + std::to_string(l));
      }
      if (meet == Tri::True) {
        FreenessViolation v{FreenessViolation::Kind::SelfContact, {}};
        v.link = static_cast<int>(k);
        v.other_link = static_cast<int>(l);
        out.violations.push_back(v);
      }
    }
  }
  if (s.chain().has_joint_limits()) {
    for (std::size_t j = 1; j < n; ++j) {
      const JointLimit& lim = s.chain().joint_limit(j);
      Sign lo = s.joint_turn_minus(j, lim.lo_deg), hi = s.joint_turn_minus(j, lim.hi_deg);
      Tri ok = tri_and(sign_is_not(lo, Sign::Negative), sign_is_not(hi, Sign::Positive));
      if (ok == Tri::Unknown) return undecided("joint limit at v" + std::to_string(j));
      if (ok == Tri::False) {
        FreenessViolation v{FreenessViolation::Kind::JointLimit, {}};
        v.joint = static_cast<int>(j);
        v.below = lo == Sign::Negative;
        out.violations.push_back(v);
      }
    }
  }
  out.free = out.violations.empty();
  return out;
}

// Exact classification of a rational configuration.
Classification classify_exact(const Scene& scene, const Configuration& configuration,
                              ClassifyScope scope = ClassifyScope::Full);

}  // namespace csgen

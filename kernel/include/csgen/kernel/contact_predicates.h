#pragma once
// Composite predicates of contact geometry, written once over a sign source S
// (ExactSigns, or motion/'s certified box source). They combine primitive
// signs only, so they are exact on rational configurations and certified-or-
// Unknown on boxes; the filter lives in the source, not here.
//
// Requirements on S (see exact_signs.h):
//   const Polygon& polygon() const;
//   Sign orientation(PointRef, PointRef, PointRef) const;
//   Sign dot(PointRef apex, PointRef, PointRef) const;
//   Sign ray_side(PointRef p, int dx, int dy, PointRef a) const;
//   Tri  coincide(PointRef, PointRef) const;
//   bool excludes_open_segment(PointRef x, PointRef a, PointRef b) const;
//        true only when x cannot lie in the open segment (a, b) whatever the
//        signs say (the box source: x is held on a line through a but not b,
//        and two lines meet only at a); the exact source never needs it.
//   bool apart(PointRef a, PointRef b, PointRef c, PointRef d) const;
//        true only when the closed segments [a, b] and [c, d] (a == b: a
//        point) certainly share no point: their bounding boxes are apart
//        (a cheap filter before the signs); the exact source never needs it.
//   bool apart_from_polygon(PointRef a, PointRef b) const;
//        true only when the closed segment [a, b] (a == b: a point) lies
//        certainly outside A's bounding box, so outside A (the same kind of
//        filter, for a whole link or a point against all of A).
//   bool separates(std::size_t edge, PointRef p, PointRef q) const;
//        true only when A's edge and the link [p, q] cannot cross properly
//        whatever the signs say (the box source: an end of the link is held
//        on a line that has the link's other end strictly on one side and
//        the edge on the closed other side, so they meet at most where the
//        link ends); the exact source never needs it.

#include <cstddef>
#include <string>

#include "csgen/kernel/exact_signs.h"
#include "csgen/kernel/sign.h"

namespace csgen {

inline PointRef vertex_a(std::size_t i) { return PointRef::a(i); }
inline PointRef vertex_b(std::size_t j) { return PointRef::b(j); }

// x lies in the open segment (a, b).
template <class S>
Tri in_open_segment(const S& s, PointRef x, PointRef a, PointRef b) {
  Tri on_line = sign_is(s.orientation(a, b, x), Sign::Zero);
  const Tri in = tri_and_then(on_line, [&] { return sign_is(s.dot(x, a, b), Sign::Negative); });
  // (Asked only when the signs cannot tell: it costs more than they do.)
  return in == Tri::Unknown && s.excludes_open_segment(x, a, b) ? Tri::False : in;
}

// Given that x lies on the line through a and b: x lies in the closed segment [a, b].
template <class S>
Tri in_closed_segment_of_line(const S& s, PointRef x, PointRef a, PointRef b) {
  return sign_is_not(s.dot(x, a, b), Sign::Positive);
}

// Segments [a, b] and [p, q] are collinear and overlap with positive length.
template <class S>
Tri collinear_overlap(const S& s, PointRef a, PointRef b, PointRef p, PointRef q) {
  Tri collinear = tri_and_then(sign_is(s.orientation(a, b, p), Sign::Zero),
                               [&] { return sign_is(s.orientation(a, b, q), Sign::Zero); });
  return tri_and_then(collinear, [&] {
    // Parameters t = (x - a).(b - a): overlap iff max(t_p, t_q) > 0 and min(t_p, t_q) < |b - a|^2.
    Tri beyond_a = tri_or_else(sign_is(s.dot(a, b, p), Sign::Positive),
                               [&] { return sign_is(s.dot(a, b, q), Sign::Positive); });
    return tri_and_then(beyond_a, [&] {
      return tri_or_else(sign_is(s.dot(b, a, p), Sign::Positive), [&] { return sign_is(s.dot(b, a, q), Sign::Positive); });
    });
  });
}

// Signs o1, o2 are certainly non-zero and opposite.
inline Tri strictly_opposite(Sign o1, Sign o2) {
  if (o1 == Sign::Zero || o2 == Sign::Zero) return Tri::False;
  if (o1 == Sign::Uncertain || o2 == Sign::Uncertain) return Tri::Unknown;
  return tri(o1 != o2);
}

// Signs o1, o2 are certainly non-zero and equal (both points strictly on one side).
inline Tri strictly_same_side(Sign o1, Sign o2) {
  if (o1 == Sign::Zero || o2 == Sign::Zero) return Tri::False;
  if (o1 == Sign::Uncertain || o2 == Sign::Uncertain) return Tri::Unknown;
  return tri(o1 == o2);
}

// The closed segments [p, q] and [r, t] share a point.
template <class S>
Tri segments_intersect(const S& s, PointRef p, PointRef q, PointRef r, PointRef t) {
  Sign o1 = s.orientation(p, q, r), o2 = s.orientation(p, q, t);
  if (strictly_same_side(o1, o2) == Tri::True) return Tri::False;
  Sign o3 = s.orientation(r, t, p), o4 = s.orientation(r, t, q);
  if (strictly_same_side(o3, o4) == Tri::True) return Tri::False;
  if (!is_certain(o1) || !is_certain(o2) || !is_certain(o3) || !is_certain(o4)) return Tri::Unknown;
  if (o1 == Sign::Zero && o2 == Sign::Zero) {  // collinear: an endpoint lies in the other segment
    Tri any = in_closed_segment_of_line(s, r, p, q);
    any = tri_or_else(any, [&] { return in_closed_segment_of_line(s, t, p, q); });
    any = tri_or_else(any, [&] { return in_closed_segment_of_line(s, p, r, t); });
    return tri_or_else(any, [&] { return in_closed_segment_of_line(s, q, r, t); });
  }
  return Tri::True;  // o1*o2 <= 0 and o3*o4 <= 0, not all collinear
}

// x lies strictly on A's interior side of the line of edge ei.
template <class S>
Tri interior_side_of_edge(const S& s, std::size_t i, PointRef x) {
  const Polygon& poly = s.polygon();
  return sign_is(s.orientation(vertex_a(i), vertex_a(poly.next(i)), x), poly.orientation() > 0 ? Sign::Positive : Sign::Negative);
}

// The direction from A's vertex ai towards x (x != ai) points strictly into
// A's interior locally at ai: inside both edge half-planes at a convex
// vertex, inside either one at a reflex vertex.
template <class S>
Tri points_into_interior_at_vertex(const S& s, std::size_t i, PointRef x) {
  const Polygon& poly = s.polygon();
  const Sign inward = poly.orientation() > 0 ? Sign::Positive : Sign::Negative;
  Tri left_of_next = sign_is(s.orientation(vertex_a(i), vertex_a(poly.next(i)), x), inward);
  if (poly.vertex_convex(i)) {
    return tri_and_then(left_of_next, [&] { return sign_is(s.orientation(vertex_a(poly.prev(i)), vertex_a(i), x), inward); });
  }
  return tri_or_else(left_of_next, [&] { return sign_is(s.orientation(vertex_a(poly.prev(i)), vertex_a(i), x), inward); });
}

// x (known not to lie on A's boundary) lies strictly inside A. Ray casting
// along directions (1, k), k = 0..m: a direction is used only when no vertex
// of A lies on the ray's line (certified), so no tie-breaking is needed; m+1
// pairwise non-parallel directions guarantee one works for an exact point.
template <class S>
Tri strictly_inside(const S& s, PointRef x) {
  if (s.apart_from_polygon(x, x)) return Tri::False;  // (what a usable ray says, for less)
  const Polygon& poly = s.polygon();
  const std::size_t m = poly.size();
  for (int k = 0; k <= static_cast<int>(m); ++k) {
    bool usable = true;
    bool inside = false;
    Sign side_a = s.ray_side(x, 1, k, vertex_a(0));
    for (std::size_t i = 0; i < m && usable; ++i) {
      Sign side_b = s.ray_side(x, 1, k, vertex_a(poly.next(i)));
      if (side_a == Sign::Zero || side_a == Sign::Uncertain || side_b == Sign::Zero || side_b == Sign::Uncertain) {
        usable = false;
        break;
      }
      if (side_a != side_b) {
        // The edge crosses the ray's line; it crosses the ray itself iff
        // orientation(ai, a(i+1), x) has the sign opposite to side(ai).
        Sign o = s.orientation(vertex_a(i), vertex_a(poly.next(i)), x);
        if (!is_certain(o) || o == Sign::Zero) {
          usable = false;
          break;
        }
        if (o == negate(side_a)) inside = !inside;
      }
      side_a = side_b;
    }
    if (usable) return tri(inside);
  }
  return Tri::Unknown;
}

// How a link meets A's interior (the first witness found).
struct Penetration {
  enum class Kind {
    None,
    CrossesEdge,        // the link properly crosses edge `a_element`
    ThroughVertex,      // the link passes through vertex `a_element` into A
    EndOnEdgeInward,    // endpoint `b_vertex` on edge `a_element`, link points inward
    EndAtVertexInward,  // endpoint `b_vertex` at vertex `a_element`, link points inward
    EndInside,          // endpoint `b_vertex` strictly inside A
  };
  Tri result = Tri::False;
  Kind kind = Kind::None;
  int a_element = -1;
  int b_vertex = -1;
  // result Unknown: the first test that was undecided (for messages).
  Kind unknown_kind = Kind::None;
  int unknown_a_element = -1;
};
std::string describe_undecided(const Penetration& p);  // "a crossing of edge e2", "link end v1 on edge e2", ...

// Link [p, q] (B's vertices jp, jq) meets the interior of A. Complete and
// sound: a component of link ∩ int(A) either ends at a boundary point where
// the link enters A — a proper crossing of an edge, a vertex of A inside the
// link, or an endpoint on A's boundary, each decided by the local direction
// test there — or, when the link touches A's boundary nowhere, is the whole
// link, which one endpoint's inside test decides. (So an endpoint passing
// exactly through A's vertex along an edge needs no inside test.)
template <class S>
Penetration link_meets_interior(const S& s, std::size_t jp, std::size_t jq) {
  const Polygon& poly = s.polygon();
  const std::size_t m = poly.size();
  const PointRef p = vertex_b(jp), q = vertex_b(jq);
  Penetration out;
  // Outside A's bounding box: every test below would find the link apart
  // from each edge and vertex, and its ends outside A.
  if (s.apart_from_polygon(p, q)) return out;
  Tri touches = Tri::False;  // the link meets A's boundary somewhere
  auto consider = [&](Tri t, Penetration::Kind kind, int a_element, int b_vertex) {
    if (t == Tri::True) out = {Tri::True, kind, a_element, b_vertex};
    else out.result = tri_or(out.result, t);
    if (t == Tri::Unknown && out.unknown_kind == Penetration::Kind::None) {
      out.unknown_kind = kind;
      out.unknown_a_element = a_element;
    }
    return out.result == Tri::True;
  };
  for (std::size_t i = 0; i < m; ++i) {
    if (s.apart(vertex_a(i), vertex_a(poly.next(i)), p, q)) continue;
    Tri crosses = strictly_opposite(s.orientation(vertex_a(i), vertex_a(poly.next(i)), p),
                                    s.orientation(vertex_a(i), vertex_a(poly.next(i)), q));
    crosses = tri_and_then(crosses, [&] {
      return strictly_opposite(s.orientation(p, q, vertex_a(i)), s.orientation(p, q, vertex_a(poly.next(i))));
    });
    if (crosses == Tri::Unknown && s.separates(i, p, q)) crosses = Tri::False;
    if (consider(crosses, Penetration::Kind::CrossesEdge, static_cast<int>(i), -1)) return out;
  }
  for (std::size_t i = 0; i < m; ++i) {
    if (s.apart(vertex_a(i), vertex_a(i), p, q)) continue;
    Tri inside_link = in_open_segment(s, vertex_a(i), p, q);
    touches = tri_or(touches, inside_link);
    Tri enters = tri_and_then(inside_link, [&] {
      return tri_or_else(points_into_interior_at_vertex(s, i, p), [&] { return points_into_interior_at_vertex(s, i, q); });
    });
    if (consider(enters, Penetration::Kind::ThroughVertex, static_cast<int>(i), -1)) return out;
  }
  for (int end = 0; end < 2; ++end) {
    const std::size_t jx = end == 0 ? jp : jq;
    const PointRef x = end == 0 ? p : q, y = end == 0 ? q : p;
    for (std::size_t i = 0; i < m; ++i) {
      if (s.apart(vertex_a(i), vertex_a(poly.next(i)), x, x)) continue;  // (nor at vertex i: it bounds the edge)
      Tri on_edge = in_open_segment(s, x, vertex_a(i), vertex_a(poly.next(i)));
      touches = tri_or(touches, on_edge);
      Tri inward = tri_and_then(on_edge, [&] { return interior_side_of_edge(s, i, y); });
      if (consider(inward, Penetration::Kind::EndOnEdgeInward, static_cast<int>(i), static_cast<int>(jx))) return out;
      Tri at_vertex = s.coincide(x, vertex_a(i));
      touches = tri_or(touches, at_vertex);
      inward = tri_and_then(at_vertex, [&] { return points_into_interior_at_vertex(s, i, y); });
      if (consider(inward, Penetration::Kind::EndAtVertexInward, static_cast<int>(i), static_cast<int>(jx))) return out;
    }
  }
  if (touches == Tri::True) return out;
  // Touching the boundary nowhere: the link is inside A or outside it
  // entirely, and either end tells which (one may lie too close to A's
  // boundary for the test, e.g. a joint passing A's corner).
  Tri inside = tri_and_then(tri_not(touches), [&] {
    const Tri at_p = strictly_inside(s, p);
    return at_p == Tri::Unknown ? strictly_inside(s, q) : at_p;
  });
  consider(inside, Penetration::Kind::EndInside, -1, static_cast<int>(jp));
  return out;
}

// Adjacent links ek and e(k+1) fold onto each other at joint v(k+1)
// (turn of exactly +-180 degrees: they overlap with positive length).
template <class S>
Tri links_fold(const S& s, std::size_t k) {
  Tri back = sign_is(s.dot(vertex_b(k + 1), vertex_b(k), vertex_b(k + 2)), Sign::Positive);
  return tri_and_then(back, [&] { return sign_is(s.orientation(vertex_b(k), vertex_b(k + 1), vertex_b(k + 2)), Sign::Zero); });
}

}  // namespace csgen

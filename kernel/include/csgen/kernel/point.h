#pragma once
// Points and the primitive polynomial predicates, written once over the
// number type NT (Rational, Interval, MpfiInterval, double).
//
// Every geometric decision in csgen reduces to the sign of one of these
// determinants; they are polynomials of degree <= 2 in the coordinates.
// Constructions (new points) are kept apart from predicates (signs).

#include <array>

namespace csgen {

template <class NT>
struct Point2 {
  NT x{};
  NT y{};
};

template <class NT>
bool operator==(const Point2<NT>& p, const Point2<NT>& q) {
  return p.x == q.x && p.y == q.y;
}

// cross(q - p, r - p): > 0 when p, q, r turn counter-clockwise.
template <class NT>
NT orientation_det(const Point2<NT>& p, const Point2<NT>& q, const Point2<NT>& r) {
  return (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
}

// (q - apex) . (r - apex): < 0 when apex lies strictly between q and r on a
// line through them; > 0 when q and r lie on the same side of apex.
template <class NT>
NT dot_det(const Point2<NT>& apex, const Point2<NT>& q, const Point2<NT>& r) {
  return (q.x - apex.x) * (r.x - apex.x) + (q.y - apex.y) * (r.y - apex.y);
}

// cross(d, a - p) for a fixed integer direction d = (dx, dy): the side of a
// relative to the line through p with direction d (used by ray casting).
template <class NT>
NT ray_side_det(const Point2<NT>& p, int dx, int dy, const Point2<NT>& a) {
  return NT(dx) * (a.y - p.y) - NT(dy) * (a.x - p.x);
}

// Squared distance |q - p|^2.
template <class NT>
NT squared_distance(const Point2<NT>& p, const Point2<NT>& q) {
  return (q.x - p.x) * (q.x - p.x) + (q.y - p.y) * (q.y - p.y);
}

// The turn at a joint from link direction u = q - p to w = r - q:
// (cos-like, sin-like) = (u . w, cross(u, w)), both scaled by |u||w|.
template <class NT>
std::array<NT, 2> turn_components(const Point2<NT>& p, const Point2<NT>& q, const Point2<NT>& r) {
  NT ux = q.x - p.x, uy = q.y - p.y, wx = r.x - q.x, wy = r.y - q.y;
  return {ux * wx + uy * wy, ux * wy - uy * wx};
}

}  // namespace csgen

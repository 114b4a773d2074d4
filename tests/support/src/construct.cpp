#include "csgen/testing/construct.h"

#include <algorithm>

namespace csgen::testing {
namespace {

Rational q(long p, long r = 1) { return ratio(p, r); }
ExactPoint pt(const Rational& x, const Rational& y) { return {x, y}; }

// Reads the recipe; past its end every value is 0, so short recipes are valid.
class Cursor {
 public:
  explicit Cursor(const std::vector<int>& r) : r_(r) {}
  int next(int modulo) {
    int v = i_ < r_.size() ? r_[i_] : 0;
    ++i_;
    return ((v % modulo) + modulo) % modulo;
  }

 private:
  const std::vector<int>& r_;
  std::size_t i_ = 0;
};

ExactPoint add(const ExactPoint& p, const Rational& s, const ExactPoint& d) { return {p.x + s * d.x, p.y + s * d.y}; }
ExactPoint sub(const ExactPoint& a, const ExactPoint& b) { return {a.x - b.x, a.y - b.y}; }

// Unit direction of A's edge from vertex i to vertex j (edge lengths are rational).
ExactPoint unit_towards(const ExactPoint& from, const ExactPoint& to) {
  Rational len;
  bool ok = is_rational_square(squared_distance(from, to), &len);
  (void)ok;  // guaranteed by the polygon family
  return {(to.x - from.x) / len, (to.y - from.y) / len};
}

struct Where {
  enum Kind { Free, AtVertex, OnEdge } kind = Free;
  std::size_t index = 0;
};

Where locate(const Polygon& poly, const ExactPoint& p) {
  for (std::size_t i = 0; i < poly.size(); ++i) {
    if (poly.vertex(i) == p) return {Where::AtVertex, i};
  }
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const ExactPoint &a = poly.vertex(i), &b = poly.vertex(i + 1);
    if (sgn(orientation_det(a, b, p)) == 0 && sgn(dot_det(p, a, b)) < 0) return {Where::OnEdge, i};
  }
  return {};
}

const Rational kTangents[] = {q(0),    q(1, 3), q(1, 2), q(1),     q(2),     q(3),     q(-1, 3), q(-1, 2),
                              q(-1),   q(-2),   q(-3),   q(1, 7),  q(4, 3),  q(7),     q(-4, 3), q(-7),
                              q(2, 3), q(3, 2), q(-2, 3), q(-3, 2), q(1, 5), q(-1, 5), q(5),    q(-5)};
constexpr int kTangentCount = sizeof(kTangents) / sizeof(kTangents[0]);

}  // namespace

int base_polygon_count() { return 6; }

std::vector<ExactPoint> base_polygon(int which) {
  switch (which % base_polygon_count()) {
    case 0: return {pt(0, 0), pt(4, 0), pt(0, 3)};                                   // 3-4-5 right triangle
    case 1: return {pt(0, 0), pt(2, 0), pt(2, 2), pt(0, 2)};                         // square
    case 2: return {pt(0, 0), pt(8, 0), pt(8, 4), pt(5, 4), pt(q(7, 2), 2), pt(2, 4), pt(0, 4)};  // V notch
    case 3: return {pt(0, 0), pt(4, 0), pt(4, 1), pt(1, 1), pt(1, 3), pt(0, 3)};     // L shape
    case 4: return {pt(0, 0), pt(5, 0), pt(8, 4), pt(3, 4)};                         // rhombus, sides 5
    default: return {pt(0, 0), pt(8, 0), pt(4, 3)};                                   // flat isosceles, 8-5-5
  }
}

ExactPoint apply(const RigidMotion& g, const ExactPoint& p) {
  ExactPoint r = unit_from_half_tangent(g.half_tangent);
  return {r.x * p.x - r.y * p.y + g.shift.x, r.y * p.x + r.x * p.y + g.shift.y};
}

std::vector<ExactPoint> apply(const RigidMotion& g, const std::vector<ExactPoint>& pts) {
  std::vector<ExactPoint> out;
  for (const auto& p : pts) out.push_back(apply(g, p));
  return out;
}

ExactPoint table_direction(int index) {
  return unit_from_half_tangent(kTangents[((index % kTangentCount) + kTangentCount) % kTangentCount]);
}

Scene make_scene(const std::vector<ExactPoint>& polygon, const std::vector<Rational>& links,
                 std::vector<JointLimit> limits) {
  return Scene{"constructed", "", "", "<test>", Polygon(polygon), Chain(links, std::move(limits)), {}};
}

Constructed build_from_recipe(const std::vector<int>& recipe) {
  Cursor r(recipe);
  std::string how;
  // The polygon: a family member, rotated and shifted exactly, maybe reversed or mirrored.
  const int which = r.next(base_polygon_count());
  std::vector<ExactPoint> poly_pts = base_polygon(which);
  RigidMotion g{kTangents[r.next(kTangentCount)], pt(q(r.next(7) - 3, 2), q(r.next(7) - 3, 2))};
  poly_pts = apply(g, poly_pts);
  const bool reverse = r.next(2) == 1, mirror = r.next(2) == 1;
  if (reverse) std::reverse(poly_pts.begin(), poly_pts.end());
  if (mirror) {
    for (auto& p : poly_pts) p.x = -p.x;
  }
  how += "polygon " + std::to_string(which) + (reverse ? " reversed" : "") + (mirror ? " mirrored" : "");
  const Polygon poly(poly_pts);
  const std::size_t m = poly.size();

  // The start vertex p0: on a vertex, on an edge, or just outside an edge.
  ExactPoint p;
  const int start = r.next(3);
  if (start == 0) {
    p = poly.vertex(static_cast<std::size_t>(r.next(static_cast<int>(m))));
    how += "; start at a vertex";
  } else {
    const std::size_t i = static_cast<std::size_t>(r.next(static_cast<int>(m)));
    const Rational t = q(1 + r.next(7), 8);
    p = add(poly.vertex(i), t, sub(poly.vertex(i + 1), poly.vertex(i)));
    how += "; start on edge " + std::to_string(i);
    if (start == 2) {
      ExactPoint u = unit_towards(poly.vertex(i), poly.vertex(i + 1));
      ExactPoint outward = poly.orientation() > 0 ? pt(u.y, -u.x) : pt(-u.y, u.x);
      p = add(p, q(1 + r.next(4), 4), outward);
      how += " (offset outward)";
    }
  }

  const std::size_t n = 1 + static_cast<std::size_t>(r.next(4));
  std::vector<ExactPoint> vs{p};
  std::vector<Rational> lengths;
  std::optional<ExactPoint> prev_dir;
  for (std::size_t k = 0; k < n; ++k) {
    const Where at = locate(poly, p);
    ExactPoint d{};
    Rational len;
    const int move = r.next(8);
    const Rational random_len = q(1 + r.next(12), 4);
    bool done = false;
    if (move <= 1 && at.kind != Where::Free) {
      // Along an edge through p, towards one of its ends; stop there, short of it, or beyond it.
      std::size_t from, to;
      if (at.kind == Where::AtVertex) {
        from = at.index;
        to = r.next(2) == 0 ? poly.next(at.index) : poly.prev(at.index);
      } else {
        bool fwd = r.next(2) == 0;
        from = fwd ? at.index : poly.next(at.index);
        to = fwd ? poly.next(at.index) : at.index;
      }
      d = unit_towards(poly.vertex(from), poly.vertex(to));
      Rational to_end;
      is_rational_square(squared_distance(p, poly.vertex(to)), &to_end);
      const int stop = r.next(3);
      len = stop == 0 ? to_end : (stop == 1 ? random_len : to_end + random_len);
      how += "; along an edge";
      done = true;
    } else if (move == 2 && prev_dir) {
      d = *prev_dir;  // straight on (a straight joint)
      len = random_len;
      how += "; straight on";
      done = true;
    } else if (move == 4 || move == 5) {
      // A table direction, until the first point of A's boundary it reaches
      // (so the link arrives at A from outside, ending on an edge or a vertex).
      d = table_direction(r.next(kTangentCount));
      std::optional<Rational> best;
      for (std::size_t i = 0; i < m; ++i) {
        const ExactPoint e = sub(poly.vertex(i + 1), poly.vertex(i));
        const Rational denom = e.x * d.y - e.y * d.x;  // cross(e, d)
        if (denom == 0) continue;
        // p + L d on the line of edge i: cross(e, p + L d - a) = 0.
        const ExactPoint ap = sub(p, poly.vertex(i));
        const Rational hit = -(e.x * ap.y - e.y * ap.x) / denom;
        const ExactPoint x = add(p, hit, d);
        if (hit > 0 && sgn(dot_det(x, poly.vertex(i), poly.vertex(i + 1))) <= 0 && (!best || hit < *best)) best = hit;
      }
      if (best) {
        len = *best;
        how += "; to the boundary";
        done = true;
      }
    } else if (move == 6) {
      // Straight at a vertex of A, when the distance is rational.
      const std::size_t i = static_cast<std::size_t>(r.next(static_cast<int>(m)));
      if (poly.vertex(i) != p && is_rational_square(squared_distance(p, poly.vertex(i)), &len)) {
        d = unit_towards(p, poly.vertex(i));
        how += "; to vertex " + std::to_string(i);
        done = true;
      }
    } else if (move == 7 && at.kind == Where::OnEdge) {
      ExactPoint u = unit_towards(poly.vertex(at.index), poly.vertex(at.index + 1));
      d = poly.orientation() > 0 ? pt(u.y, -u.x) : pt(-u.y, u.x);
      len = random_len;
      how += "; outward";
      done = true;
    }
    if (!done) {
      d = table_direction(r.next(kTangentCount));
      len = random_len;
      how += "; turn";
    }
    if (len <= 0) len = random_len;
    p = add(p, len, d);
    vs.push_back(p);
    lengths.push_back(len);
    prev_dir = d;
  }
  return Constructed{make_scene(poly_pts, lengths), vs, how};
}

std::optional<std::vector<ExactPoint>> construct_on(const Scene& scene, const std::vector<int>& recipe, std::string* how) {
  Cursor r(recipe);
  const Polygon& poly = scene.polygon;
  const std::size_t m = poly.size(), n = scene.chain.links();
  auto len = [&](std::size_t k) -> const Rational& { return scene.chain.length(k); };
  std::vector<ExactPoint> d(n);
  for (auto& dk : d) dk = table_direction(r.next(kTangentCount));
  std::string text;
  // The anchor, affine in its place lambda: chain vertex `at` = base + lambda * along.
  const int anchor = r.next(4);
  std::size_t at = 0;
  ExactPoint base, along{Rational(0), Rational(0)};
  auto edge_vector = [&](std::size_t e) { return sub(poly.vertex(e + 1), poly.vertex(e)); };
  switch (anchor) {
    case 0:  // chain vertex at a vertex of A
      at = std::size_t(r.next(int(n + 1)));
      base = poly.vertex(std::size_t(r.next(int(m))));
      text = "vertex " + std::to_string(at) + " at A's vertex";
      break;
    case 1: {  // chain vertex on an edge
      at = std::size_t(r.next(int(n + 1)));
      const std::size_t e = std::size_t(r.next(int(m)));
      base = poly.vertex(e);
      along = edge_vector(e);
      text = "vertex " + std::to_string(at) + " on edge " + std::to_string(e);
      break;
    }
    case 2: {  // a vertex of A on link k: p_k = a - lambda l_k d_k
      const std::size_t k = std::size_t(r.next(int(n)));
      at = k;
      base = poly.vertex(std::size_t(r.next(int(m))));
      along = {-len(k) * d[k].x, -len(k) * d[k].y};
      text = "A's vertex on link " + std::to_string(k);
      break;
    }
    default: {  // link k along edge e, either way, its start on the edge
      const std::size_t k = std::size_t(r.next(int(n))), e = std::size_t(r.next(int(m)));
      Rational l;
      if (!is_rational_square(squared_distance(poly.vertex(e), poly.vertex(e + 1)), &l)) return std::nullopt;
      d[k] = unit_towards(poly.vertex(e), poly.vertex(e + 1));
      if (r.next(2) == 1) d[k] = {-d[k].x, -d[k].y};
      at = k;
      base = poly.vertex(e);
      along = edge_vector(e);
      text = "link " + std::to_string(k) + " along edge " + std::to_string(e);
    }
  }
  auto vertices_at = [&](const Rational& lambda) {
    std::vector<ExactPoint> v(n + 1);
    v[at] = add(base, lambda, along);
    for (std::size_t k = at; k < n; ++k) v[k + 1] = add(v[k], len(k), d[k]);
    for (std::size_t k = at; k-- > 0;) v[k] = add(v[k + 1], -len(k), d[k]);
    return v;
  };
  Rational lambda = q(1 + r.next(7), 8);
  const int second = anchor == 0 ? 0 : r.next(3);
  if (second != 0) {
    // c(lambda) = c0 + lambda c1, linear: solve c = 0.
    const std::vector<ExactPoint> v0 = vertices_at(Rational(0)), v1 = vertices_at(Rational(1));
    Rational c0, c1;
    if (second == 1) {  // chain vertex j on the line of edge e
      const std::size_t j = std::size_t(r.next(int(n + 1))), e = std::size_t(r.next(int(m)));
      c0 = orientation_det(poly.vertex(e), poly.vertex(e + 1), v0[j]);
      c1 = orientation_det(poly.vertex(e), poly.vertex(e + 1), v1[j]) - c0;
      text += ", vertex " + std::to_string(j) + " on the line of edge " + std::to_string(e);
    } else {  // A's vertex a on the line of link k
      const std::size_t k = std::size_t(r.next(int(n))), a = std::size_t(r.next(int(m)));
      c0 = orientation_det(v0[k], v0[k + 1], poly.vertex(a));
      c1 = orientation_det(v1[k], v1[k + 1], poly.vertex(a)) - c0;
      text += ", A's vertex " + std::to_string(a) + " on the line of link " + std::to_string(k);
    }
    if (c1 == 0) return std::nullopt;
    lambda = -c0 / c1;
  }
  if (how) *how = text;
  return vertices_at(lambda);
}

}  // namespace csgen::testing

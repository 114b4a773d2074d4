#include "csgen/motion/constraint_system.h"

#include <algorithm>
#include <map>

namespace csgen {
namespace {

bool contains(const std::vector<std::size_t>& v, std::size_t x) { return std::find(v.begin(), v.end(), x) != v.end(); }
void add_unique(std::vector<std::size_t>& v, std::size_t x) {
  if (!contains(v, x)) v.push_back(x);
}

bool exactly_collinear(const Polygon& poly, std::size_t a, std::size_t b, std::size_t c) {
  return sgn(orientation_det(poly.vertex(a), poly.vertex(b), poly.vertex(c))) == 0;
}

std::string a_name(std::size_t i) { return "A's v" + std::to_string(i); }

}  // namespace

std::size_t IncidenceStructure::line_through(const Polygon& poly, std::size_t a, std::size_t b) {
  for (std::size_t l = 0; l < lines_.size(); ++l) {
    if (contains(lines_[l].a_on, a) && contains(lines_[l].a_on, b)) return l;
  }
  Line line{a, b, {}, {}, {}};
  for (std::size_t i = 0; i < poly.size(); ++i) {
    if (i == a || i == b || exactly_collinear(poly, a, b, i)) line.a_on.push_back(i);
  }
  lines_.push_back(std::move(line));
  return lines_.size() - 1;
}

IncidenceStructure::IncidenceStructure(const Scene& scene, const ContactFormation& cf)
    : pinned_(scene.chain.vertex_count(), -1), derived_(scene.chain.vertex_count(), -1) {
  const Polygon& poly = scene.polygon;
  using Type = PrincipalContact::Type;
  // 1. Pins (v-v).
  for (const auto& pc : cf) {
    if (pc.type() != Type::VV) continue;
    int& pin = pinned_[static_cast<std::size_t>(pc.b.index)];
    if (pin >= 0 && pin != pc.a.index) {
      contradictions_.push_back("chain vertex v" + std::to_string(pc.b.index) + " pinned to two vertices of A");
    }
    pin = pc.a.index;
  }
  // 2. Edge lines with the chain vertices the e-v and e-e contacts put on them.
  for (const auto& pc : cf) {
    if (pc.a.is_vertex()) continue;
    const std::size_t i = static_cast<std::size_t>(pc.a.index);
    Line& line = lines_[line_through(poly, i, poly.next(i))];
    line.sources.push_back(to_string(pc));
    if (pc.b.is_vertex()) {
      add_unique(line.b_on, static_cast<std::size_t>(pc.b.index));
    } else {
      add_unique(line.b_on, static_cast<std::size_t>(pc.b.index));
      add_unique(line.b_on, static_cast<std::size_t>(pc.b.index + 1));
    }
  }
  // 3. v-e contacts, grouped by link: the link's line passes through them.
  std::map<std::size_t, std::vector<std::size_t>> through;  // link -> A vertices on its line
  std::map<std::size_t, std::vector<std::string>> through_pcs;
  for (const auto& pc : cf) {
    if (pc.type() != Type::VE) continue;
    through[static_cast<std::size_t>(pc.b.index)].push_back(static_cast<std::size_t>(pc.a.index));
    through_pcs[static_cast<std::size_t>(pc.b.index)].push_back(to_string(pc));
  }
  for (auto& [k, verts] : through) {
    // Points known on the link's line: its A vertices and pinned ends.
    std::vector<std::size_t> known = verts;
    for (std::size_t end : {k, k + 1}) {
      if (pinned_[end] >= 0) add_unique(known, static_cast<std::size_t>(pinned_[end]));
    }
    // Does an existing line already carry both ends of the link?
    int carrier = -1;
    for (std::size_t l = 0; l < lines_.size(); ++l) {
      if ((contains(lines_[l].b_on, k) || (pinned_[k] >= 0 && contains(lines_[l].a_on, std::size_t(pinned_[k])))) &&
          (contains(lines_[l].b_on, k + 1) ||
           (pinned_[k + 1] >= 0 && contains(lines_[l].a_on, std::size_t(pinned_[k + 1]))))) {
        carrier = static_cast<int>(l);
        break;
      }
    }
    if (carrier < 0 && known.size() >= 2) {
      // Two A points on the link's line determine it: both ends lie on that line.
      carrier = static_cast<int>(line_through(poly, known[0], known[1]));
      Line& line = lines_[static_cast<std::size_t>(carrier)];
      add_unique(line.b_on, k);
      add_unique(line.b_on, k + 1);
      for (const auto& s : through_pcs[k]) line.sources.push_back(s);
    }
    for (std::size_t idx = 0; idx < verts.size(); ++idx) {
      const std::size_t a = verts[idx];
      if (carrier >= 0) {
        const Line& line = lines_[static_cast<std::size_t>(carrier)];
        if (contains(line.a_on, a)) {
          redundant_.push_back(through_pcs[k][idx] + ": link e" + std::to_string(k) + " lies on the line through " +
                               a_name(line.a0) + " and " + a_name(line.a1) + ", which contains " + a_name(a));
          continue;
        }
        contradictions_.push_back(through_pcs[k][idx] + ": link e" + std::to_string(k) + " lies on a line missing " +
                                  a_name(a));
      }
      link_lines_.push_back({k, a});
    }
  }
  // 4. A chain vertex on two different lines sits at their intersection; when
  //    that is a vertex of A, the equations put it there.
  for (std::size_t j = 0; j < pinned_.size(); ++j) {
    if (pinned_[j] >= 0) continue;
    std::vector<const Line*> on;
    for (const auto& line : lines_) {
      if (contains(line.b_on, j)) on.push_back(&line);
    }
    for (std::size_t u = 0; u < on.size() && derived_[j] < 0; ++u) {
      for (std::size_t w = u + 1; w < on.size() && derived_[j] < 0; ++w) {
        for (std::size_t a : on[u]->a_on) {
          if (contains(on[w]->a_on, a)) derived_[j] = static_cast<int>(a);  // distinct lines share at most one point
        }
      }
    }
  }
  // 5. Pinned chain vertices on a line: implied when the pin point is on it.
  for (auto& line : lines_) {
    for (std::size_t j : line.b_on) {
      if (pinned_[j] < 0) continue;
      if (contains(line.a_on, static_cast<std::size_t>(pinned_[j]))) {
        redundant_.push_back("chain v" + std::to_string(j) + " pinned to " + a_name(std::size_t(pinned_[j])) +
                             " lies on the line through " + a_name(line.a0) + " and " + a_name(line.a1));
      } else {
        contradictions_.push_back("chain v" + std::to_string(j) + " pinned to " + a_name(std::size_t(pinned_[j])) +
                                  ", off the line through " + a_name(line.a0) + " and " + a_name(line.a1));
      }
    }
  }
  // Every query is a table lookup (the box classification asks thousands).
  a_count_ = poly.size();
  points_ = a_count_ + pinned_.size();
  if (points_ > 40) return;  // large scenes: no table, each query walks the lines
  // The triples collinear_from_lines accepts, marked from its three cases
  // instead of asking it points^3 times: two of the points one point by
  // the equations (the same id, or both canonical to one A vertex); all
  // three on one forced line; all three on one link line.
  collinear_.assign((points_ * points_ * points_ + 63) / 64, 0);
  auto ref = [&](std::size_t id) { return id < a_count_ ? PointRef::a(id) : PointRef::b(id - a_count_); };
  std::vector<PointRef> canon;
  for (std::size_t x = 0; x < points_; ++x) canon.push_back(canonical(ref(x)));
  for (std::size_t x = 0; x < points_; ++x)
    for (std::size_t y = 0; y < points_; ++y) {
      if (!(canon[x] == canon[y])) continue;
      for (std::size_t z = 0; z < points_; ++z) {
        set_collinear(x, y, z);
        set_collinear(x, z, y);
        set_collinear(z, x, y);
      }
    }
  auto mark_triples = [&](auto&& on) {
    std::vector<std::size_t> ids;
    for (std::size_t x = 0; x < points_; ++x)
      if (on(ref(x))) ids.push_back(x);
    for (std::size_t x : ids)
      for (std::size_t y : ids)
        for (std::size_t z : ids) set_collinear(x, y, z);
  };
  for (const auto& l : lines_) mark_triples([&](PointRef p) { return on_line(l, p); });
  for (const auto& ll : link_lines_) {
    const PointRef end0 = canonical(PointRef::b(ll.link)), end1 = canonical(PointRef::b(ll.link + 1));
    mark_triples([&](PointRef p) {
      const PointRef c = canonical(p);
      return c == end0 || c == end1 || c == PointRef::a(ll.a_vertex);
    });
  }
}

bool IncidenceStructure::on_line(const Line& l, PointRef p) const {
  PointRef c = canonical(p);
  if (c.body == PointRef::Body::A) return contains(l.a_on, static_cast<std::size_t>(c.index));
  return contains(l.b_on, static_cast<std::size_t>(c.index));
}

bool IncidenceStructure::collinear_from_lines(PointRef p, PointRef q, PointRef r) const {
  PointRef cp = canonical(p), cq = canonical(q), cr = canonical(r);
  if (cp == cq || cq == cr || cp == cr) return true;
  for (const auto& l : lines_) {
    if (on_line(l, p) && on_line(l, q) && on_line(l, r)) return true;
  }
  for (const auto& ll : link_lines_) {
    auto on = [&](PointRef x) {
      PointRef c = canonical(x);
      return c == canonical(PointRef::b(ll.link)) || c == canonical(PointRef::b(ll.link + 1)) ||
             c == PointRef::a(ll.a_vertex);
    };
    if (on(p) && on(q) && on(r)) return true;
  }
  return false;
}

bool IncidenceStructure::forces_outside_open_segment(PointRef x, PointRef a, PointRef b) const {
  if (x.body != PointRef::Body::B || a.body != PointRef::Body::A || b.body != PointRef::Body::A) return false;
  const PointRef cx = canonical(x);
  if (cx.body == PointRef::Body::A) return false;  // located at a vertex: the signs decide
  for (const auto& l : lines_) {
    if (!contains(l.b_on, static_cast<std::size_t>(x.index))) continue;
    const bool has_a = contains(l.a_on, static_cast<std::size_t>(a.index));
    const bool has_b = contains(l.a_on, static_cast<std::size_t>(b.index));
    if (has_a != has_b) return true;
  }
  return false;
}

namespace {
// |p(k+1) - pk|^2 - l^2: the same row in every system of the chain, built
// once per thread and link (copies share their terms: a search keeps a
// system for every CF it hypothesizes, and these rows were half of their
// memory). The cache is bounded, for processes that build many scenes.
QuadraticPolynomial link_length_polynomial(std::size_t k, const Rational& length_squared) {
  thread_local std::map<std::pair<std::size_t, Rational>, QuadraticPolynomial> built;
  auto key = std::make_pair(k, length_squared);
  if (auto it = built.find(key); it != built.end()) return it->second;
  if (built.size() >= 256) built.clear();
  QuadraticPolynomial p = squared_distance_polynomial(AffinePoint::chain_vertex(k), AffinePoint::chain_vertex(k + 1));
  p.add_constant(-length_squared);
  return built.emplace(std::move(key), std::move(p)).first->second;
}
}  // namespace

ConstraintSystem::ConstraintSystem(const Scene& scene, const ContactFormation& cf)
    : cf_(cf), incidences_(scene, cf), variables_(2 * scene.chain.vertex_count()) {
  const Polygon& poly = scene.polygon;
  const Chain& chain = scene.chain;
  auto a_point = [&](std::size_t i) { return AffinePoint::fixed(poly.vertex(i).x, poly.vertex(i).y); };
  // Link lengths, unless both ends are pinned at exactly the right distance.
  for (std::size_t k = 0; k < chain.links(); ++k) {
    int pk = incidences_.pinned_to(k), pk1 = incidences_.pinned_to(k + 1);
    if (pk >= 0 && pk1 >= 0 &&
        squared_distance(poly.vertex(std::size_t(pk)), poly.vertex(std::size_t(pk1))) == chain.length_squared(k)) {
      continue;  // both ends pinned, length already right: the equation is implied
    }
    equations_.push_back({link_length_polynomial(k, chain.length_squared(k)), "length e" + std::to_string(k)});
  }
  // Pins: two linear equations each.
  for (std::size_t j = 0; j < chain.vertex_count(); ++j) {
    int a = incidences_.pinned_to(j);
    if (a < 0) continue;
    const std::string pc = "v" + std::to_string(a) + "-v" + std::to_string(j);
    QuadraticPolynomial px, py;
    px.add_linear(x_var(j), Rational(1));
    px.add_constant(-poly.vertex(std::size_t(a)).x);
    py.add_linear(y_var(j), Rational(1));
    py.add_constant(-poly.vertex(std::size_t(a)).y);
    equations_.push_back({std::move(px), pc + " x"});
    equations_.push_back({std::move(py), pc + " y"});
  }
  // Chain vertices on lines through two A vertices (unpinned, or pinned off the line).
  for (const auto& line : incidences_.lines()) {
    for (std::size_t j : line.b_on) {
      int pin = incidences_.pinned_to(j);
      if (pin >= 0 && std::find(line.a_on.begin(), line.a_on.end(), std::size_t(pin)) != line.a_on.end()) continue;
      equations_.push_back({orientation_polynomial(a_point(line.a0), a_point(line.a1), AffinePoint::chain_vertex(j)),
                            "v" + std::to_string(j) + " on line v" + std::to_string(line.a0) + "v" +
                                std::to_string(line.a1)});
    }
  }
  // A vertices on a link's line.
  for (const auto& ll : incidences_.link_lines()) {
    equations_.push_back({orientation_polynomial(AffinePoint::chain_vertex(ll.link), AffinePoint::chain_vertex(ll.link + 1),
                                                 a_point(ll.a_vertex)),
                          "v" + std::to_string(ll.a_vertex) + " on link e" + std::to_string(ll.link)});
  }
}

Slice coordinate_slice(int variable, const Rational& value) {
  Slice s;
  s.kind = Slice::Kind::Linear;
  s.poly.add_linear(variable, Rational(1));
  s.poly.add_constant(-value);
  s.value = value;
  s.variable = variable;
  s.label = std::string(variable % 2 == 0 ? "x" : "y") + std::to_string(variable / 2) + " = " + to_exact_string(value);
  return s;
}

Slice linear_slice(const std::vector<std::pair<int, Rational>>& coefficients, const Rational& value) {
  Slice s;
  s.kind = Slice::Kind::Linear;
  for (const auto& [v, c] : coefficients) s.poly.add_linear(v, c);
  s.poly.add_constant(-value);
  s.value = value;
  s.label = s.poly.to_string() + " = 0";
  return s;
}

Slice joint_half_tangent_slice(const Chain& chain, std::size_t joint, const Rational& t) {
  // tan(theta/2) = sin/(1 + cos) = cross(u, w) / (|u||w| + u.w), |u||w| = l(j-1) l(j).
  AffinePoint prev = AffinePoint::chain_vertex(joint - 1), mid = AffinePoint::chain_vertex(joint),
              next = AffinePoint::chain_vertex(joint + 1);
  AffineForm ux = mid.x - prev.x, uy = mid.y - prev.y, wx = next.x - mid.x, wy = next.y - mid.y;
  QuadraticPolynomial cross = product(ux, wy) - product(uy, wx);
  QuadraticPolynomial dot = product(ux, wx) + product(uy, wy);
  QuadraticPolynomial denom = dot;
  denom.add_constant(chain.length(joint - 1) * chain.length(joint));
  Slice s;
  s.kind = Slice::Kind::JointHalfTangent;
  s.poly = cross - scale(denom, t);
  s.joint = static_cast<int>(joint);
  s.value = t;
  s.label = "tan(theta" + std::to_string(joint) + "/2) = " + to_exact_string(t);
  return s;
}

SquareSystem make_square(const ConstraintSystem& system, const std::vector<Slice>& slices) {
  SquareSystem sq;
  for (const auto& e : system.equations()) sq.rows.push_back(e.poly);
  for (const auto& s : slices) sq.rows.push_back(s.poly);
  return sq;
}

}  // namespace csgen

#include "csgen/motion/pc_change.h"

#include "csgen/kernel/sign.h"

#include <algorithm>
#include <functional>

#include "csgen/motion/constraint_system.h"
#include "csgen/topology/neighbours.h"

namespace csgen {
namespace {

using Type = PrincipalContact::Type;

int category_of(const PrincipalContact& from, const PrincipalContact& to) {
  const Type f = from.type(), t = to.type();
  if (f == Type::VE && t == Type::EE) return 1;
  if (f == Type::EE && t == Type::VE) return 2;
  if (f == Type::EV && t == Type::EE) return 3;
  if (f == Type::EE && t == Type::EV) return 4;
  if (f == Type::VV && t == Type::EV) return 5;
  if (f == Type::EV && t == Type::VV) return 6;
  if (f == Type::VE && t == Type::VV) return 7;
  if (f == Type::VV && t == Type::VE) return 8;
  return 0;
}

std::size_t idx(const Element& e) { return static_cast<std::size_t>(e.index); }

AffinePoint a_point(const Scene& s, std::size_t i) {
  return AffinePoint::fixed(s.polygon.vertex(i).x, s.polygon.vertex(i).y);
}
AffinePoint b_point(std::size_t j) { return AffinePoint::chain_vertex(j); }

// cross(u, w) for u a fixed vector and w an affine vector difference.
QuadraticPolynomial cross_poly(const AffinePoint& u0, const AffinePoint& u1, const AffinePoint& w0, const AffinePoint& w1) {
  return product(u1.x - u0.x, w1.y - w0.y) - product(u1.y - u0.y, w1.x - w0.x);
}
QuadraticPolynomial dot_poly(const AffinePoint& u0, const AffinePoint& u1, const AffinePoint& w0, const AffinePoint& w1) {
  return product(u1.x - u0.x, w1.x - w0.x) + product(u1.y - u0.y, w1.y - w0.y);
}

// The other end of link k from chain vertex j.
std::size_t other_end(std::size_t k, std::size_t j) { return j == k ? k + 1 : k; }

}  // namespace

std::string describe(const PcChange& c) {
  switch (c.action) {
    case PcChange::Action::Keep: return "keep " + to_string(c.from);
    case PcChange::Action::Remove: return "remove " + to_string(c.from);
    case PcChange::Action::Change:
      return to_string(c.from) + " -> " + to_string(c.to) + " (category " + std::to_string(c.category) + ")";
  }
  return "?";
}

int ChangeAssignment::ups() const {
  return int(std::count_if(changes.begin(), changes.end(), [](const PcChange& c) { return c.up(); }));
}
int ChangeAssignment::downs() const {
  return int(std::count_if(changes.begin(), changes.end(), [](const PcChange& c) { return c.down(); }));
}

std::string to_string(ChangeAssignment::Direction d) {
  switch (d) {
    case ChangeAssignment::Direction::Arrival: return "arrival";
    case ChangeAssignment::Direction::Departure: return "departure";
    case ChangeAssignment::Direction::Mixed: return "mixed";
  }
  return "?";
}

std::vector<ChangeAssignment> change_assignments(const Scene& scene, const ContactFormation& cf_i,
                                                 const ContactFormation& cf_j) {
  std::vector<PrincipalContact> gained, lost;
  for (const auto& pc : cf_j) {
    if (!cf_i.contains(pc)) gained.push_back(pc);
  }
  for (const auto& pc : cf_i) {
    if (!cf_j.contains(pc)) lost.push_back(pc);
  }
  std::vector<ChangeAssignment> out;
  std::vector<int> source(gained.size(), -1);
  std::vector<bool> used(lost.size(), false);
  std::function<void(std::size_t)> match = [&](std::size_t g) {
    if (g == gained.size()) {
      ChangeAssignment a;
      for (const auto& pc : cf_i) {
        PcChange c;
        c.from = pc;
        auto it = std::find(lost.begin(), lost.end(), pc);
        if (it == lost.end()) {
          c.action = PcChange::Action::Keep;
        } else {
          const int li = int(it - lost.begin());
          auto gi = std::find(source.begin(), source.end(), li);
          if (gi == source.end()) {
            c.action = PcChange::Action::Remove;
          } else {
            c.action = PcChange::Action::Change;
            c.to = gained[std::size_t(gi - source.begin())];
            c.category = category_of(c.from, c.to);
          }
        }
        a.changes.push_back(c);
      }
      const bool any_up = a.ups() > 0, any_down = a.downs() > 0;
      a.direction = any_up && any_down ? ChangeAssignment::Direction::Mixed
                    : any_up           ? ChangeAssignment::Direction::Arrival
                                       : ChangeAssignment::Direction::Departure;
      out.push_back(std::move(a));
      return;
    }
    for (std::size_t l = 0; l < lost.size(); ++l) {
      if (used[l] || !are_neighbouring_pcs(scene, lost[l], gained[g])) continue;
      used[l] = true;
      source[g] = int(l);
      match(g + 1);
      used[l] = false;
      source[g] = -1;
    }
  };
  match(0);
  return out;
}

ArrivalProgress arrival_progress(const Scene& scene, const PcChange& c) {
  const Polygon& poly = scene.polygon;
  ArrivalProgress p;
  switch (c.category) {
    case 7: {  // a on link k slides to the link's end vt
      const std::size_t a = idx(c.from.a), k = idx(c.from.b), t = idx(c.to.b);
      p.phi = dot_poly(b_point(k), a_point(scene, a), b_point(k), b_point(k + 1));
      p.target = t == k + 1 ? scene.chain.length_squared(k) : Rational(0);
      p.label = "progress of A.v" + std::to_string(a) + " along link e" + std::to_string(k);
      break;
    }
    case 1: {  // link k through a turns until parallel to the edge e (e bounded by a)
      const std::size_t e = idx(c.to.a), k = idx(c.from.b);
      p.phi = cross_poly(a_point(scene, e), a_point(scene, poly.next(e)), b_point(k), b_point(k + 1));
      p.target = 0;
      p.label = "turn of link e" + std::to_string(k) + " to A's edge e" + std::to_string(e);
      break;
    }
    case 6: {  // chain vertex j on edge e slides to its end vertex v
      const std::size_t e = idx(c.from.a), j = idx(c.from.b), v = idx(c.to.a);
      p.phi = dot_poly(a_point(scene, e), b_point(j), a_point(scene, e), a_point(scene, poly.next(e)));
      p.target = v == e ? Rational(0) : poly.edge_length_squared(e);
      p.label = "progress of B.v" + std::to_string(j) + " along A's edge e" + std::to_string(e);
      break;
    }
    case 3: {  // link k turns about its end j on edge e until its other end is on e's line
      const std::size_t e = idx(c.from.a), j = idx(c.from.b), k = idx(c.to.b);
      p.phi = cross_poly(a_point(scene, e), a_point(scene, poly.next(e)), a_point(scene, e), b_point(other_end(k, j)));
      p.target = 0;
      p.label = "turn of link e" + std::to_string(k) + " about B.v" + std::to_string(j) + " to A's edge e" + std::to_string(e);
      break;
    }
    default: break;
  }
  return p;
}

ContactFormation with_changes(const ChangeAssignment& a, const std::vector<std::size_t>& applied) {
  std::vector<PrincipalContact> pcs;
  for (std::size_t k = 0; k < a.changes.size(); ++k) {
    const PcChange& c = a.changes[k];
    const bool made = std::find(applied.begin(), applied.end(), k) != applied.end();
    if (!made || c.action == PcChange::Action::Keep) pcs.push_back(c.from);
    else if (c.action == PcChange::Action::Change) pcs.push_back(c.to);
  }
  return ContactFormation(pcs);
}

std::optional<std::vector<std::size_t>> driving_changes(const Scene& scene, const ConstraintSystem& sys_i,
                                                        const ConstraintSystem& sys_j, const ChangeAssignment& a,
                                                        std::string& why) {
  std::vector<std::size_t> ups;
  for (std::size_t k = 0; k < a.changes.size(); ++k)
    if (a.changes[k].up()) ups.push_back(k);
  const int dim_j = sys_j.dimension();
  const int lost = sys_i.dimension() - dim_j;
  if (lost <= 0) {
    why = "CF_j's manifold has as many dimensions as CF_i's (" + std::to_string(dim_j) + "): no arrival reaches it";
    return std::nullopt;
  }
  if (std::size_t(lost) >= ups.size()) return ups;
  // Subsets of `lost` up changes in lexicographic order; the CF after only
  // their changes (the others' from-PCs kept) must have CF_j's dimension.
  std::vector<std::size_t> pick;
  std::optional<std::vector<std::size_t>> found;
  std::function<void(std::size_t)> choose = [&](std::size_t from) {
    if (found) return;
    if (pick.size() == std::size_t(lost)) {
      if (ConstraintSystem(scene, with_changes(a, pick)).dimension() == dim_j) found = pick;
      return;
    }
    for (std::size_t u = from; u < ups.size(); ++u) {
      pick.push_back(ups[u]);
      choose(u + 1);
      pick.pop_back();
    }
  };
  choose(0);
  if (!found) {
    why = std::to_string(ups.size()) + " changes lose " + std::to_string(lost) +
          " dimension(s), and no " + std::to_string(lost) + " of them alone reach CF_j's dimension";
  }
  return found;
}

std::optional<TurnPivot> turn_pivot(const Scene& scene, const PcChange& c) {
  if (c.action != PcChange::Action::Change) return std::nullopt;
  if (c.category == 1) {
    const std::size_t a = idx(c.from.a), k = idx(c.from.b);
    return TurnPivot{dot_poly(b_point(k), a_point(scene, a), b_point(k), b_point(k + 1)),
                     scene.chain.length_squared(k) * ratio(1, 2)};
  }
  if (c.category == 3) {
    const std::size_t e = idx(c.from.a), j = idx(c.from.b);
    return TurnPivot{dot_poly(a_point(scene, e), b_point(j), a_point(scene, e), a_point(scene, scene.polygon.next(e))),
                     scene.polygon.edge_length_squared(e) * ratio(1, 2)};
  }
  return std::nullopt;
}

DepartureProgress departure_progress(const Scene& scene, const PcChange& c) {
  const Polygon& poly = scene.polygon;
  const Sign inward = poly.orientation() > 0 ? Sign::Positive : Sign::Negative;
  const int outward = inward == Sign::Positive ? -1 : 1;  // sign of cross(e, p - ea) outside A
  DepartureProgress d;
  auto add = [&](QuadraticPolynomial phi, Rational start, int direction) {
    d.phi.push_back(std::move(phi));
    d.start.push_back(std::move(start));
    d.direction.push_back(direction);
  };
  if (c.action == PcChange::Action::Remove) {
    const PrincipalContact& pc = c.from;
    d.label = "lift-off of " + to_string(pc);
    switch (pc.type()) {
      case Type::VE: {
        const std::size_t a = idx(pc.a), k = idx(pc.b);
        add(cross_poly(b_point(k), b_point(k + 1), b_point(k), a_point(scene, a)), Rational(0), 0);
        break;
      }
      case Type::EV: {
        const std::size_t e = idx(pc.a), j = idx(pc.b);
        add(cross_poly(a_point(scene, e), a_point(scene, poly.next(e)), a_point(scene, e), b_point(j)), Rational(0), outward);
        break;
      }
      case Type::EE: {
        const std::size_t e = idx(pc.a), k = idx(pc.b);
        for (std::size_t j : {k, k + 1}) {
          add(cross_poly(a_point(scene, e), a_point(scene, poly.next(e)), a_point(scene, e), b_point(j)), Rational(0), outward);
        }
        break;
      }
      case Type::VV: {
        const std::size_t a = idx(pc.a), j = idx(pc.b);
        QuadraticPolynomial px, py;
        px.add_linear(x_var(j), Rational(1));
        px.add_constant(-poly.vertex(a).x);
        py.add_linear(y_var(j), Rational(1));
        py.add_constant(-poly.vertex(a).y);
        add(px, Rational(0), 0);
        add(py, Rational(0), 0);
        break;
      }
    }
    return d;
  }
  d.label = "departure " + describe(c);
  switch (c.category) {
    case 8: {  // a = vt slides into link k
      const std::size_t a = idx(c.from.a), t = idx(c.from.b), k = idx(c.to.b);
      const bool at_far_end = t == k + 1;
      add(dot_poly(b_point(k), a_point(scene, a), b_point(k), b_point(k + 1)),
          at_far_end ? scene.chain.length_squared(k) : Rational(0), at_far_end ? -1 : 1);
      break;
    }
    case 5: {  // pj = v slides into edge e (e bounded by v)
      const std::size_t v = idx(c.from.a), j = idx(c.from.b), e = idx(c.to.a);
      const bool at_start = v == e;
      add(dot_poly(a_point(scene, e), b_point(j), a_point(scene, e), a_point(scene, poly.next(e))),
          at_start ? Rational(0) : poly.edge_length_squared(e), at_start ? 1 : -1);
      break;
    }
    case 2: {  // link k on edge e tilts about A's vertex v (the link keeps passing v)
      const std::size_t e = idx(c.from.a), k = idx(c.from.b);
      add(cross_poly(a_point(scene, e), a_point(scene, poly.next(e)), b_point(k), b_point(k + 1)), Rational(0), 0);
      break;
    }
    case 4: {  // link k on edge e turns about its end j on e; the other end leaves to the exterior
      const std::size_t e = idx(c.from.a), k = idx(c.from.b), j = idx(c.to.b);
      add(cross_poly(a_point(scene, e), a_point(scene, poly.next(e)), a_point(scene, e), b_point(other_end(k, j))),
          Rational(0), outward);
      break;
    }
    default: break;
  }
  return d;
}

}  // namespace csgen

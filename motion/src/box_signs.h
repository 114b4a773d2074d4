#pragma once
// Private: the box sign source over an interval number type NT (Interval or
// MpfiInterval). Includes CGAL through interval.h; keep it in motion/src.

#include <algorithm>
#include <array>
#include <type_traits>
#include <set>
#include <tuple>

#include "csgen/kernel/first_order_form.h"
#include "csgen/kernel/interval.h"
#include "csgen/kernel/mpfi_interval.h"
#include "csgen/motion/box_classification.h"

namespace csgen {
// A first-order form's certified sign over its piece: that of its range.
inline Sign sign_of(const FirstOrderForm<Interval>& f) { return sign_of(f.range()); }
}  // namespace csgen

namespace csgen::detail {

template <class NT>
struct NumberOps;
// kDouble: the type's values have a double interval enclosure (range()),
// which takes A's vertices from their double bounds and filters joint-limit
// comparisons before MPFI's atan2.
template <>
struct NumberOps<Interval> {
  static constexpr bool kDouble = true;
  static Interval from_interval(const Interval& v) { return v; }
  static Interval range(const Interval& v) { return v; }
  static Interval make(const Rational& q, int) { return to_interval(q); }
  static Interval hull(const Rational& lo, const Rational& hi, int) {
    return Interval(to_interval(lo).inf(), to_interval(hi).sup());
  }
  static MpfiInterval to_mpfi(const Interval& v) { return MpfiInterval(v.inf(), v.sup(), 64); }
  static bool certainly_less(const Interval& a, const Interval& b) { return a.sup() < b.inf(); }
  static double lower(const Interval& v) { return v.inf(); }
  static double upper(const Interval& v) { return v.sup(); }
};
// A path piece's coordinates as first-order forms in s (a tube: centre +
// sigma tangent +- radius): the predicates' variation along the piece stays
// tied to sigma. Comparisons are per configuration (a - b over the piece).
using TubeForm = FirstOrderForm<Interval>;
template <>
struct NumberOps<TubeForm> {
  static constexpr bool kDouble = true;
  static TubeForm from_interval(const Interval& v) { return TubeForm::constant(v); }
  static Interval range(const TubeForm& v) { return v.range(); }
  static TubeForm make(const Rational& q, int) { return TubeForm::constant(to_interval(q)); }
  static TubeForm hull(const Rational& lo, const Rational& hi, int) {
    return TubeForm::constant(Interval(to_interval(lo).inf(), to_interval(hi).sup()));
  }
  static MpfiInterval to_mpfi(const TubeForm& v) {
    const Interval r = v.range();
    return MpfiInterval(r.inf(), r.sup(), 64);
  }
  static bool certainly_less(const TubeForm& a, const TubeForm& b) { return (a - b).range().sup() < 0; }
  static double lower(const TubeForm& v) { return v.range().inf(); }
  static double upper(const TubeForm& v) { return v.range().sup(); }
};
template <>
struct NumberOps<MpfiInterval> {
  static constexpr bool kDouble = false;
  static MpfiInterval make(const Rational& q, int bits) { return MpfiInterval(q, bits); }
  static MpfiInterval hull(const Rational& lo, const Rational& hi, int bits) { return MpfiInterval(lo, hi, bits); }
  static MpfiInterval to_mpfi(const MpfiInterval& v) { return v; }
  // (upper() rounds up, lower() down: a strict comparison of them is safe)
  static bool certainly_less(const MpfiInterval& a, const MpfiInterval& b) { return a.upper() < b.lower(); }
  static double lower(const MpfiInterval& v) { return v.lower(); }
  static double upper(const MpfiInterval& v) { return v.upper(); }
};

// The changing end of a path piece: predicates that vanish there (forced by
// `structure`, the CF at that end) get their sign from the mean value form,
// p(q(s)) = p(q(end)) + p'(xi) (s - end) = p'(xi) (s - end), using an
// enclosure of q'(s) over the piece. side = +1: the end is s = 1 (the piece
// lies before it, sign = -sign(p')); side = -1: the end is s = 0 (sign(p')).
template <class NT>
struct MeanValueEnd {
  const IncidenceStructure* structure = nullptr;
  std::vector<Point2<NT>> velocity;  // enclosure of d/ds of each chain vertex
  int side = 0;
  // The chain's vertices at the end, when known exactly (a departure that
  // leaves an exact state at once): predicates that vanish there get the
  // mean value form as well, though the end's equations do not force them
  // (a joint exactly at A's vertex by the lengths, not by a v-v contact).
  const std::vector<ExactPoint>* exact = nullptr;

  const ExactPoint& exact_at(const Polygon& poly, PointRef p) const {
    return p.body == PointRef::Body::A ? poly.vertex(std::size_t(p.index)) : (*exact)[std::size_t(p.index)];
  }
  bool zero_orientation(const Polygon& poly, PointRef p, PointRef q, PointRef r) const {
    return structure->forces_collinear(p, q, r) ||
           (exact && sgn(orientation_det(exact_at(poly, p), exact_at(poly, q), exact_at(poly, r))) == 0);
  }
  bool zero_dot(const Polygon& poly, PointRef apex, PointRef q, PointRef r) const {
    return structure->forces_coincident(apex, q) || structure->forces_coincident(apex, r) ||
           (exact && sgn(dot_det(exact_at(poly, apex), exact_at(poly, q), exact_at(poly, r))) == 0);
  }
  bool coincident(const Polygon& poly, PointRef p, PointRef q) const {
    if (structure->forces_coincident(p, q)) return true;
    if (!exact) return false;
    const ExactPoint &a = exact_at(poly, p), &b = exact_at(poly, q);
    return a.x == b.x && a.y == b.y;
  }
};

// A fact the equations force, kept compact until it is printed.
struct ForcedFact {
  int kind;  // 0 orientation zero, 1 dot zero, 2 coincide, 3 straight joint
  int p[3];
  auto operator<=>(const ForcedFact&) const = default;
};

template <class NT>
class BoxSigns {
 public:
  BoxSigns(const Scene& scene, const IncidenceStructure& inc, const Box& box, int bits,
           const MeanValueEnd<NT>* end = nullptr, bool record_facts = true)
      : scene_(&scene), inc_(&inc), end_(end), record_facts_(record_facts) {
    set_a(bits);
    for (std::size_t j = 0; j < scene.chain.vertex_count(); ++j) {
      b_.push_back({NumberOps<NT>::hull(box.lo[2 * j], box.hi[2 * j], bits),
                    NumberOps<NT>::hull(box.lo[2 * j + 1], box.hi[2 * j + 1], bits)});
    }
    resolve_points();
  }
  // Chain vertices given directly as intervals (a float configuration's tiny box).
  BoxSigns(const Scene& scene, const IncidenceStructure& inc, std::vector<Point2<NT>> chain, bool record_facts,
           const MeanValueEnd<NT>* end = nullptr)
      : scene_(&scene), inc_(&inc), end_(end), record_facts_(record_facts), b_(std::move(chain)) {
    set_a(53);
    resolve_points();
  }

  const Polygon& polygon() const { return scene_->polygon; }
  const Chain& chain() const { return scene_->chain; }
  PredicateTally& tally() { return tally_; }
  const std::set<ForcedFact>& facts() const { return facts_; }

  Sign orientation(PointRef p, PointRef q, PointRef r) const {
    if (inc_->forces_collinear(p, q, r)) return forced({0, {id(p), id(q), id(r)}}, Sign::Zero);
    Sign s = sign_of(orientation_det(at(p), at(q), at(r)));
    if (s == Sign::Uncertain && end_ && end_->zero_orientation(polygon(), p, q, r)) {
      // d/ds cross(Q - P, R - P) = cross(Q' - P', R - P) + cross(Q - P, R' - P')
      const Point2<NT> &P = at(p), &Q = at(q), &R = at(r), &dP = vel(p), &dQ = vel(q), &dR = vel(r);
      NT d = (dQ.x - dP.x) * (R.y - P.y) - (dQ.y - dP.y) * (R.x - P.x) + (Q.x - P.x) * (dR.y - dP.y) -
             (Q.y - P.y) * (dR.x - dP.x);
      return mean_value(sign_of(d));
    }
    return certified(s);
  }
  Sign dot(PointRef apex, PointRef q, PointRef r) const {
    if (inc_->forces_coincident(apex, q) || inc_->forces_coincident(apex, r)) {
      return forced({1, {id(apex), id(q), id(r)}}, Sign::Zero);
    }
    Sign s = sign_of(dot_det(at(apex), at(q), at(r)));
    if (s == Sign::Uncertain && end_ && end_->zero_dot(polygon(), apex, q, r)) {
      const Point2<NT> &A = at(apex), &Q = at(q), &R = at(r), &dA = vel(apex), &dQ = vel(q), &dR = vel(r);
      NT d = (dQ.x - dA.x) * (R.x - A.x) + (dQ.y - dA.y) * (R.y - A.y) + (Q.x - A.x) * (dR.x - dA.x) +
             (Q.y - A.y) * (dR.y - dA.y);
      return mean_value(sign_of(d));
    }
    return certified(s);
  }
  Sign ray_side(PointRef p, int dx, int dy, PointRef a) const {
    if (inc_->forces_coincident(p, a)) return forced({2, {id(p), id(a), 0}}, Sign::Zero);
    Sign s = sign_of(ray_side_det(at(p), dx, dy, at(a)));
    if (s == Sign::Uncertain && end_ && end_->coincident(polygon(), p, a)) {
      // d/ds cross(d, A - P) = cross(d, A' - P')
      const Point2<NT> &dP = vel(p), &dA = vel(a);
      return mean_value(sign_of(NT(dx) * (dA.y - dP.y) - NT(dy) * (dA.x - dP.x)));
    }
    return certified(s);
  }
  bool excludes_open_segment(PointRef x, PointRef a, PointRef b) const {
    if (inc_->forces_outside_open_segment(x, a, b) || a_vertex_outside_open_link(x, a, b)) {
      ++tally_.from_equations;
      return true;
    }
    return false;
  }
  // A's edge and the link [p, q] cannot cross properly when an end of the
  // link is held by the equations on an edge line L of A, its other end is
  // certainly strictly on one side of L, and both of the edge's vertices lie
  // on the closed other side: the link meets L only at its end, the edge
  // lies in the other closed half-plane (a joint sliding past A's corner
  // along an edge, the next link turning away from A).
  bool separates(std::size_t edge, PointRef p, PointRef q) const {
    const Polygon& poly = scene_->polygon;
    for (const auto& line : inc_->lines()) {
      const PointRef l0 = PointRef::a(line.a0), l1 = PointRef::a(line.a1);
      for (auto [end, other] : {std::pair{p, q}, std::pair{q, p}}) {
        if (!inc_->forces_collinear(end, l0, l1) || inc_->forces_collinear(other, l0, l1)) continue;
        const Sign side = orientation(l0, l1, other);  // (mean value form next to a changing end)
        if (!is_certain(side) || side == Sign::Zero) continue;
        auto closed_other_side = [&](std::size_t v) {
          const Sign sv = sign_of_int(sgn(orientation_det(poly.vertex(line.a0), poly.vertex(line.a1), poly.vertex(v))));
          return sv == Sign::Zero || sv == negate(side);
        };
        if (closed_other_side(edge) && closed_other_side(poly.next(edge))) {
          ++tally_.from_equations;
          return true;
        }
      }
    }
    return false;
  }

  // The closed segments [a, b] and [c, d] have bounding boxes certainly
  // apart along x or y.
  bool apart(PointRef a, PointRef b, PointRef c, PointRef d) const {
    if constexpr (std::is_same_v<NT, Interval>) {
      // (The same comparisons of the same bounds, read from one table: this
      // filter runs for every pair of every classification.)
      const PointBounds &A = bounds_[slot(a)], &B = bounds_[slot(b)], &C = bounds_[slot(c)], &D = bounds_[slot(d)];
      auto below = [](int k, const PointBounds& a1, const PointBounds& a2, const PointBounds& b1, const PointBounds& b2) {
        return a1[k + 1] < b1[k] && a1[k + 1] < b2[k] && a2[k + 1] < b1[k] && a2[k + 1] < b2[k];
      };
      return below(0, A, B, C, D) || below(0, C, D, A, B) || below(2, A, B, C, D) || below(2, C, D, A, B);
    }
    const Point2<NT> &A = at(a), &B = at(b), &C = at(c), &D = at(d);
    auto below = [](const NT& a1, const NT& a2, const NT& b1, const NT& b2) {
      return NumberOps<NT>::certainly_less(a1, b1) && NumberOps<NT>::certainly_less(a1, b2) &&
             NumberOps<NT>::certainly_less(a2, b1) && NumberOps<NT>::certainly_less(a2, b2);
    };
    return below(A.x, B.x, C.x, D.x) || below(C.x, D.x, A.x, B.x) || below(A.y, B.y, C.y, D.y) ||
           below(C.y, D.y, A.y, B.y);
  }

  // The segment [a, b]'s bounding box certainly apart from A's.
  bool apart_from_polygon(PointRef a, PointRef b) const {
    const Point2<NT> &A = at(a), &B = at(b);
    using Ops = NumberOps<NT>;
    return (Ops::certainly_less(A.x, a_box_[0]) && Ops::certainly_less(B.x, a_box_[0])) ||
           (Ops::certainly_less(a_box_[1], A.x) && Ops::certainly_less(a_box_[1], B.x)) ||
           (Ops::certainly_less(A.y, a_box_[2]) && Ops::certainly_less(B.y, a_box_[2])) ||
           (Ops::certainly_less(a_box_[3], A.y) && Ops::certainly_less(a_box_[3], B.y));
  }

  Tri coincide(PointRef p, PointRef q) const {
    if (inc_->forces_coincident(p, q)) {
      forced({2, {id(p), id(q), 0}}, Sign::Zero);
      return Tri::True;
    }
    // Distinct when either coordinate difference is certainly non-zero.
    Sign dx = sign_of(at(p).x - at(q).x), dy = sign_of(at(p).y - at(q).y);
    if ((is_certain(dx) && dx != Sign::Zero) || (is_certain(dy) && dy != Sign::Zero)) {
      ++tally_.interval;
      return Tri::False;
    }
    if (end_ && end_->coincident(polygon(), p, q)) {
      // They meet at the end; before it (or after it) a coordinate difference
      // with a certified non-zero derivative keeps them apart.
      Sign vx = sign_of(vel(p).x - vel(q).x), vy = sign_of(vel(p).y - vel(q).y);
      if ((is_certain(vx) && vx != Sign::Zero) || (is_certain(vy) && vy != Sign::Zero)) {
        ++tally_.mean_value;
        return Tri::False;
      }
    }
    ++tally_.undecided;
    return Tri::Unknown;
  }
  Sign joint_turn_minus(std::size_t j, const Rational& degrees) const {
    const PointRef prev = PointRef::b(j - 1), mid = PointRef::b(j), next = PointRef::b(j + 1);
    if (inc_->forces_collinear(prev, mid, next)) {
      // sin(theta) = 0 by the equations: theta is 0 or 180 by the sign of u.w.
      Sign along = negate(dot(mid, prev, next));
      if (!is_certain(along)) return Sign::Uncertain;
      forced({3, {int(j), 0, 0}}, Sign::Zero);
      return sign_of(Rational(along == Sign::Positive ? 0 : 180) - degrees);
    }
    auto [c, s] = turn_components(at(prev), at(mid), at(next));
    if constexpr (NumberOps<NT>::kDouble) {
      // The double-interval filter first (atan2 in MPFI costs microseconds:
      // most of a scene with joint limits was spent there).
      if (const std::array<double, 2>* t = chain().limit_half_tangent(j, degrees)) {
        const Sign f = compare_turn_half_tangent(NumberOps<NT>::range(c), NumberOps<NT>::range(s), *t);
        if (is_certain(f)) return certified(f);
      }
    }
    return certified(compare_atan2_degrees(NumberOps<NT>::to_mpfi(s), NumberOps<NT>::to_mpfi(c), degrees));
  }

 private:
  void set_a(int bits) {
    const Polygon& poly = scene_->polygon;
    a_.reserve(poly.size());
    for (std::size_t i = 0; i < poly.size(); ++i) {
      if constexpr (NumberOps<NT>::kDouble) {
        const auto& b = poly.vertex_bounds(i);
        a_.push_back({NumberOps<NT>::from_interval(Interval(b[0], b[1])), NumberOps<NT>::from_interval(Interval(b[2], b[3]))});
      } else {
        a_.push_back({NumberOps<NT>::make(poly.vertex(i).x, bits), NumberOps<NT>::make(poly.vertex(i).y, bits)});
      }
    }
    // A's bounding box by its extreme vertices' coordinates (a point of the
    // chain certainly below the lowest of their lower bounds, say, is
    // certainly left of A): left, right, below, above.
    a_box_ = {a_[0].x, a_[0].x, a_[0].y, a_[0].y};
    for (const auto& v : a_) {
      if (NumberOps<NT>::lower(v.x) < NumberOps<NT>::lower(a_box_[0])) a_box_[0] = v.x;
      if (NumberOps<NT>::upper(v.x) > NumberOps<NT>::upper(a_box_[1])) a_box_[1] = v.x;
      if (NumberOps<NT>::lower(v.y) < NumberOps<NT>::lower(a_box_[2])) a_box_[2] = v.y;
      if (NumberOps<NT>::upper(v.y) > NumberOps<NT>::upper(a_box_[3])) a_box_[3] = v.y;
    }
  }
  // A's vertex x in the open link (a, b) needs the whole link on any line
  // through x that holds one of its ends (else x would be that end): x is
  // outside when the equations put an end on an edge line through x and
  // the other end is certainly off it (a joint sliding past A's corner
  // along an edge, the next link turning away).
  bool a_vertex_outside_open_link(PointRef x, PointRef a, PointRef b) const {
    if (x.body != PointRef::Body::A || a.body != PointRef::Body::B || b.body != PointRef::Body::B) return false;
    for (const auto& line : inc_->lines()) {
      if (std::find(line.a_on.begin(), line.a_on.end(), std::size_t(x.index)) == line.a_on.end()) continue;
      const PointRef l0 = PointRef::a(line.a0), l1 = PointRef::a(line.a1);
      for (auto [end, other] : {std::pair{a, b}, std::pair{b, a}}) {
        if (!inc_->forces_collinear(end, l0, l1) || inc_->forces_collinear(other, l0, l1)) continue;
        const Sign off = orientation(l0, l1, other);  // (mean value form next to a changing end)
        if (is_certain(off) && off != Sign::Zero) return true;
      }
    }
    return false;
  }

  // Every point's coordinates by slot: A's vertices, then the chain's, a
  // chain vertex the equations pin to A's vertex taking that vertex's exact
  // point (tighter). Built once; read by every predicate.
  void resolve_points() {
    points_ = a_;
    for (std::size_t j = 0; j < b_.size(); ++j) {
      const int pin = inc_->located_at(j);
      points_.push_back(pin >= 0 ? a_[static_cast<std::size_t>(pin)] : b_[j]);
    }
    if constexpr (std::is_same_v<NT, Interval>) {
      bounds_.clear();
      for (const auto& p : points_) bounds_.push_back({p.x.inf(), p.x.sup(), p.y.inf(), p.y.sup()});
    }
  }
  std::size_t slot(PointRef p) const {
    return static_cast<std::size_t>(p.index) + (p.body == PointRef::Body::B ? a_.size() : 0);
  }
  const Point2<NT>& at(PointRef p) const { return points_[slot(p)]; }
  static int id(PointRef p) { return p.body == PointRef::Body::A ? p.index : -1 - p.index; }
  // d/ds of a point: zero for A's vertices and for chain vertices the
  // piece's own equations pin.
  const Point2<NT>& vel(PointRef p) const {
    if (p.body == PointRef::Body::A || inc_->located_at(static_cast<std::size_t>(p.index)) >= 0) return zero_;
    return end_->velocity[static_cast<std::size_t>(p.index)];
  }
  Sign mean_value(Sign derivative) const {
    if (!is_certain(derivative) || derivative == Sign::Zero) {
      ++tally_.undecided;
      return Sign::Uncertain;
    }
    ++tally_.mean_value;
    return end_->side > 0 ? negate(derivative) : derivative;
  }
  Sign forced(ForcedFact f, Sign s) const {
    ++tally_.from_equations;
    if (record_facts_) facts_.insert(f);
    return s;
  }
  Sign certified(Sign s) const {
    if (s == Sign::Uncertain) ++tally_.undecided;
    else ++tally_.interval;
    return s;
  }

  const Scene* scene_;
  const IncidenceStructure* inc_;
  const MeanValueEnd<NT>* end_;
  bool record_facts_ = true;
  Point2<NT> zero_{NT(0), NT(0)};
  std::vector<Point2<NT>> a_, b_;
  std::vector<Point2<NT>> points_;  // by slot (resolve_points)
  using PointBounds = std::array<double, 4>;  // lo x, hi x, lo y, hi y
  std::vector<PointBounds> bounds_;  // NT = Interval: points_' bounds, for apart
  std::array<NT, 4> a_box_;  // A's extreme x (left, right) and y (below, above) coordinates
  mutable PredicateTally tally_;  // bookkeeping of how each query was decided
  mutable std::set<ForcedFact> facts_;
};

}  // namespace csgen::detail

#include "csgen/kernel/exact_signs.h"

#include "csgen/kernel/interval.h"
#include "csgen/kernel/predicate_stats.h"

namespace csgen {
namespace {

// The one filter every exact primitive goes through: evaluate the predicate's
// polynomial in double intervals (one rounding-mode switch); fall back to
// exact rationals only when the interval contains zero.
template <class IntervalEval, class ExactEval>
Sign filtered(PredicateKind kind, IntervalEval&& interval_eval, ExactEval&& exact_eval) {
  {
    RoundingGuard guard;
    Sign s = sign_of(interval_eval());
    if (s != Sign::Uncertain) {
      predicate_stats().record(kind, FilterStage::Interval);
      return s;
    }
  }
  predicate_stats().record(kind, FilterStage::Exact);
  return sign_of(exact_eval());
}

}  // namespace

ExactSigns::ExactSigns(const Polygon& polygon, const Chain& chain, const Configuration& configuration)
    : ExactSigns(polygon, chain, configuration.vertices()) {}

ExactSigns::ExactSigns(const Polygon& polygon, const Chain& chain, const std::vector<ExactPoint>& chain_points)
    : polygon_(&polygon), chain_(&chain) {
  auto cache = [](const ExactPoint& p) {
    Interval x = to_interval(p.x), y = to_interval(p.y);
    return Cached{&p, x.inf(), x.sup(), y.inf(), y.sup()};
  };
  for (const auto& p : polygon.vertices()) a_.push_back(cache(p));
  for (const auto& p : chain_points) b_.push_back(cache(p));
}

namespace {
template <class Cached>
Point2<Interval> ipoint(const Cached& c) {
  return {Interval(c.xlo, c.xhi), Interval(c.ylo, c.yhi)};
}
}  // namespace

Sign ExactSigns::orientation(PointRef p, PointRef q, PointRef r) const {
  const Cached &cp = at(p), &cq = at(q), &cr = at(r);
  return filtered(
      PredicateKind::Orientation,
      [&] { return orientation_det(ipoint(cp), ipoint(cq), ipoint(cr)); },
      [&] { return orientation_det(*cp.exact, *cq.exact, *cr.exact); });
}

Sign ExactSigns::dot(PointRef apex, PointRef q, PointRef r) const {
  const Cached &ca = at(apex), &cq = at(q), &cr = at(r);
  return filtered(
      PredicateKind::Dot, [&] { return dot_det(ipoint(ca), ipoint(cq), ipoint(cr)); },
      [&] { return dot_det(*ca.exact, *cq.exact, *cr.exact); });
}

Sign ExactSigns::ray_side(PointRef p, int dx, int dy, PointRef a) const {
  const Cached &cp = at(p), &ca = at(a);
  return filtered(
      PredicateKind::RaySide, [&] { return ray_side_det(ipoint(cp), dx, dy, ipoint(ca)); },
      [&] { return ray_side_det(*cp.exact, dx, dy, *ca.exact); });
}

Tri ExactSigns::coincide(PointRef p, PointRef q) const {
  const Cached &cp = at(p), &cq = at(q);
  if (cp.xhi < cq.xlo || cq.xhi < cp.xlo || cp.yhi < cq.ylo || cq.yhi < cp.ylo) {
    predicate_stats().record(PredicateKind::Coincide, FilterStage::Interval);
    return Tri::False;
  }
  predicate_stats().record(PredicateKind::Coincide, FilterStage::Exact);
  return tri(*cp.exact == *cq.exact);
}

Sign ExactSigns::joint_turn_minus(std::size_t joint, const Rational& degrees) const {
  auto [c, s] = turn_components(*b_[joint - 1].exact, *b_[joint].exact, *b_[joint + 1].exact);
  // The same double-interval filter as box classification's, before the
  // exact cases and MPFI (a rational turn is rarely within 1e-15 of a limit).
  if (const std::array<double, 2>* t = chain_->limit_half_tangent(joint, degrees); t && sgn(s) != 0) {
    RoundingGuard guard;
    const Sign f = compare_turn_half_tangent(to_interval(c), to_interval(s), *t);
    if (is_certain(f)) {
      predicate_stats().record(PredicateKind::JointAngle, FilterStage::Interval);
      return f;
    }
  }
  return compare_turn_degrees_exact(c, s, degrees);
}

Sign compare_atan2_degrees(const MpfiInterval& s, const MpfiInterval& c, const Rational& degrees) {
  MpfiInterval::Precision prec = std::max(s.precision(), c.precision());
  MpfiInterval theta = atan2(s, c);
  MpfiInterval limit = MpfiInterval(degrees, prec) * MpfiInterval::pi(prec) / MpfiInterval(Rational(180), prec);
  return sign_of(theta - limit);
}

Sign compare_turn_degrees_exact(const Rational& c, const Rational& s, const Rational& degrees) {
  const int sc = sgn(c), ss = sgn(s);
  auto record_exact = [] { predicate_stats().record(PredicateKind::JointAngle, FilterStage::Exact); };
  if (ss == 0) {  // straight (theta = 0) or folded (theta = 180)
    record_exact();
    return sign_of(Rational(sc > 0 ? 0 : 180) - degrees);
  }
  // Limits whose sine and cosine are rational are decided exactly.
  if (degrees == 0) {
    record_exact();
    return sign_of_int(ss);
  }
  if (degrees == 90 || degrees == -90) {
    record_exact();
    if (degrees == 90) return ss < 0 ? Sign::Negative : sign_of_int(-sc);
    return ss > 0 ? Sign::Positive : sign_of_int(sc);
  }
  if (degrees >= 180) {
    record_exact();
    return Sign::Negative;  // theta < 180 here (s != 0)
  }
  if (degrees <= -180) {
    record_exact();
    return Sign::Positive;
  }
  for (MpfiInterval::Precision prec = 64; prec <= 8192; prec *= 2) {
    Sign r = compare_atan2_degrees(MpfiInterval(s, prec), MpfiInterval(c, prec), degrees);
    if (r != Sign::Uncertain) {
      predicate_stats().record(PredicateKind::JointAngle, FilterStage::Mpfi);
      return r;
    }
  }
  predicate_stats().record(PredicateKind::JointAngle, FilterStage::Undecided);
  return Sign::Uncertain;
}

}  // namespace csgen

#pragma once
// Double intervals: CGAL::Interval_nt with the rounding-mode discipline CGAL
// documents. Interval arithmetic is only valid inside a RoundingGuard scope
// (one rounding-mode switch per test, not per operation); compile with
// -frounding-math. Include this header only in the translation units that
// compute with intervals: it pulls in CGAL.

#include <CGAL/Interval_nt.h>

#include <array>

#include "csgen/kernel/rational.h"
#include "csgen/kernel/sign.h"

namespace csgen {

using Interval = CGAL::Interval_nt<false>;
using RoundingGuard = CGAL::Protect_FPU_rounding<true>;

// Tightest double interval containing q (valid in any rounding mode).
Interval to_interval(const Rational& q);

// Certified sign: Uncertain when the interval straddles zero.
inline Sign sign_of(const Interval& i) {
  if (i.inf() > 0) return Sign::Positive;
  if (i.sup() < 0) return Sign::Negative;
  if (i.inf() == 0 && i.sup() == 0) return Sign::Zero;
  return Sign::Uncertain;
}

inline Sign sign_of(const Rational& q) { return sign_of_int(sgn(q)); }

// sign(theta - L) for the turn theta = atan2(s, c) in (-180, 180) degrees of
// every (c, s) in the enclosures, and a limit L in (-180, 180) given by an
// enclosure of tan(L / 2) (Chain::limit_half_tangent), without atan: tan(./2)
// increases on (-180, 180), and tan(theta / 2) = s / (r + c) with
// r = |(c, s)|, so the sign is that of s - tan(L / 2) (r + c), certified over
// the enclosures or Uncertain (then MPFI decides: compare_atan2_degrees).
// (Where it is certain it is nonzero, so r + c > 0 there: theta is not 180.)
inline Sign compare_turn_half_tangent(const Interval& c, const Interval& s, const std::array<double, 2>& tan_half_limit) {
  const Interval t(tan_half_limit[0], tan_half_limit[1]);
  const Sign d = sign_of(s - t * (CGAL::sqrt(CGAL::square(c) + CGAL::square(s)) + c));
  return d == Sign::Zero ? Sign::Uncertain : d;
}

}  // namespace csgen

#pragma once
// Double intervals: CGAL::Interval_nt with the rounding-mode discipline CGAL
// documents. Interval arithmetic is only valid inside a RoundingGuard scope
// (one rounding-mode switch per test, not per operation); compile with
// -frounding-math. Include this header only in the translation units that
// compute with intervals: it pulls in CGAL.

#include <CGAL/Interval_nt.h>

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

}  // namespace csgen

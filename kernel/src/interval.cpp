#include "csgen/kernel/interval.h"

#include <CGAL/gmpxx.h>

#include <cmath>

namespace csgen {

Interval to_interval(const Rational& q) {
  // The tightest enclosure [round down, round up], as CGAL's (through MPFR).
  // Where numerator and denominator are doubles, their quotient d in any
  // rounding mode is one of the two bounds; the exact residual d * den -
  // num (one fused multiply-add: its sign survives rounding, and it cannot
  // underflow, the quotient being at least 2^-53) says which one, and its
  // neighbour is the other. A zero residual: q is the double d.
  double n, den;
  if (detail::exact_double_ratio(q, n, den)) {
    if (n == 0) return Interval(0.0);
    const double d = n / den, residual = std::fma(d, den, -n);
    if (residual == 0) return Interval(d);
    if (residual > 0) return Interval(std::nextafter(d, -HUGE_VAL), d);
    return Interval(d, std::nextafter(d, HUGE_VAL));
  }
  std::pair<double, double> p = CGAL::to_interval(q);
  return Interval(p.first, p.second);
}

std::string_view to_string(Sign s) {
  switch (s) {
    case Sign::Negative: return "negative";
    case Sign::Zero: return "zero";
    case Sign::Positive: return "positive";
    case Sign::Uncertain: return "uncertain";
  }
  return "?";
}

std::string_view to_string(Tri t) {
  switch (t) {
    case Tri::False: return "false";
    case Tri::True: return "true";
    case Tri::Unknown: return "unknown";
  }
  return "?";
}

}  // namespace csgen

#include "csgen/kernel/interval.h"

#include <CGAL/gmpxx.h>

namespace csgen {

Interval to_interval(const Rational& q) {
  // The tightest enclosure [round down, round up], as CGAL's (through
  // MPFR), from one division where numerator and denominator are doubles.
  double n, den;
  if (detail::exact_double_ratio(q, n, den)) {
    double lo, hi;
    detail::quotient_bounds(n, den, lo, hi);
    return Interval(lo, hi);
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

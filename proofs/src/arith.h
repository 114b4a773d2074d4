#pragma once
// The checker's two number types: exact rationals (exact states) and
// 127-bit MPFR intervals (boxes and path pieces, see ival.h). A sign is
// certain or Unknown; an interval never proves a zero (zeros come from the
// equations, see Incidences).

#include "csgen/kernel/first_order_form.h"
#include "csgen/kernel/mpfi_interval.h"
#include "csgen/kernel/rational.h"
#include "ival.h"

namespace csgen::proofs {

enum class Sgn { Neg, Zero, Pos, Unknown };
inline Sgn negate(Sgn s) { return s == Sgn::Neg ? Sgn::Pos : s == Sgn::Pos ? Sgn::Neg : s; }

template <class NT>
struct Arith;

template <>
struct Arith<Rational> {
  static Rational from(const Rational& q) { return q; }
  static Sgn sign(const Rational& v) { return v < 0 ? Sgn::Neg : v > 0 ? Sgn::Pos : Sgn::Zero; }
  static bool less(const Rational& a, const Rational& b) { return a < b; }
  static MpfiInterval to_mpfi(const Rational& v) { return MpfiInterval(v, 256); }
};

template <>
struct Arith<Ival> {
  static Ival from(const Rational& q) { return Ival(q); }
  static Ival hull(const Rational& lo, const Rational& hi) { return Ival(lo, hi); }
  static Sgn sign(const Ival& v) {
    if (v.certainly_positive()) return Sgn::Pos;
    if (v.certainly_negative()) return Sgn::Neg;
    return Sgn::Unknown;
  }
  static MpfiInterval to_mpfi(const Ival& v) { return v.to_mpfi(); }
  static bool less(const Ival& a, const Ival& b) { return certainly_less(a, b); }
};

// A path piece's coordinates as first-order forms in s (kernel's
// FirstOrderForm over the checker's interval): centre + sigma tangent +-
// radius, so a predicate's variation along the piece stays tied to sigma.
// Signs and comparisons hold per configuration of the piece.
using FormIval = FirstOrderForm<Ival>;
template <>
struct Arith<FormIval> {
  static FormIval from(const Rational& q) { return FormIval::constant(Ival(q)); }
  static Sgn sign(const FormIval& v) { return Arith<Ival>::sign(v.range()); }
  static MpfiInterval to_mpfi(const FormIval& v) { return v.range().to_mpfi(); }
  static bool less(const FormIval& a, const FormIval& b) { return FormIval(a - b).range().certainly_negative(); }
};

template <class NT>
struct P2 {
  NT x, y;
};

}  // namespace csgen::proofs

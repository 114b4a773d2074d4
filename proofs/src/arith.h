#pragma once
// The checker's two number types: exact rationals (exact states) and MPFI
// intervals at the thread's precision (boxes and path pieces). A sign is
// certain or Unknown; an interval never proves a zero (zeros come from the
// equations, see Incidences).

#include "csgen/kernel/mpfi_interval.h"
#include "csgen/kernel/rational.h"

namespace csgen::proofs {

enum class Sgn { Neg, Zero, Pos, Unknown };
inline Sgn negate(Sgn s) { return s == Sgn::Neg ? Sgn::Pos : s == Sgn::Pos ? Sgn::Neg : s; }

template <class NT>
struct Arith;

template <>
struct Arith<Rational> {
  static Rational from(const Rational& q) { return q; }
  static Sgn sign(const Rational& v) { return v < 0 ? Sgn::Neg : v > 0 ? Sgn::Pos : Sgn::Zero; }
  static MpfiInterval to_mpfi(const Rational& v) { return MpfiInterval(v, 256); }
};

template <>
struct Arith<MpfiInterval> {
  static MpfiInterval from(const Rational& q) { return MpfiInterval(q, MpfiInterval::default_precision()); }
  static MpfiInterval hull(const Rational& lo, const Rational& hi) {
    return MpfiInterval(lo, hi, MpfiInterval::default_precision());
  }
  static Sgn sign(const MpfiInterval& v) {
    if (v.lower() > 0) return Sgn::Pos;
    if (v.upper() < 0) return Sgn::Neg;
    return Sgn::Unknown;
  }
  static MpfiInterval to_mpfi(const MpfiInterval& v) { return v; }
};

template <class NT>
struct P2 {
  NT x, y;
};

}  // namespace csgen::proofs

#pragma once
// The enclosure property of first-order forms (kernel/first_order_form.h)
// over an interval type I, for the kernel's interval types
// (first_order_form_test.cpp) and the checker's (tests/proofs). Ops<I>
// gives hull(lo, hi) (an enclosure of [lo, hi]) and lower/upper (rationals
// at or beyond the interval's ends).

#include <rapidcheck.h>

#include <algorithm>
#include <vector>

#include "csgen/kernel/first_order_form.h"
#include "csgen/kernel/point.h"
#include "csgen/kernel/rational.h"

namespace csgen::form_testing {

template <class I>
struct Ops;

// sigma in [lo, hi] and its square's range, exactly, then enclosed.
template <class I>
FormParameter<I> parameter(const Rational& lo, const Rational& hi) {
  const Rational lo2 = lo * lo, hi2 = hi * hi;
  const Rational sq_lo = (lo <= 0 && hi >= 0) ? Rational(0) : std::min(lo2, hi2);
  return {Ops<I>::hull(lo, hi), Ops<I>::hull(sq_lo, std::max(lo2, hi2))};
}

template <class I>
FirstOrderForm<I> form(const Rational& c, const Rational& t, const Rational& r, const FormParameter<I>& p) {
  return FirstOrderForm<I>(Ops<I>::hull(c, c), Ops<I>::hull(t, t), Ops<I>::hull(-r, r), p);
}

// Every value of orientation_det(P, Q, R) at a sampled configuration of
// three tube points (c + s t + d, |d_i| <= r_i) lies in the forms' range:
// the enclosure holds per configuration, for products of products too.
template <class I>
void enclosure_holds() {
  auto dyadic = [](int lo, int hi) { return ratio(*rc::gen::inRange(lo, hi), 64); };
  const Rational a = dyadic(-128, 64), w = ratio(*rc::gen::inRange(1, 128), 64);
  const FormParameter<I> p = parameter<I>(a, a + w);
  const Rational s = a + w * ratio(*rc::gen::inRange(0, 65), 64);
  std::vector<FirstOrderForm<I>> f;
  std::vector<Rational> exact;
  for (int k = 0; k < 6; ++k) {
    const Rational c = dyadic(-256, 256), t = dyadic(-256, 256), r = ratio(*rc::gen::inRange(0, 32), 256);
    const Rational d = r * ratio(*rc::gen::inRange(-16, 17), 16);
    f.push_back(form<I>(c, t, r, p));
    exact.push_back(c + s * t + d);
  }
  const Point2<FirstOrderForm<I>> P{f[0], f[1]}, Q{f[2], f[3]}, R{f[4], f[5]};
  const Point2<Rational> Pe{exact[0], exact[1]}, Qe{exact[2], exact[3]}, Re{exact[4], exact[5]};
  const I o = orientation_det(P, Q, R).range(), d = dot_det(P, Q, R).range();
  const Rational oe = orientation_det(Pe, Qe, Re), de = dot_det(Pe, Qe, Re);
  RC_ASSERT(Ops<I>::lower(o) <= oe);
  RC_ASSERT(oe <= Ops<I>::upper(o));
  RC_ASSERT(Ops<I>::lower(d) <= de);
  RC_ASSERT(de <= Ops<I>::upper(d));
  // A product of two such values (degree 4) is enclosed too.
  const I od = (orientation_det(P, Q, R) * dot_det(P, Q, R)).range();
  RC_ASSERT(Ops<I>::lower(od) <= oe * de);
  RC_ASSERT(oe * de <= Ops<I>::upper(od));
}

}  // namespace csgen::form_testing

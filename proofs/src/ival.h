#pragma once
// The checker's interval: two MPFR numbers of 127 bits (two limbs: MPFR's fast paths), the lower rounded
// down and the upper rounded up after every operation. The limbs live inside
// the object (MPFR's custom interface), so arithmetic never allocates: the
// checker does millions of products per graph, and MPFI's multiplication
// allocates temporaries on every call. Only + - * are needed; the few
// transcendental steps (joint angles) convert to MPFI.

#include <gmp.h>
#include <mpfr.h>

#include <algorithm>

#include "csgen/kernel/mpfi_interval.h"
#include "csgen/kernel/rational.h"

namespace csgen::proofs {

class Ival {
 public:
  static constexpr mpfr_prec_t kBits = 127;

  Ival() { init(); }
  Ival(int v) {  // NOLINT(google-explicit-constructor): templates write NT(0)
    init();
    mpfr_set_si(lo(), v, MPFR_RNDD);
    mpfr_set_si(hi(), v, MPFR_RNDU);
  }
  Ival(double a, double b) {  // [a, b], exact (doubles have 53 bits)
    init();
    mpfr_set_d(lo(), a, MPFR_RNDD);
    mpfr_set_d(hi(), b, MPFR_RNDU);
  }
  explicit Ival(const Rational& q) : Ival(q, q) {}
  Ival(const Rational& a, const Rational& b) {  // [a, b], rounded outwards
    init();
    set(lo(), a, MPFR_RNDD);
    set(hi(), b, MPFR_RNDU);
  }
  Ival(const Ival& o) {
    init();
    mpfr_set(lo(), o.lo(), MPFR_RNDD);
    mpfr_set(hi(), o.hi(), MPFR_RNDU);
  }
  Ival& operator=(const Ival& o) {
    if (this != &o) {
      mpfr_set(lo(), o.lo(), MPFR_RNDD);
      mpfr_set(hi(), o.hi(), MPFR_RNDU);
    }
    return *this;
  }
  // (No destructor: the limbs are members.)

  Ival& operator+=(const Ival& b) {
    mpfr_add(lo(), lo(), b.lo(), MPFR_RNDD);
    mpfr_add(hi(), hi(), b.hi(), MPFR_RNDU);
    return *this;
  }
  Ival& operator-=(const Ival& b) {
    if (this == &b) return *this = Ival(*this) -= b;
    mpfr_sub(lo(), lo(), b.hi(), MPFR_RNDD);
    mpfr_sub(hi(), hi(), b.lo(), MPFR_RNDU);
    return *this;
  }
  Ival& operator*=(const Ival& b) {
    const Ival a(*this);
    mul(*this, a, b);
    return *this;
  }
  // out = a b; out must be neither a nor b. The extreme products by the
  // signs of the endpoints (as in interval arithmetic texts): two products
  // unless both intervals contain zero inside.
  static void mul(Ival& out, const Ival& a, const Ival& b) {
    const int al = mpfr_sgn(a.lo()), ah = mpfr_sgn(a.hi()), bl = mpfr_sgn(b.lo()), bh = mpfr_sgn(b.hi());
    auto set = [&](mpfr_srcptr x1, mpfr_srcptr y1, mpfr_srcptr x2, mpfr_srcptr y2) {
      mpfr_mul(out.lo(), x1, y1, MPFR_RNDD);
      mpfr_mul(out.hi(), x2, y2, MPFR_RNDU);
    };
    if (al >= 0) {  // a >= 0
      if (bl >= 0) set(a.lo(), b.lo(), a.hi(), b.hi());
      else if (bh <= 0) set(a.hi(), b.lo(), a.lo(), b.hi());
      else set(a.hi(), b.lo(), a.hi(), b.hi());
    } else if (ah <= 0) {  // a <= 0
      if (bl >= 0) set(a.lo(), b.hi(), a.hi(), b.lo());
      else if (bh <= 0) set(a.hi(), b.hi(), a.lo(), b.lo());
      else set(a.lo(), b.hi(), a.lo(), b.lo());
    } else {  // a contains 0 inside
      if (bl >= 0) set(a.lo(), b.hi(), a.hi(), b.hi());
      else if (bh <= 0) set(a.hi(), b.lo(), a.lo(), b.lo());
      else {
        Ival t;
        mpfr_mul(out.lo(), a.lo(), b.hi(), MPFR_RNDD);
        mpfr_mul(t.lo(), a.hi(), b.lo(), MPFR_RNDD);
        mpfr_min(out.lo(), out.lo(), t.lo(), MPFR_RNDD);
        mpfr_mul(out.hi(), a.lo(), b.lo(), MPFR_RNDU);
        mpfr_mul(t.hi(), a.hi(), b.hi(), MPFR_RNDU);
        mpfr_max(out.hi(), out.hi(), t.hi(), MPFR_RNDU);
      }
    }
  }
  friend Ival operator+(Ival a, const Ival& b) { return a += b; }
  friend Ival operator-(Ival a, const Ival& b) { return a -= b; }
  friend Ival operator*(Ival a, const Ival& b) { return a *= b; }
  friend Ival operator-(const Ival& a) {
    Ival r;
    mpfr_neg(r.lo(), a.hi(), MPFR_RNDD);
    mpfr_neg(r.hi(), a.lo(), MPFR_RNDU);
    return r;
  }

  double lower() const { return mpfr_get_d(lo(), MPFR_RNDD); }
  double upper() const { return mpfr_get_d(hi(), MPFR_RNDU); }
  Rational lower_exact() const { return exact(lo()); }
  Rational upper_exact() const { return exact(hi()); }
  bool certainly_positive() const { return mpfr_sgn(lo()) > 0; }
  bool certainly_negative() const { return mpfr_sgn(hi()) < 0; }
  // The interval lies in [lo, hi] / strictly inside (lo, hi): exact
  // comparisons, no conversion to rationals.
  bool within(const Rational& l, const Rational& h) const {
    return mpfr_cmp_q(lo(), l.get_mpq_t()) >= 0 && mpfr_cmp_q(hi(), h.get_mpq_t()) <= 0;
  }
  bool strictly_within(const Rational& l, const Rational& h) const {
    return mpfr_cmp_q(lo(), l.get_mpq_t()) > 0 && mpfr_cmp_q(hi(), h.get_mpq_t()) < 0;
  }
  // Strictly inside (-r, r), r > 0.
  bool strictly_within_radius(const Rational& r) const {
    const Ival negated = -*this;  // exact; its upper end is -lower
    return mpfr_cmp_q(hi(), r.get_mpq_t()) < 0 && mpfr_cmp_q(negated.hi(), r.get_mpq_t()) < 0;
  }
  // Every element of a is below every element of b.
  friend bool certainly_less(const Ival& a, const Ival& b) { return mpfr_less_p(a.hi(), b.lo()) != 0; }
  // This interval cut down to its common part with o (exact: each end is
  // one of the two); false, and this unchanged, when they are disjoint or
  // either is not a number.
  bool intersect(const Ival& o) {
    if (mpfr_nan_p(lo()) || mpfr_nan_p(hi()) || mpfr_nan_p(o.lo()) || mpfr_nan_p(o.hi())) return false;  // (no bound)
    if (mpfr_less_p(hi(), o.lo()) || mpfr_less_p(o.hi(), lo())) return false;
    mpfr_max(lo(), lo(), o.lo(), MPFR_RNDD);
    mpfr_min(hi(), hi(), o.hi(), MPFR_RNDU);
    return true;
  }
  // The largest |x| over the interval, rounded up.
  double magnitude() const { return std::max(-lower(), upper()); }
  MpfiInterval to_mpfi() const {
    MpfiInterval m(0.0, 0.0, kBits);
    mpfi_interv_fr(m.get(), lo(), hi());
    return m;
  }

 private:
  static constexpr std::size_t kLimbs = (kBits + GMP_NUMB_BITS - 1) / GMP_NUMB_BITS;
  void init() {
    mpfr_custom_init(lo_limbs_, kBits);
    mpfr_custom_init_set(&lo_, MPFR_ZERO_KIND, 0, kBits, lo_limbs_);
    mpfr_custom_init(hi_limbs_, kBits);
    mpfr_custom_init_set(&hi_, MPFR_ZERO_KIND, 0, kBits, hi_limbs_);
  }
  // Certificates hold dyadic numbers (doubles and their sums), for which a
  // rounded integer and an exact scaling by 2^-k replace MPFR's division.
  static void set(mpfr_ptr x, const Rational& q, mpfr_rnd_t rnd) {
    const mpz_srcptr den = mpq_denref(q.get_mpq_t());
    if (mpz_popcount(den) == 1) {
      mpfr_set_z(x, mpq_numref(q.get_mpq_t()), rnd);
      mpfr_div_2ui(x, x, mpz_scan1(den, 0), rnd);  // exact (no underflow at these exponents)
    } else {
      mpfr_set_q(x, q.get_mpq_t(), rnd);
    }
  }
  static Rational exact(mpfr_srcptr x) {
    Rational q;
    mpfr_get_q(q.get_mpq_t(), x);
    return q;
  }
  mpfr_ptr lo() { return &lo_; }
  mpfr_ptr hi() { return &hi_; }
  mpfr_srcptr lo() const { return &lo_; }
  mpfr_srcptr hi() const { return &hi_; }

  mp_limb_t lo_limbs_[kLimbs];
  mp_limb_t hi_limbs_[kLimbs];
  __mpfr_struct lo_, hi_;
};

}  // namespace csgen::proofs

#include "csgen/kernel/mpfi_interval.h"

#include <algorithm>

namespace csgen {
namespace {
thread_local MpfiInterval::Precision g_default_precision = 128;
}

MpfiInterval::Precision MpfiInterval::default_precision() { return g_default_precision; }

MpfiPrecisionScope::MpfiPrecisionScope(MpfiInterval::Precision bits) : saved_(g_default_precision) {
  g_default_precision = bits;
}
MpfiPrecisionScope::~MpfiPrecisionScope() { g_default_precision = saved_; }

MpfiInterval::MpfiInterval(Precision prec, int) { mpfi_init2(value_, prec); }

MpfiInterval::MpfiInterval() : MpfiInterval(g_default_precision, 0) { mpfi_set_si(value_, 0); }

MpfiInterval::MpfiInterval(int v) : MpfiInterval(g_default_precision, 0) { mpfi_set_si(value_, v); }

MpfiInterval::MpfiInterval(const Rational& q, Precision prec) : MpfiInterval(prec, 0) {
  mpfi_set_q(value_, q.get_mpq_t());
}

MpfiInterval::MpfiInterval(double lo, double hi, Precision prec) : MpfiInterval(prec, 0) {
  mpfi_interv_d(value_, lo, hi);
}

MpfiInterval::MpfiInterval(const Rational& lo, const Rational& hi, Precision prec) : MpfiInterval(prec, 0) {
  mpfi_interv_q(value_, lo.get_mpq_t(), hi.get_mpq_t());
}

MpfiInterval::MpfiInterval(const MpfiInterval& other) : MpfiInterval(other.precision(), 0) {
  mpfi_set(value_, other.value_);
}

MpfiInterval::MpfiInterval(MpfiInterval&& other) noexcept : MpfiInterval(other.precision(), 0) {
  mpfi_swap(value_, other.value_);
}

MpfiInterval& MpfiInterval::operator=(const MpfiInterval& other) {
  if (this != &other) {
    if (precision() != other.precision()) mpfi_set_prec(value_, other.precision());
    mpfi_set(value_, other.value_);
  }
  return *this;
}

MpfiInterval& MpfiInterval::operator=(MpfiInterval&& other) noexcept {
  mpfi_swap(value_, other.value_);
  return *this;
}

MpfiInterval::~MpfiInterval() { mpfi_clear(value_); }

MpfiInterval MpfiInterval::pi(Precision prec) {
  MpfiInterval r(prec, 0);
  mpfi_const_pi(r.value_);
  return r;
}

void MpfiInterval::ensure_precision_at_least(Precision prec) {
  if (precision() < prec) mpfi_round_prec(value_, prec);
}

double MpfiInterval::lower() const {
  mpfr_t t;
  mpfr_init2(t, precision());
  mpfi_get_left(t, value_);
  double d = mpfr_get_d(t, MPFR_RNDD);
  mpfr_clear(t);
  return d;
}

double MpfiInterval::upper() const {
  mpfr_t t;
  mpfr_init2(t, precision());
  mpfi_get_right(t, value_);
  double d = mpfr_get_d(t, MPFR_RNDU);
  mpfr_clear(t);
  return d;
}

namespace {
Rational exact_of(mpfr_srcptr f) {
  // An MPFR number is m * 2^e exactly.
  mpz_class m;
  mpfr_exp_t e = mpfr_get_z_2exp(m.get_mpz_t(), f);
  Rational r(m);
  if (e >= 0) {
    mpq_mul_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<mp_bitcnt_t>(e));
  } else {
    mpq_div_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<mp_bitcnt_t>(-e));
  }
  return r;
}
}  // namespace

Rational MpfiInterval::lower_exact() const {
  mpfr_t t;
  mpfr_init2(t, precision());
  mpfi_get_left(t, value_);
  Rational r = exact_of(t);
  mpfr_clear(t);
  return r;
}

Rational MpfiInterval::upper_exact() const {
  mpfr_t t;
  mpfr_init2(t, precision());
  mpfi_get_right(t, value_);
  Rational r = exact_of(t);
  mpfr_clear(t);
  return r;
}

Rational MpfiInterval::midpoint_exact() const {
  mpfr_t t;
  mpfr_init2(t, precision());
  mpfi_mid(t, value_);
  Rational r = exact_of(t);
  mpfr_clear(t);
  return r;
}

double MpfiInterval::width() const {
  mpfr_t t;
  mpfr_init2(t, precision());
  mpfi_diam_abs(t, value_);
  double d = mpfr_get_d(t, MPFR_RNDU);
  mpfr_clear(t);
  return d;
}

bool MpfiInterval::contains(const Rational& q) const {
  return mpfi_is_inside_q(q.get_mpq_t(), value_) > 0;
}

bool MpfiInterval::strictly_inside(const MpfiInterval& outer) const {
  return mpfi_is_strictly_inside(value_, outer.value_) > 0;
}

MpfiInterval& MpfiInterval::operator+=(const MpfiInterval& b) {
  ensure_precision_at_least(b.precision());
  mpfi_add(value_, value_, b.value_);
  return *this;
}
MpfiInterval& MpfiInterval::operator-=(const MpfiInterval& b) {
  ensure_precision_at_least(b.precision());
  mpfi_sub(value_, value_, b.value_);
  return *this;
}
MpfiInterval& MpfiInterval::operator*=(const MpfiInterval& b) {
  ensure_precision_at_least(b.precision());
  mpfi_mul(value_, value_, b.value_);
  return *this;
}
MpfiInterval& MpfiInterval::operator/=(const MpfiInterval& b) {
  ensure_precision_at_least(b.precision());
  mpfi_div(value_, value_, b.value_);
  return *this;
}

MpfiInterval operator-(const MpfiInterval& a) {
  MpfiInterval r(a.precision(), 0);
  mpfi_neg(r.value_, a.value_);
  return r;
}

void release_thread_caches() { mpfr_free_cache2(MPFR_FREE_LOCAL_CACHE); }

MpfiInterval atan2(const MpfiInterval& y, const MpfiInterval& x) {
  MpfiInterval r(std::max(y.precision(), x.precision()), 0);
  mpfi_atan2(r.value_, y.value_, x.value_);
  return r;
}

MpfiInterval tan(const MpfiInterval& x) {
  MpfiInterval r(x.precision(), 0);
  mpfi_tan(r.value_, x.value_);
  return r;
}

Sign sign_of(const MpfiInterval& i) {
  if (mpfi_is_strictly_pos(i.get())) return Sign::Positive;
  if (mpfi_is_strictly_neg(i.get())) return Sign::Negative;
  if (mpfi_is_zero(i.get())) return Sign::Zero;
  return Sign::Uncertain;
}

}  // namespace csgen

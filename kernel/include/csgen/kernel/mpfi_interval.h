#pragma once
// MPFR-backed intervals (MPFI) with value semantics.
//
// Used where double intervals cannot decide: the same computation is rerun at
// rising precision (128, 256, 512 bits, ...). Every operation returns a
// certified enclosure; the result's precision is the larger of the operands'.
// Values built from an int or double without an explicit precision take the
// thread's current default (see MpfiPrecisionScope).

#include <mpfi.h>

#include <utility>

#include "csgen/kernel/rational.h"
#include "csgen/kernel/sign.h"

namespace csgen {

class MpfiInterval {
 public:
  using Precision = mpfr_prec_t;

  MpfiInterval();  // [0, 0] at the default precision
  MpfiInterval(int v);  // NOLINT(google-explicit-constructor): lets templates write NT(2)
  MpfiInterval(const Rational& q, Precision prec);
  MpfiInterval(double lo, double hi, Precision prec);
  MpfiInterval(const Rational& lo, const Rational& hi, Precision prec);
  MpfiInterval(const MpfiInterval& other);
  MpfiInterval(MpfiInterval&& other) noexcept;
  MpfiInterval& operator=(const MpfiInterval& other);
  MpfiInterval& operator=(MpfiInterval&& other) noexcept;
  ~MpfiInterval();

  static Precision default_precision();
  static MpfiInterval pi(Precision prec);

  Precision precision() const { return mpfi_get_prec(value_); }
  mpfi_srcptr get() const { return value_; }
  mpfi_ptr get() { return value_; }

  double lower() const;  // rounded down
  double upper() const;  // rounded up
  Rational lower_exact() const;
  Rational upper_exact() const;
  Rational midpoint_exact() const;  // the exact midpoint of the MPFR endpoints, rounded to precision
  double width() const;  // rounded up
  bool contains(const Rational& q) const;
  bool strictly_inside(const MpfiInterval& outer) const;  // this inside int(outer)

  MpfiInterval& operator+=(const MpfiInterval& b);
  MpfiInterval& operator-=(const MpfiInterval& b);
  MpfiInterval& operator*=(const MpfiInterval& b);
  MpfiInterval& operator/=(const MpfiInterval& b);

  friend MpfiInterval operator+(MpfiInterval a, const MpfiInterval& b) { return a += b; }
  friend MpfiInterval operator-(MpfiInterval a, const MpfiInterval& b) { return a -= b; }
  friend MpfiInterval operator*(MpfiInterval a, const MpfiInterval& b) { return a *= b; }
  friend MpfiInterval operator/(MpfiInterval a, const MpfiInterval& b) { return a /= b; }
  friend MpfiInterval operator-(const MpfiInterval& a);

  // atan2(y, x) in radians; the enclosure is (-pi, pi] aware.
  friend MpfiInterval atan2(const MpfiInterval& y, const MpfiInterval& x);
  // tan(x) in radians (MPFI's enclosure; unbounded across a pole).
  friend MpfiInterval tan(const MpfiInterval& x);

 private:
  explicit MpfiInterval(Precision prec, int /*uninitialised tag*/);
  void ensure_precision_at_least(Precision prec);
  mpfi_t value_;
};

// Certified sign: Uncertain when the interval contains zero but is not [0, 0].
Sign sign_of(const MpfiInterval& i);

// MPFR keeps per-thread caches (pi, which atan2 needs, and the like) until
// the thread frees them: a worker thread calls this before it ends, or
// each thread that ever ran atan2 leaks them (found by `make sanitize`).
void release_thread_caches();

// Sets the thread's default MPFI precision for the lifetime of the scope.
class MpfiPrecisionScope {
 public:
  explicit MpfiPrecisionScope(MpfiInterval::Precision bits);
  ~MpfiPrecisionScope();
  MpfiPrecisionScope(const MpfiPrecisionScope&) = delete;
  MpfiPrecisionScope& operator=(const MpfiPrecisionScope&) = delete;

 private:
  MpfiInterval::Precision saved_;
};

}  // namespace csgen

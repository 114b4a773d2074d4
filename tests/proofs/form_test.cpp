// The checker's first-order forms (FirstOrderForm over its own MPFR
// interval, proofs/src/ival.h, as the checker classifies path pieces):
// the same enclosure property as the kernel's interval types.

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "../kernel/form_enclosure.h"
#include "ival.h"

namespace csgen::form_testing {
template <>
struct Ops<proofs::Ival> {
  static proofs::Ival hull(const Rational& lo, const Rational& hi) { return proofs::Ival(lo, hi); }
  static Rational lower(const proofs::Ival& v) { return v.lower_exact(); }
  static Rational upper(const proofs::Ival& v) { return v.upper_exact(); }
};
}  // namespace csgen::form_testing

namespace csgen {
namespace {

RC_GTEST_PROP(CheckerForms, EncloseEveryConfiguration, ()) { form_testing::enclosure_holds<proofs::Ival>(); }

}  // namespace
}  // namespace csgen

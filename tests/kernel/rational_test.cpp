#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <cstdint>
#include <cfenv>
#include <cstring>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "csgen/kernel/rational.h"

namespace csgen {
namespace {

Rational parse(const char* t) {
  ParsedNumber p = parse_exact_number(t);
  EXPECT_TRUE(p.value.has_value()) << t << ": " << p.error;
  return p.value.value_or(Rational(0));
}

std::string error_of(const std::string& t, NumberLimits limits = {}) {
  ParsedNumber p = parse_exact_number(t, limits);
  EXPECT_FALSE(p.value.has_value()) << t;
  return p.error;
}

TEST(ExactDecimal, ReadsDecimalTextExactlyNotThroughADouble) {
  // 4.24 = 424/100 = 106/25 (gcd 4); the double nearest 4.24 is not 106/25.
  EXPECT_EQ(parse("4.24"), ratio(106, 25));
  EXPECT_NE(Rational(4.24), ratio(106, 25));
  // 0.1 = 1/10 exactly (no binary double equals 1/10).
  EXPECT_EQ(parse("0.1"), ratio(1, 10));
  EXPECT_EQ(parse("1.996667"), ratio(1996667, 1000000));
  EXPECT_EQ(parse("-0.5"), ratio(-1, 2));
  EXPECT_EQ(parse(".5"), ratio(1, 2));
  EXPECT_EQ(parse("3."), Rational(3));
  EXPECT_EQ(parse("+7"), Rational(7));
  EXPECT_EQ(parse("1e-3"), ratio(1, 1000));
  EXPECT_EQ(parse("1.5E+2"), Rational(150));
  EXPECT_EQ(parse("-2.5e1"), Rational(-25));
  EXPECT_EQ(parse("1e-40"), Rational(1, mpz_class("10000000000000000000000000000000000000000")));
}

TEST(ExactDecimal, ReadsFractions) {
  EXPECT_EQ(parse("106/25"), ratio(106, 25));
  EXPECT_EQ(parse("-3/4"), ratio(-3, 4));
  EXPECT_EQ(parse("6/8"), ratio(3, 4));  // reduced
}

TEST(ExactDecimal, RejectsWhatIsNotAFiniteNumber) {
  EXPECT_EQ(error_of(""), "empty number");
  EXPECT_EQ(error_of("nan"), "not a finite number");
  EXPECT_EQ(error_of("-Infinity"), "not a finite number");
  EXPECT_EQ(error_of("0x1p3"), "hexadecimal numbers are not accepted");
  EXPECT_EQ(error_of("1.2.3"), "unexpected character '.'");
  EXPECT_EQ(error_of("1e"), "malformed exponent");
  EXPECT_EQ(error_of("3/0"), "zero denominator");
  EXPECT_EQ(error_of("1/2.5"), "malformed fraction (expected p/q with integers)");
  EXPECT_EQ(error_of("abc"), "not a number");
  EXPECT_EQ(error_of(" 1"), "not a number");
  EXPECT_EQ(error_of("1e2000"), "exponent out of range");
}

TEST(ExactDecimal, CapsHostileSizes) {
  NumberLimits limits;
  limits.max_chars = 10;
  EXPECT_EQ(error_of("12345678901", limits), "number has 11 characters (at most 10 accepted)");
  EXPECT_EQ(error_of("1e99999999999"), "exponent out of range");
}

TEST(ExactString, TerminatingDecimalsPrintAsDecimalsOthersAsFractions) {
  EXPECT_EQ(to_exact_string(ratio(106, 25)), "4.24");
  EXPECT_EQ(to_exact_string(ratio(-1, 2)), "-0.5");
  EXPECT_EQ(to_exact_string(Rational(3)), "3");
  EXPECT_EQ(to_exact_string(ratio(1, 3)), "1/3");
  EXPECT_EQ(to_exact_string(ratio(-1, 80)), "-0.0125");
  // A long decimal (a double's exact value) is written as its shorter
  // fraction: 2^-30 has 30 decimal places ("0.000000000931322574615478515625",
  // 32 characters) and is "1/1073741824" (12); 20 characters or fewer stay
  // decimal even where the fraction is shorter ("-0.0125" above, not "-1/80").
  EXPECT_EQ(to_exact_string(ratio(1, 1073741824)), "1/1073741824");
  EXPECT_EQ(to_exact_string(ratio(-3, 1073741824)), "-3/1073741824");
  EXPECT_EQ(to_exact_string(ratio(1, 1048576)), "1/1048576");         // 2^-20: 22 characters as a decimal
  EXPECT_EQ(to_exact_string(ratio(1, 131072)), "0.00000762939453125");  // 2^-17: 19, stays
  // Round trip for a few values, including a dyadic rational from a double.
  for (const Rational& v : {ratio(106, 25), ratio(-7, 3), rational_from_double(0.1), ratio(1, 1024)}) {
    EXPECT_EQ(parse(to_exact_string(v).c_str()), v);
  }
}

TEST(ExactString, DoublesPrintAsTheShorterExactForm) {
  // 0.375 = 3/8: "3/8" is shorter than "0.375"; 0.5 and 1/2 tie (3
  // characters each) and ties go to the decimal.
  EXPECT_EQ(to_exact_string(0.375), "3/8");
  EXPECT_EQ(to_exact_string(0.5), "0.5");
  EXPECT_EQ(to_exact_string(-2.5), "-2.5");
  EXPECT_EQ(to_exact_string(3.0), "3");
  EXPECT_EQ(to_exact_string(-0.0), "0");
  // The double nearest 0.1 is 3602879701896397 / 2^55: its decimal has 55
  // places, the fraction 34 characters.
  EXPECT_EQ(to_exact_string(0.1), "3602879701896397/36028797018963968");
  EXPECT_EQ(to_exact_string(1024.0 * 1024 * 1024 * 1024), "1099511627776");  // 2^40 (GMP path)
  EXPECT_THROW(to_exact_string(std::nan("")), std::invalid_argument);
}

RC_GTEST_PROP(ExactString, EveryDoubleReadsBackExactly, ()) {
  // Random bit patterns cover subnormals, huge exponents and both signs.
  const auto bits = *rc::gen::arbitrary<std::uint64_t>();
  double v;
  std::memcpy(&v, &bits, sizeof v);
  RC_PRE(std::isfinite(v));
  const std::string text = to_exact_string(v);
  ParsedNumber p = parse_exact_number(text, NumberLimits{100000, 100000});
  RC_ASSERT(p.value.has_value());
  RC_ASSERT(*p.value == rational_from_double(v));
}

RC_GTEST_PROP(ExactString, ScaledDoublesReadBackExactly, ()) {
  // Values like a certificate's: moderate magnitudes, 53-bit mantissas.
  const double v = std::ldexp(double(*rc::gen::inRange<std::int64_t>(-(std::int64_t(1) << 53), std::int64_t(1) << 53)),
                              *rc::gen::inRange(-80, 20));
  ParsedNumber p = parse_exact_number(to_exact_string(v));
  RC_ASSERT(p.value.has_value());
  RC_ASSERT(*p.value == rational_from_double(v));
}

TEST(ExactString, DecimalViewRoundsHalfAwayFromZero) {
  EXPECT_EQ(to_decimal_string(ratio(2, 3), 3), "0.667");
  EXPECT_EQ(to_decimal_string(ratio(-2, 3), 3), "-0.667");
  EXPECT_EQ(to_decimal_string(ratio(1, 8), 2), "0.13");  // 0.125 -> 0.13
  EXPECT_EQ(to_decimal_string(ratio(-1, 1000), 2), "0.00");
  EXPECT_EQ(to_decimal_string(Rational(123), 0), "123");
}

TEST(RationalSquare, RecognisesSquaresOfRationals) {
  Rational root;
  EXPECT_TRUE(is_rational_square(ratio(9, 4), &root));
  EXPECT_EQ(root, ratio(3, 2));
  EXPECT_FALSE(is_rational_square(Rational(2)));
  EXPECT_FALSE(is_rational_square(Rational(-4)));
}

// Short numbers take a 64-bit fast path; the value must not depend on which
// path read it. 18 digits is the fast path's limit, 19 the general path's
// first case, so the pairs below straddle it and must agree.
TEST(ExactDecimal, ShortAndLongTextsReadTheSame) {
  EXPECT_EQ(parse("123456789012345678/4"), ratio(61728394506172839, 2));   // fast: reduced by gcd 2
  EXPECT_EQ(parse("1234567890123456780/40"), ratio(61728394506172839, 2));  // 19 digits: general path
  EXPECT_EQ(parse("0.000000000000000001"), Rational(mpz_class(1), mpz_class("1000000000000000000")));
  EXPECT_EQ(parse("0.0000000000000000010"), parse("0.000000000000000001"));  // 19 places: general path
  EXPECT_EQ(parse("-0"), Rational(0));
  EXPECT_EQ(parse("0/7"), Rational(0));
  EXPECT_EQ(parse("-12.50"), ratio(-25, 2));
  EXPECT_EQ(parse("999999999999999999.999999999999999999"),
            Rational(mpz_class("999999999999999999999999999999999999"), mpz_class("1000000000000000000")));
  EXPECT_EQ(error_of("0/0"), "zero denominator");  // the fast path declines, the general path words it
  EXPECT_EQ(error_of("1.2.3"), "unexpected character '.'");
}

// Short decimals for certificate boxes (DESIGN §3: any rational near the
// float is as good a centre; short ones keep files small).
TEST(ShortDecimal, NearestDecimalRoundsTheDoublesExactValue) {
  // 3.358926187036559 to 12 places: the digits after the 12th are 559
  // (the double is 3.358926187036558985...), so it rounds up to ...037.
  EXPECT_EQ(to_exact_string(nearest_decimal(3.358926187036559, 12)), "3.358926187037");
  EXPECT_EQ(to_exact_string(nearest_decimal(-3.358926187036559, 12)), "-3.358926187037");  // symmetric
  // 0.125 is exact in binary: a tie at 2 places, away from zero.
  EXPECT_EQ(nearest_decimal(0.125, 2), ratio(13, 100));
  EXPECT_EQ(nearest_decimal(-0.125, 2), ratio(-13, 100));
  // 0.1 is 0.1000000000000000055...: at 1 place exactly 1/10, at 0 places 0.
  EXPECT_EQ(nearest_decimal(0.1, 1), ratio(1, 10));
  EXPECT_EQ(nearest_decimal(0.1, 0), Rational(0));
  EXPECT_EQ(nearest_decimal(2.5, 0), Rational(3));
  EXPECT_THROW(nearest_decimal(1.0, -1), std::invalid_argument);
}

// nearest_decimal(v, p) = sign(v) floor(|v| 10^p + 1/2) / 10^p, computed
// here in rationals from the double's exact value, for doubles of every
// magnitude and places up to 22 (integer shortcuts inside must agree).
RC_GTEST_PROP(ShortDecimal, NearestDecimalIsTheExactRounding, ()) {
  const double v = std::ldexp(static_cast<double>(*rc::gen::inRange<long>(-(1L << 53), 1L << 53)), *rc::gen::inRange(-140, 20));
  const int places = *rc::gen::inRange(0, 23);
  Rational ten(1);
  for (int i = 0; i < places; ++i) ten *= 10;
  const Rational scaled = abs(rational_from_double(v)) * ten + Rational(1, 2);
  mpz_class n;
  mpz_fdiv_q(n.get_mpz_t(), scaled.get_num_mpz_t(), scaled.get_den_mpz_t());
  const Rational expected = Rational(v < 0 ? mpz_class(-n) : n) / ten;
  RC_ASSERT(nearest_decimal(v, places) == expected);
}

TEST(ShortDecimal, OneDigitAtLeastTheRadius) {
  int e = 0;
  // 9.59e-10 lies in [9e-10, 1e-9]: ceil(9.59) = 10 carries to 1e-9.
  EXPECT_EQ(one_digit_decimal_at_least(9.59e-10, &e), Rational(mpz_class(1), mpz_class("1000000000")));
  EXPECT_EQ(e, -9);
  // 2.1e-7: ceil(2.1) = 3.
  EXPECT_EQ(one_digit_decimal_at_least(2.1e-7, &e), Rational(mpz_class(3), mpz_class("10000000")));
  EXPECT_EQ(e, -7);
  // 1e-3 as a double is 0.001000000000000000020816...: just above 1e-3, so 2e-3.
  EXPECT_EQ(one_digit_decimal_at_least(1e-3, &e), ratio(2, 1000));
  // 0.5 is exact: 5e-1.
  EXPECT_EQ(one_digit_decimal_at_least(0.5, &e), ratio(1, 2));
  EXPECT_EQ(e, -1);
  EXPECT_EQ(one_digit_decimal_at_least(40.0, &e), Rational(40));
  EXPECT_EQ(e, 1);
  // Never below the radius (exactly), over many magnitudes.
  for (double r = 3.7e-15; r < 1e6; r *= 7.3) EXPECT_GE(one_digit_decimal_at_least(r, nullptr), rational_from_double(r)) << r;
  EXPECT_THROW(one_digit_decimal_at_least(0.0, nullptr), std::invalid_argument);
}

// Doubles standing for short decimals (a certified tube's centre line).
TEST(ShortDecimal, DoublesStandForTheDecimalsTheyRoundTo) {
  // 3.358926187036559 to 10 places: 3.3589261870|36... rounds down to
  // 3.358926187 (the zero dropped from the text).
  const std::optional<double> d = round_to_decimal(3.358926187036559, 10);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(decimal_value(*d, 10), *parse_exact_number("3.358926187").value);
  std::string text;
  append_decimal(text, *d, 10);
  EXPECT_EQ(text, "3.358926187");
  // Small numbers take the exponent form where it is shorter: 3.1e-7 (6
  // characters against 0.00000031), -1.25e-5; others stay fixed.
  for (const auto& [x, places, expected] : std::vector<std::tuple<double, int, std::string>>{
           {3.1e-7, 8, "3.1e-7"}, {-1.25e-5, 7, "-1.25e-5"}, {1200.0, 0, "1200"}, {0.5, 3, "0.5"}, {0.0, 5, "0"},
           {-2.0, 4, "-2"}, {12.345, 3, "12.345"}}) {
    text.clear();
    append_decimal(text, *round_to_decimal(x, places), places);
    EXPECT_EQ(text, expected) << x;
    EXPECT_EQ(*parse_exact_number(text).value, decimal_value(*round_to_decimal(x, places), places)) << text;
  }
  // The places of a grid: 10^-3 <= 1e-3, 10^-4 <= 2.5e-4 < 10^-3, none for
  // a grid of 0 or finer than 10^-22.
  EXPECT_EQ(decimal_places_for_grid(1e-3), 3);
  EXPECT_EQ(decimal_places_for_grid(2.5e-4), 4);
  EXPECT_EQ(decimal_places_for_grid(7.0), 0);
  EXPECT_EQ(decimal_places_for_grid(0.0), -1);
  EXPECT_EQ(decimal_places_for_grid(1e-23), -1);
  // Out of reach: more than 22 places, or M = 10^17 > 2^50.
  EXPECT_FALSE(round_to_decimal(1.0, 23).has_value());
  EXPECT_FALSE(round_to_decimal(1.0, 17).has_value());
  EXPECT_FALSE(round_to_decimal(std::nan(""), 3).has_value());
}

RC_GTEST_PROP(ShortDecimal, TheBoundsHoldTheDecimalExactly, ()) {
  // A coordinate of a scene's size, a grid from 10^0 to 10^-14: the double
  // stands for M / 10^p, and [lo, hi] (at most one ulp wide) holds it.
  const double x = std::ldexp(double(*rc::gen::inRange<std::int64_t>(-(std::int64_t(1) << 40), std::int64_t(1) << 40)),
                              *rc::gen::inRange(-40, -30));
  const int places = *rc::gen::inRange(0, 15);
  const std::optional<double> d = round_to_decimal(x, places);
  RC_PRE(d.has_value());
  const Rational exact = decimal_value(*d, places);
  double lo = 0, hi = 0;
  decimal_bounds(*d, places, lo, hi);
  RC_ASSERT(rational_from_double(lo) <= exact);
  RC_ASSERT(exact <= rational_from_double(hi));
  RC_ASSERT(hi <= std::nextafter(lo, INFINITY) || lo == hi);
  // The same under rounding upwards (interval code calls these inside a
  // RoundingGuard): the bounds of the same double are the same, and a
  // double rounded so still stands for a decimal its bounds hold.
  const int mode = std::fegetround();
  std::fesetround(FE_UPWARD);
  double lo_up = 0, hi_up = 0;
  decimal_bounds(*d, places, lo_up, hi_up);
  const std::optional<double> up = round_to_decimal(x, places);
  double lo_u = 0, hi_u = 0;
  if (up) decimal_bounds(*up, places, lo_u, hi_u);
  const Rational exact_u = up ? decimal_value(*up, places) : Rational(0);
  std::fesetround(mode);
  RC_ASSERT(lo_up == lo && hi_up == hi);
  RC_ASSERT(up.has_value());
  RC_ASSERT(rational_from_double(lo_u) <= exact_u && exact_u <= rational_from_double(hi_u));
  // and it is the decimal nearest x on that grid: within half a step, and
  // the rounding of x 10^p (a relative 2^-53) more.
  mpz_class ten_p;
  mpz_ui_pow_ui(ten_p.get_mpz_t(), 10, static_cast<unsigned long>(places));
  const Rational step(mpz_class(1), ten_p);
  RC_ASSERT(abs(exact - rational_from_double(x)) <= step / 2 + abs(rational_from_double(std::ldexp(x, -52))));
}

}  // namespace
}  // namespace csgen

#pragma once
// Exact rational numbers (GMP) and their exact decimal text form.
//
// Every number csgen reads from a file goes through parse_exact_number: the
// decimal text "4.24" becomes exactly 106/25, never a binary double.

#include <gmpxx.h>

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace csgen {

using Rational = mpq_class;

struct NumberLimits {
  std::size_t max_chars = 1000;  // longest accepted text (hostile-input cap)
  long max_exponent = 1000;      // largest |e| in 1.5e-e (hostile-input cap)
};

// Either a value or the reason the text is not an exact number.
struct ParsedNumber {
  std::optional<Rational> value;
  std::string error;
};

// Parses decimal and fraction text exactly: "4.24", "-0.5", ".5", "1e-3",
// "1.5E+2", "7", "-3/4". Rejects empty text, nan/inf, hex, a zero denominator,
// and text beyond the limits.
ParsedNumber parse_exact_number(std::string_view text, const NumberLimits& limits = {});

// Exact text: a terminating decimal ("4.24", "-0.5", "3") when the reduced
// denominator is 2^a 5^b, otherwise "p/q"; a decimal longer than 20
// characters is written as its fraction when that is shorter (a double's
// value "2.025906765270354181751599753624759614467620849609375" as
// "4561851744463929/2251799813685248"). parse_exact_number reads it back.
std::string to_exact_string(const Rational& q);
// A double's exact value, as the shorter of its terminating decimal and its
// fraction m/2^k ("0.375", "7563057512069/2251799813685248"); a fast path
// for certificates that hold many doubles. Throws on NaN or infinity.
std::string to_exact_string(double v);
// The same appended to `out` (no temporary strings: graph files hold millions).
void append_exact_string(std::string& out, double v);

// Rounded decimal with `digits` digits after the point, for people to read.
std::string to_decimal_string(const Rational& q, int digits);

// The canonical rational numerator/denominator (gmpxx's two-argument
// constructor does not reduce, and GMP arithmetic needs reduced operands).
Rational ratio(long numerator, long denominator);

// Nearest double (for drawing and numeric guesses only, never for decisions).
double to_double(const Rational& q);

namespace detail {
// q's numerator and denominator as doubles, when both are exact there
// (|numerator| and denominator at most 2^53): then one IEEE division gives
// q correctly rounded in the current rounding mode, with no MPFR detour.
bool exact_double_ratio(const Rational& q, double& numerator, double& denominator);
// The tightest double enclosure [lo, hi] of numerator / denominator, both
// integers that are doubles exactly (at most 2^53, or a power of ten up to
// 10^22), denominator > 0: one division in any rounding mode and the sign
// of an exact residual.
void quotient_bounds(double numerator, double denominator, double& lo, double& hi);
}  // namespace detail

// Exact rational value of a finite double (every double is a dyadic rational).
Rational rational_from_double(double d);

// Short decimals for certificates: a box or a centre may be any rational
// near where a float points, and a decimal of a few digits is shorter than
// a double's exact value (3.358926187037 against 7563629360767173/2251799813685248).
//
// The decimal with `places` digits after the point nearest to v (ties away
// from zero; places >= 0).
Rational nearest_decimal(double v, int places);
// One significant digit, at least r > 0: d * 10^e with d in 1..9 (9.59e-10
// gives 1e-9, 2.1e-7 gives 3e-7); *exponent receives e.
Rational one_digit_decimal_at_least(double r, int* exponent);

// Doubles standing for short decimals. A double d with `places` p in 0..22
// stands for the decimal D = M / 10^p, M = round(d 10^p) (|M| < 2^53): the
// decimal is the exact value (what a certificate writes and proves), the
// double its float stand-in (within an ulp of D where it came from
// round_to_decimal; a double moved by hand stands for the decimal it
// rounds to, and the bounds hold that one).
//
// The double nearest x's decimal with `places` places (ties away from
// zero); nullopt when places
// is outside 0..22 or |M| would reach 2^50 (then no short decimal helps).
std::optional<double> round_to_decimal(double x, int places);
// The fewest places p whose grid 10^-p is at most `grid` (> 0); -1 when
// that needs more than 22 places (round_to_decimal then declines).
int decimal_places_for_grid(double grid);
// D itself, and a double enclosure [lo, hi] of it (d and a neighbour).
Rational decimal_value(double d, int places);
void decimal_bounds(double d, int places, double& lo, double& hi);
// D as text, trailing zeros dropped ("-3.358926187", "0.5", "12"), or with
// an exponent where that is shorter ("3.1e-7").
void append_decimal(std::string& out, double d, int places);

// True when q is the square of a rational; then *root receives the root >= 0.
bool is_rational_square(const Rational& q, Rational* root = nullptr);

}  // namespace csgen

#include "csgen/kernel/rational.h"

#include <cstring>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>

#include <mpfr.h>

#include <CGAL/FPU.h>

namespace csgen {
namespace {

bool all_digits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

ParsedNumber fail(std::string why) { return {std::nullopt, std::move(why)}; }

// Parses [sign] digits [. digits] [(e|E) [sign] digits] exactly.
ParsedNumber parse_decimal(std::string_view t, const NumberLimits& limits) {
  bool negative = false;
  std::size_t i = 0;
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) {
    negative = t[i] == '-';
    ++i;
  }
  std::size_t int_begin = i;
  while (i < t.size() && std::isdigit(static_cast<unsigned char>(t[i]))) ++i;
  std::string_view int_part = t.substr(int_begin, i - int_begin);
  std::string_view frac_part;
  if (i < t.size() && t[i] == '.') {
    ++i;
    std::size_t frac_begin = i;
    while (i < t.size() && std::isdigit(static_cast<unsigned char>(t[i]))) ++i;
    frac_part = t.substr(frac_begin, i - frac_begin);
  }
  if (int_part.empty() && frac_part.empty()) return fail("not a number");
  long exponent = 0;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    bool exp_negative = false;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) {
      exp_negative = t[i] == '-';
      ++i;
    }
    std::string_view exp_digits = t.substr(i);
    if (!all_digits(exp_digits)) return fail("malformed exponent");
    if (exp_digits.size() > 9) return fail("exponent out of range");
    exponent = std::stol(std::string(exp_digits));
    if (exponent > limits.max_exponent) return fail("exponent out of range");
    if (exp_negative) exponent = -exponent;
    i = t.size();
  }
  if (i != t.size()) {
    std::string why = "unexpected character '";
    why += t[i];
    return fail(why + "'");
  }

  std::string digits = std::string(int_part) + std::string(frac_part);
  mpz_class mantissa(digits.empty() ? std::string("0") : digits, 10);
  long scale = exponent - static_cast<long>(frac_part.size());
  Rational value(mantissa);
  mpz_class power;
  if (scale >= 0) {
    mpz_ui_pow_ui(power.get_mpz_t(), 10, static_cast<unsigned long>(scale));
    value *= power;
  } else {
    mpz_ui_pow_ui(power.get_mpz_t(), 10, static_cast<unsigned long>(-scale));
    value /= power;
  }
  value.canonicalize();
  if (negative) value = -value;
  return {value, {}};
}

// The common case in certificates: "[-]digits", "[-]digits/digits" or
// "[-]digits.digits" with at most 18 digits in each integer, read in 64-bit
// arithmetic (no string copies, no big-integer parsing) and reduced by a
// 64-bit gcd. Anything else (or a zero denominator) returns nullopt and
// takes the general path, which also words the errors.
std::optional<Rational> parse_short(std::string_view t) {
  std::size_t i = 0;
  const bool negative = !t.empty() && t[0] == '-';
  if (negative) ++i;
  auto digits = [&](std::uint64_t& v, std::size_t& count) {
    v = 0;
    count = 0;
    while (i < t.size() && t[i] >= '0' && t[i] <= '9') {
      if (++count > 18) return false;
      v = v * 10 + std::uint64_t(t[i] - '0');
      ++i;
    }
    return count > 0;
  };
  std::uint64_t num = 0, den = 1;
  std::size_t count = 0;
  if (!digits(num, count)) return std::nullopt;
  if (i < t.size() && t[i] == '/') {
    ++i;
    if (!digits(den, count) || den == 0) return std::nullopt;
  } else if (i < t.size() && t[i] == '.') {
    ++i;
    std::uint64_t frac = 0;
    std::size_t places = 0;
    if (!digits(frac, places)) return std::nullopt;
    for (std::size_t k = 0; k < places; ++k) den *= 10;  // <= 10^18
    if (num > (UINT64_MAX - frac) / den) return std::nullopt;
    num = num * den + frac;
  }
  if (i != t.size()) return std::nullopt;
  const std::uint64_t g = std::gcd(num, den);
  Rational q;
  mpz_set_ui(mpq_numref(q.get_mpq_t()), num / (g == 0 ? 1 : g));
  mpz_set_ui(mpq_denref(q.get_mpq_t()), den / (g == 0 ? 1 : g));
  if (negative) mpq_neg(q.get_mpq_t(), q.get_mpq_t());
  return q;
}

}  // namespace

ParsedNumber parse_exact_number(std::string_view text, const NumberLimits& limits) {
  if (text.empty()) return fail("empty number");
  if (text.size() > limits.max_chars) {
    return fail("number has " + std::to_string(text.size()) + " characters (at most " +
                std::to_string(limits.max_chars) + " accepted)");
  }
  if (std::optional<Rational> q = parse_short(text)) return {std::move(*q), {}};
  std::string lower;
  for (char c : text) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos) {
    return fail("not a finite number");
  }
  if (lower.find("0x") != std::string::npos) return fail("hexadecimal numbers are not accepted");

  std::size_t slash = text.find('/');
  if (slash == std::string_view::npos) return parse_decimal(text, limits);

  // Fraction p/q with integer p and positive integer q.
  std::string_view num = text.substr(0, slash);
  std::string_view den = text.substr(slash + 1);
  std::string_view num_digits = (!num.empty() && (num[0] == '-' || num[0] == '+')) ? num.substr(1) : num;
  if (!all_digits(num_digits) || !all_digits(den)) return fail("malformed fraction (expected p/q with integers)");
  mpz_class p(std::string(num_digits), 10), q(std::string(den), 10);
  if (q == 0) return fail("zero denominator");
  Rational value(p, q);
  value.canonicalize();
  if (!num.empty() && num[0] == '-') value = -value;
  return {value, {}};
}

namespace {
constexpr std::size_t kLongDecimal = 20;
}  // namespace

std::string to_exact_string(const Rational& q) {
  mpz_class den = q.get_den();
  unsigned long twos = 0, fives = 0;
  while (mpz_divisible_ui_p(den.get_mpz_t(), 2)) {
    den /= 2;
    ++twos;
  }
  while (mpz_divisible_ui_p(den.get_mpz_t(), 5)) {
    den /= 5;
    ++fives;
  }
  if (den != 1 || std::max(twos, fives) > 400) return q.get_str();
  unsigned long places = std::max(twos, fives);
  if (places == 0) return q.get_num().get_str();
  mpz_class scale;
  mpz_ui_pow_ui(scale.get_mpz_t(), 10, places);
  mpz_class scaled = q.get_num() * scale / q.get_den();  // exact: den divides num*10^places
  bool negative = scaled < 0;
  if (negative) scaled = -scaled;
  std::string digits = scaled.get_str();
  if (digits.size() <= places) digits = std::string(places - digits.size() + 1, '0') + digits;
  std::string out = digits.substr(0, digits.size() - places) + "." + digits.substr(digits.size() - places);
  if (negative) out = "-" + out;
  // A long decimal is a machine number (a double's exact value has up to
  // 1074 places): its fraction is shorter, e.g. m/2^51 in 33 characters
  // where the decimal takes 53. Short decimals, as people write them, stay.
  if (out.size() > kLongDecimal) {
    std::string fraction = q.get_str();
    if (fraction.size() < out.size()) return fraction;
  }
  return out;
}

namespace {
// The decimal digits of v into buf (no terminator); returns their count.
int u128_digits(unsigned __int128 v, char* buf) {
  char tmp[48];
  int i = 48;
  do {
    tmp[--i] = char('0' + int(v % 10));
    v /= 10;
  } while (v > 0);
  std::memcpy(buf, tmp + i, std::size_t(48 - i));
  return 48 - i;
}
}  // namespace

void append_exact_string(std::string& out, double v) {
  if (!std::isfinite(v)) throw std::invalid_argument("to_exact_string: not a finite number");
  if (v == 0) {
    out += '0';
    return;
  }
  int e = 0;
  // v = m 2^(e - 53) with |m| < 2^53 an integer; strip m's factors of two.
  std::int64_t m = static_cast<std::int64_t>(std::ldexp(std::frexp(v, &e), 53));
  e -= 53;
  const int tz = __builtin_ctzll(static_cast<unsigned long long>(m < 0 ? -m : m));
  m >>= tz;  // (arithmetic shift: exact, m is a multiple of 2^tz)
  e += tz;
  const bool negative = m < 0;
  const std::uint64_t um = negative ? std::uint64_t(-m) : std::uint64_t(m);
  char buf[96];
  int len = 0;
  if (negative) buf[len++] = '-';
  if (e >= 0) {
    if (e > 10) {
      out += to_exact_string(rational_from_double(v));
      return;
    }
    len += u128_digits(um << e, buf + len);
    out.append(buf, std::size_t(len));
    return;
  }
  const int k = -e;
  if (k > 63) {
    out += to_exact_string(rational_from_double(v));  // (rare: tiny values)
    return;
  }
  // m / 2^k as a fraction, or m 5^k / 10^k as a decimal when that is no
  // longer (m 5^k < 2^53 5^22 < 2^105 fits in 128 bits for k <= 22).
  const int sign_len = len;
  len += u128_digits(um, buf + len);
  buf[len++] = '/';
  len += u128_digits(std::uint64_t(1) << k, buf + len);
  const int fraction_len = len;
  if (k <= 22) {
    unsigned __int128 scaled = um;
    for (int i = 0; i < k; ++i) scaled *= 5;
    char digits[48];
    const int nd = u128_digits(scaled, digits);
    // sign, integer part (at least one digit), '.', k fraction digits
    const int int_digits = nd > k ? nd - k : 1;
    const int decimal_len = sign_len + int_digits + 1 + k;
    if (decimal_len <= fraction_len) {
      char dec[96];
      int d = 0;
      if (negative) dec[d++] = '-';
      if (nd > k) {
        std::memcpy(dec + d, digits, std::size_t(nd - k));
        d += nd - k;
      } else {
        dec[d++] = '0';
      }
      dec[d++] = '.';
      for (int z = 0; z < k - nd; ++z) dec[d++] = '0';
      const int from = nd > k ? nd - k : 0;
      std::memcpy(dec + d, digits + from, std::size_t(nd - from));
      d += nd - from;
      out.append(dec, std::size_t(d));
      return;
    }
  }
  out.append(buf, std::size_t(fraction_len));
}

std::string to_exact_string(double v) {
  std::string out;
  append_exact_string(out, v);
  return out;
}

std::string to_decimal_string(const Rational& q, int digits) {
  mpz_class scale;
  mpz_ui_pow_ui(scale.get_mpz_t(), 10, static_cast<unsigned long>(digits));
  // Round half away from zero: floor(|q| * 10^d + 1/2).
  Rational scaled = abs(q) * scale + Rational(1, 2);
  mpz_class rounded = scaled.get_num() / scaled.get_den();
  std::string s = rounded.get_str();
  if (digits > 0) {
    if (s.size() <= static_cast<std::size_t>(digits)) s = std::string(digits - s.size() + 1, '0') + s;
    const std::size_t split = s.size() - static_cast<std::size_t>(digits);
    std::string with_point = s.substr(0, split);
    with_point += '.';
    with_point.append(s, split, std::string::npos);
    s = std::move(with_point);
  }
  bool zero = rounded == 0;
  return (sgn(q) < 0 && !zero) ? "-" + s : s;
}

namespace detail {
bool exact_double_ratio(const Rational& q, double& numerator, double& denominator) {
  const mpz_srcptr num = q.get_num_mpz_t(), den = q.get_den_mpz_t();
  constexpr mp_limb_t kExact = mp_limb_t(1) << 53;  // every integer up to 2^53 is a double
  if (mpz_size(num) > 1 || mpz_size(den) != 1) return false;
  const mp_limb_t n = mpz_getlimbn(num, 0), d = mpz_getlimbn(den, 0);
  if (n > kExact || d > kExact) return false;
  numerator = mpz_sgn(num) < 0 ? -double(n) : double(n);
  denominator = double(d);
  return true;
}
}  // namespace detail

double to_double(const Rational& q) {
  // Correctly rounded (mpq_get_d truncates, which would make text -> double
  // -> text round trips drift). Where numerator and denominator are doubles,
  // IEEE division rounds to nearest (ties to even) as MPFR_RNDN does, when
  // the rounding mode is to nearest (not inside an interval RoundingGuard).
  double num, den;
  // (CGAL's own reading of the mode: its guards set the SSE unit's, which
  // fegetround, reading the x87 unit's, does not see.)
  if (detail::exact_double_ratio(q, num, den) && CGAL::FPU_get_cw() == CGAL_FE_TONEAREST) return num / den;
  mpfr_t f;
  mpfr_init2(f, 53);
  mpfr_set_q(f, q.get_mpq_t(), MPFR_RNDN);
  double d = mpfr_get_d(f, MPFR_RNDN);
  mpfr_clear(f);
  return d;
}

Rational ratio(long numerator, long denominator) {
  Rational q(numerator, denominator);
  q.canonicalize();
  return q;
}

Rational rational_from_double(double d) {
  Rational r(d);  // exact: mpq_set_d converts every finite double exactly
  return r;
}

namespace {
Rational power_of_ten(int e) {
  mpz_class p;
  mpz_ui_pow_ui(p.get_mpz_t(), 10, static_cast<unsigned long>(e < 0 ? -e : e));
  return e < 0 ? Rational(mpz_class(1), p) : Rational(p);
}
}  // namespace

namespace {
// floor(|v| 10^p + 1/2) in integers where it fits: |v| = m 2^-k exactly
// (m < 2^53, 0 < k < 128), so |v| 10^p + 1/2 = (m 10^p + 2^(k-1)) / 2^k,
// whose floor is a right shift (m 10^p < 2^117: no overflow). The same
// integer as the rational computation; nullopt where it does not apply.
std::optional<long> nearest_digits_fast(double v, int places) {
  if (places > 19 || v == 0) return std::nullopt;
  int e = 0;
  const double f = std::frexp(std::fabs(v), &e);  // |v| = f 2^e, f in [1/2, 1)
  const auto m = static_cast<std::uint64_t>(std::ldexp(f, 53));  // exact
  const int k = 53 - e;
  if (k <= 0 || k >= 128) return std::nullopt;
  std::uint64_t ten = 1;
  for (int i = 0; i < places; ++i) ten *= 10;
  const unsigned __int128 num = static_cast<unsigned __int128>(m) * ten;
  const unsigned __int128 n = (num + (static_cast<unsigned __int128>(1) << (k - 1))) >> k;
  if (n >= (static_cast<unsigned __int128>(1) << 62)) return std::nullopt;
  return static_cast<long>(n);
}
}  // namespace

Rational nearest_decimal(double v, int places) {
  if (!std::isfinite(v) || places < 0) throw std::invalid_argument("nearest_decimal: not a finite number or negative places");
  if (const std::optional<long> n = nearest_digits_fast(v, places)) {
    unsigned long ten = 1;
    for (int i = 0; i < places; ++i) ten *= 10;
    Rational out(mpz_class(v < 0 ? -*n : *n), mpz_class(ten));
    out.canonicalize();
    return out;
  }
  const Rational scaled = rational_from_double(std::fabs(v)) * power_of_ten(places);
  // floor(scaled + 1/2) = floor((2 num + den) / (2 den))
  mpz_class n = 2 * scaled.get_num() + scaled.get_den(), d = 2 * scaled.get_den();
  mpz_fdiv_q(n.get_mpz_t(), n.get_mpz_t(), d.get_mpz_t());
  Rational out(n);
  out /= power_of_ten(places);
  return v < 0 ? Rational(-out) : out;
}

Rational one_digit_decimal_at_least(double r, int* exponent) {
  if (!(r > 0) || !std::isfinite(r)) throw std::invalid_argument("one_digit_decimal_at_least: not a positive finite number");
  int e = static_cast<int>(std::floor(std::log10(r)));
  const Rational exact = rational_from_double(r);
  // log10 may be off by one near a power of ten: fix e so that 10^e <= r < 10^(e+1).
  while (power_of_ten(e) > exact) --e;
  while (power_of_ten(e + 1) <= exact) ++e;
  Rational unit = power_of_ten(e);
  mpz_class d = exact.get_num() * unit.get_den(), q = exact.get_den() * unit.get_num();
  mpz_cdiv_q(d.get_mpz_t(), d.get_mpz_t(), q.get_mpz_t());  // ceil(r / 10^e), in 1..10
  if (d == 10) {
    d = 1;
    ++e;
    unit = power_of_ten(e);
  }
  if (exponent) *exponent = e;
  return Rational(d) * unit;
}

namespace {
constexpr double kPowersOfTen[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                   1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};  // exact doubles
constexpr double kTwoTo50 = 1125899906842624.0;

// M = round(d 10^p): d is within an ulp of M / 10^p and |M| < 2^50, so the
// product is within far less than 1/2 of M in any rounding mode.
std::int64_t decimal_digits(double d, int places) {
  if (places < 0 || places > 22) throw std::invalid_argument("a decimal's places must be in 0..22");
  const double scaled = d * kPowersOfTen[places];
  if (!(std::fabs(scaled) < 0x1p62)) throw std::logic_error("a decimal's digits beyond 2^62");
  return static_cast<std::int64_t>(std::llround(scaled));
}
}  // namespace

std::optional<double> round_to_decimal(double x, int places) {
  if (places < 0 || places > 22 || !std::isfinite(x)) return std::nullopt;
  const double m = std::round(x * kPowersOfTen[places]);  // (ties away from zero, in any rounding mode)
  if (!(std::fabs(m) < kTwoTo50)) return std::nullopt;
  return m / kPowersOfTen[places];  // within an ulp of m / 10^p in any rounding mode
}

int decimal_places_for_grid(double grid) {
  if (!(grid > 0) || !std::isfinite(grid)) return -1;
  for (int p = 0; p <= 22; ++p)
    if (1 / kPowersOfTen[p] <= grid) return p;
  return -1;
}

Rational decimal_value(double d, int places) {
  Rational out(mpz_class(static_cast<long>(decimal_digits(d, places))));
  out /= power_of_ten(places);
  return out;
}

void decimal_bounds(double d, int places, double& lo, double& hi) {
  const std::int64_t digits = decimal_digits(d, places);
  if (std::llabs(digits) >= (std::int64_t(1) << 53)) throw std::logic_error("decimal_bounds: more digits than a double holds exactly");
  // (Any d whose decimal is D = M / 10^p gives the same bounds.)
  detail::quotient_bounds(static_cast<double>(digits), kPowersOfTen[places], lo, hi);
}

namespace detail {
void quotient_bounds(double numerator, double denominator, double& lo, double& hi) {
  // q = N / D rounded in whatever mode is set is within an ulp of the
  // quotient, on one side or the other: sign(q D - N) = sign(q - N / D)
  // exactly, since the fma rounds once and a nonzero q D - N (a multiple of
  // q's ulp, never tiny) keeps its sign. The neighbour on the other side
  // is the other bound; a zero residual: the quotient is q.
  const double q = numerator / denominator;
  const double e = std::fma(q, denominator, -numerator);
  lo = e > 0 ? std::nextafter(q, -INFINITY) : q;
  hi = e < 0 ? std::nextafter(q, INFINITY) : q;
}
}  // namespace detail

void append_decimal(std::string& out, double d, int places) {
  const std::int64_t m = decimal_digits(d, places);
  if (m < 0) out += '-';
  std::string digits = std::to_string(m < 0 ? -m : m);
  // Scientific when shorter ("3.1e-7" for 0.00000031): the significant
  // digits, their first before the point, and the exponent.
  std::string significant = digits;
  int exponent = int(digits.size()) - 1 - places;
  while (significant.size() > 1 && significant.back() == '0') significant.pop_back();
  std::string scientific = significant.substr(0, 1);
  if (significant.size() > 1) scientific += '.' + significant.substr(1);
  scientific += 'e' + std::to_string(exponent);
  // Fixed: the integer part, and the fraction without its trailing zeros.
  if (digits.size() <= std::size_t(places)) digits.insert(0, std::size_t(places) + 1 - digits.size(), '0');
  std::string fixed = digits.substr(0, digits.size() - std::size_t(places));
  std::string frac = digits.substr(digits.size() - std::size_t(places));
  while (!frac.empty() && frac.back() == '0') frac.pop_back();
  if (!frac.empty()) fixed += '.' + frac;
  out += m != 0 && scientific.size() < fixed.size() ? scientific : fixed;
}

bool is_rational_square(const Rational& q, Rational* root) {
  if (sgn(q) < 0) return false;
  if (!mpz_perfect_square_p(q.get_num_mpz_t()) || !mpz_perfect_square_p(q.get_den_mpz_t())) return false;
  if (root) {
    mpz_class n, d;
    mpz_sqrt(n.get_mpz_t(), q.get_num_mpz_t());
    mpz_sqrt(d.get_mpz_t(), q.get_den_mpz_t());
    *root = Rational(n, d);
  }
  return true;
}

}  // namespace csgen

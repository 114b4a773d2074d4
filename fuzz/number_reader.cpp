// Fuzz target `number`: the exact number reader (kernel/rational.h
// parse_exact_number) and the exact JSON reader (kernel/scene_io.h
// parse_json_exact, json_exact_number) on the same bytes.
//
// Checks, beyond "no crash, no leak, no hang, only InputError":
//  - an accepted number agrees with an independent reference reading of
//    plain decimal and p/q text (the kernel has a fast path and a slow one);
//  - to_exact_string of the value reads back equal (exact, no epsilon);
//  - every number or string leaf of an accepted JSON text is either an
//    exact number or an InputError.

#include <gmpxx.h>

#include <nlohmann/json.hpp>

#include <cctype>
#include <optional>
#include <string>

#include "csgen/kernel/rational.h"
#include "csgen/kernel/scene_io.h"
#include "fuzz_support.h"

namespace {

// Reference: [+-]? digits [. digits] [(e|E) [+-]? digits]  (a digit somewhere
// in the mantissa), or [+-]? digits / digits with a non-zero denominator.
// Independent of the kernel's code; exponents beyond 100000 are not read.
std::optional<csgen::Rational> reference(std::string_view t) {
  std::size_t i = 0;
  bool negative = false;
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) negative = t[i++] == '-';
  std::string mantissa;
  long fraction_digits = 0;
  bool any_digit = false, point = false;
  for (; i < t.size(); ++i) {
    const char c = t[i];
    if (std::isdigit(static_cast<unsigned char>(c))) {
      mantissa += c;
      any_digit = true;
      if (point) ++fraction_digits;
    } else if (c == '.' && !point) {
      point = true;
    } else {
      break;
    }
  }
  if (!any_digit) return std::nullopt;
  if (i < t.size() && t[i] == '/' && !point) {
    const std::string_view den = t.substr(i + 1);
    if (den.empty() || den.size() > 2000) return std::nullopt;
    for (char c : den) {
      if (!std::isdigit(static_cast<unsigned char>(c))) return std::nullopt;
    }
    const mpz_class q{std::string(den), 10};
    if (q == 0) return std::nullopt;
    csgen::Rational v{mpz_class(mantissa, 10), q};
    v.canonicalize();
    return negative ? csgen::Rational(-v) : v;
  }
  long exponent = 0;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    bool exp_negative = false;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) exp_negative = t[i++] == '-';
    if (i == t.size()) return std::nullopt;
    for (; i < t.size(); ++i) {
      if (!std::isdigit(static_cast<unsigned char>(t[i]))) return std::nullopt;
      exponent = exponent * 10 + (t[i] - '0');
      if (exponent > 100000) return std::nullopt;
    }
    if (exp_negative) exponent = -exponent;
  }
  if (i != t.size()) return std::nullopt;
  const long scale = exponent - fraction_digits;
  mpz_class power;
  mpz_ui_pow_ui(power.get_mpz_t(), 10, static_cast<unsigned long>(scale < 0 ? -scale : scale));
  csgen::Rational v{mpz_class(mantissa, 10)};
  if (scale >= 0) {
    v *= power;
  } else {
    v /= power;
  }
  return negative ? csgen::Rational(-v) : v;
}

void check_number(std::string_view text) {
  const csgen::ParsedNumber p = csgen::parse_exact_number(text);
  if (!p.value) {
    if (p.error.empty()) csgen_fuzz::finding("a rejected number without a reason");
    return;
  }
  const csgen::Rational& v = *p.value;
  if (std::optional<csgen::Rational> r = reference(text); r && *r != v) {
    csgen_fuzz::finding("\"" + std::string(text) + "\" read as " + v.get_str() + ", the reference reads " + r->get_str());
  }
  // The exact text reads back equal (its length is not the input's limit).
  csgen::NumberLimits unlimited;
  unlimited.max_chars = std::size_t(1) << 30;
  unlimited.max_exponent = 1L << 30;
  const std::string s = csgen::to_exact_string(v);
  const csgen::ParsedNumber back = csgen::parse_exact_number(s, unlimited);
  if (!back.value || *back.value != v) {
    csgen_fuzz::finding("to_exact_string(" + v.get_str() + ") = \"" + s + "\" does not read back: " + back.error);
  }
  (void)csgen::to_decimal_string(v, 6);
  (void)csgen::to_double(v);
}

void walk(const nlohmann::json& j, const std::string& place, int depth) {
  if (depth > 200) csgen_fuzz::finding("JSON nested deeper than the reader's limit");
  if (j.is_array() || j.is_object()) {
    std::size_t k = 0;
    for (const auto& e : j) walk(e, place + "[" + std::to_string(k++) + "]", depth + 1);
  } else if (j.is_number() || j.is_string()) {
    csgen_fuzz::expect_input_errors_only([&] { (void)csgen::json_exact_number(j, "fuzz", place); });
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = csgen_fuzz::as_text(data, size);
  check_number(text);
  csgen_fuzz::expect_input_errors_only([&] {
    const nlohmann::json j = csgen::parse_json_exact(text, "fuzz");
    walk(j, "", 0);
  });
  return 0;
}

#pragma once
// The checker's own polynomials: quadratic (at most) in the chain's vertex
// coordinates x0, y0, x1, ... (variable 2k is x_k, 2k + 1 is y_k), with
// exact rational coefficients, kept in a canonical form (terms sorted,
// merged, no zero coefficients) so that two equal polynomials compare equal.

#include <map>
#include <string>
#include <vector>

#include "csgen/kernel/rational.h"

namespace csgen::proofs {

struct Term {
  Rational c;
  int i = -1, j = -1;  // c x_i x_j with i <= j; -1 = no variable
};

class Poly {
 public:
  Poly() = default;
  static Poly constant(const Rational& c);
  static Poly variable(int i);
  // c x_i x_j summed over the given terms (i, j = -1 for none), canonicalised once.
  static Poly from_terms(std::vector<Term> terms);

  const std::vector<Term>& terms() const { return terms_; }
  bool is_zero() const { return terms_.empty(); }
  int max_variable() const;  // -1 for a constant

  Poly& operator+=(const Poly& b);
  Poly& operator-=(const Poly& b);
  Poly& operator*=(const Rational& c);
  friend Poly operator+(Poly a, const Poly& b) { return a += b; }
  friend Poly operator-(Poly a, const Poly& b) { return a -= b; }
  friend Poly operator*(Poly a, const Rational& c) { return a *= c; }
  // The product of two polynomials of degree <= 1 (throws otherwise).
  friend Poly operator*(const Poly& a, const Poly& b);
  friend bool operator==(const Poly& a, const Poly& b);

  // The value at an exact point.
  Rational evaluate(const std::vector<Rational>& x) const;
  // Every variable in `fixed` replaced by its value.
  Poly substitute(const std::map<int, Rational>& fixed) const;
  std::string to_string() const;

 private:
  void add_term(const Rational& c, int i, int j);
  void canonicalize();
  std::vector<Term> terms_;
};

// f = lambda g for a rational lambda != 0.
bool proportional(const Poly& f, const Poly& g);

std::string variable_name(int v);  // "x0", "y3"

}  // namespace csgen::proofs

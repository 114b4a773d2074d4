#pragma once
// Quadratic polynomials with rational coefficients in the chain's vertex
// coordinates q = (x0, y0, x1, y1, ..., xn, yn): the data form of every
// constraint, slice and transition equation (DESIGN.md §3, "the polynomial
// form"). The Jacobian of a quadratic is affine in q, so its natural interval
// extension over a box is its exact range.

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "csgen/kernel/rational.h"

namespace csgen {

// Variable index of a chain vertex coordinate.
inline int x_var(std::size_t j) { return static_cast<int>(2 * j); }
inline int y_var(std::size_t j) { return static_cast<int>(2 * j + 1); }

struct Term {
  int i = -1;  // -1: constant term
  int j = -1;  // -1: linear term in q_i; else the monomial q_i q_j (i <= j)
  Rational c;
  double c_d = 0, c_lo = 0, c_hi = 0;  // nearest double and a double enclosure of c
};

class QuadraticPolynomial {
 public:
  QuadraticPolynomial() = default;

  void add_constant(const Rational& c) { add(-1, -1, c); }
  void add_linear(int i, const Rational& c) { add(i, -1, c); }
  void add_quadratic(int i, int j, const Rational& c) { add(std::min(i, j), std::max(i, j), c); }

  const std::vector<Term>& terms() const { return terms_ ? *terms_ : no_terms(); }
  bool is_linear() const;
  int degree() const;

  // Value and gradient with coefficients supplied by `coef(term) -> NT`.
  template <class NT, class Coef>
  NT evaluate(const NT* q, Coef&& coef) const {
    NT sum(0);
    for (const Term& t : terms()) {
      if (t.i < 0) sum += coef(t);
      else if (t.j < 0) sum += coef(t) * q[t.i];
      else sum += coef(t) * q[t.i] * q[t.j];
    }
    return sum;
  }
  template <class NT, class Coef>
  void add_gradient(const NT* q, Coef&& coef, NT* row) const {
    for (const Term& t : terms()) {
      if (t.i < 0) continue;
      if (t.j < 0) {
        row[t.i] += coef(t);
      } else if (t.i == t.j) {
        row[t.i] += NT(2) * coef(t) * q[t.i];
      } else {
        row[t.i] += coef(t) * q[t.j];
        row[t.j] += coef(t) * q[t.i];
      }
    }
  }

  double evaluate(const double* q) const;
  void add_gradient(const double* q, double* row) const;
  Rational evaluate_exact(const std::vector<Rational>& q) const;

  friend bool operator==(const QuadraticPolynomial& a, const QuadraticPolynomial& b);
  std::string to_string() const;  // "3/5*x1 - y0*x1 + 2", for people

 private:
  // The builders below add many terms, several into the same monomial:
  // they add without converting, then convert each term once.
  friend QuadraticPolynomial to_polynomial(const struct AffineForm& f);
  friend QuadraticPolynomial product(const struct AffineForm& f, const struct AffineForm& g);
  friend QuadraticPolynomial operator+(QuadraticPolynomial p, const QuadraticPolynomial& q);
  friend QuadraticPolynomial operator-(QuadraticPolynomial p, const QuadraticPolynomial& q);
  friend QuadraticPolynomial scale(QuadraticPolynomial p, const Rational& s);
  void add(int i, int j, const Rational& c);
  // The term (i, j) plus c, without its double values; nullptr when it
  // cancels (or c is zero).
  Term* accumulate(int i, int j, const Rational& c);
  static void convert(Term& t);
  void convert_all();
  static const std::vector<Term>& no_terms();
  // Sorted by (i, j), no zero coefficients; shared by copies until one of
  // them is changed (copy on write): systems, segments and candidates copy
  // their rows freely, and a term's rational coefficient costs two
  // allocations to copy.
  std::shared_ptr<std::vector<Term>> terms_;
};

// An affine form c + sum a_v q_v: building block for polynomials.
struct AffineForm {
  Rational c;
  std::map<int, Rational> a;

  static AffineForm constant(const Rational& v) { return {v, {}}; }
  static AffineForm variable(int v) { return {Rational(0), {{v, Rational(1)}}}; }
  AffineForm operator+(const AffineForm& o) const;
  AffineForm operator-(const AffineForm& o) const;
  AffineForm operator*(const Rational& s) const;
};

QuadraticPolynomial to_polynomial(const AffineForm& f);
QuadraticPolynomial product(const AffineForm& f, const AffineForm& g);
QuadraticPolynomial operator+(QuadraticPolynomial p, const QuadraticPolynomial& q);
QuadraticPolynomial operator-(QuadraticPolynomial p, const QuadraticPolynomial& q);
QuadraticPolynomial scale(QuadraticPolynomial p, const Rational& s);

// A point whose coordinates are affine forms (a fixed A vertex or a chain vertex).
struct AffinePoint {
  AffineForm x, y;
  static AffinePoint fixed(const Rational& px, const Rational& py) {
    return {AffineForm::constant(px), AffineForm::constant(py)};
  }
  static AffinePoint chain_vertex(std::size_t j) {
    return {AffineForm::variable(x_var(j)), AffineForm::variable(y_var(j))};
  }
};

// cross(q - p, r - p), (q - p).(r - p) and |q - p|^2 as polynomials.
QuadraticPolynomial orientation_polynomial(const AffinePoint& p, const AffinePoint& q, const AffinePoint& r);
QuadraticPolynomial dot_polynomial(const AffinePoint& apex, const AffinePoint& q, const AffinePoint& r);
QuadraticPolynomial squared_distance_polynomial(const AffinePoint& p, const AffinePoint& q);
// cross(u, p_to - p_from) for a constant direction u = (ux, uy) and chain
// vertices p_from, p_to: the linear polynomial orientation_polynomial builds
// for (p_from, p_from + u, p_to), term by term (the search holds link
// directions with it at every try; the general builder costs some 10^4
// instructions a row).
QuadraticPolynomial direction_cross_polynomial(const Rational& ux, const Rational& uy, std::size_t from, std::size_t to);

}  // namespace csgen

#include "csgen/motion/polynomial.h"

#include <algorithm>
#include <tuple>

#include "csgen/kernel/interval.h"

namespace csgen {

const std::vector<Term>& QuadraticPolynomial::no_terms() {
  static const std::vector<Term> none;
  return none;
}

Term* QuadraticPolynomial::accumulate(int i, int j, const Rational& c) {
  if (sgn(c) == 0) return nullptr;
  // Copy on write: this polynomial's own terms before changing them. (A
  // use count of 1 means no other polynomial holds them, and none can start
  // to while this one is being changed.)
  if (!terms_) {
    terms_ = std::make_shared<std::vector<Term>>();
  } else if (terms_.use_count() > 1) {
    terms_ = std::make_shared<std::vector<Term>>(*terms_);
  }
  std::vector<Term>& terms = *terms_;
  auto key = [](const Term& t) { return std::make_pair(t.i, t.j); };
  auto it = std::lower_bound(terms.begin(), terms.end(), std::make_pair(i, j),
                             [&](const Term& t, const std::pair<int, int>& k) { return key(t) < k; });
  if (it != terms.end() && it->i == i && it->j == j) {
    it->c += c;
    if (sgn(it->c) == 0) {
      terms.erase(it);
      return nullptr;
    }
    return &*it;
  }
  return &*terms.insert(it, Term{i, j, c});
}

void QuadraticPolynomial::convert(Term& t) {
  const Interval e = to_interval(t.c);
  t.c_d = to_double(t.c);
  t.c_lo = e.inf();
  t.c_hi = e.sup();
}

void QuadraticPolynomial::convert_all() {
  if (!terms_) return;
  for (Term& t : *terms_) convert(t);  // (terms_ is this polynomial's own: accumulate made it so)
}

void QuadraticPolynomial::add(int i, int j, const Rational& c) {
  if (Term* t = accumulate(i, j, c)) convert(*t);
}

bool QuadraticPolynomial::is_linear() const {
  return std::none_of(terms().begin(), terms().end(), [](const Term& t) { return t.j >= 0; });
}

int QuadraticPolynomial::degree() const {
  int d = 0;
  for (const Term& t : terms()) d = std::max(d, t.i < 0 ? 0 : (t.j < 0 ? 1 : 2));
  return d;
}

double QuadraticPolynomial::evaluate(const double* q) const {
  return evaluate<double>(q, [](const Term& t) { return t.c_d; });
}

void QuadraticPolynomial::add_gradient(const double* q, double* row) const {
  add_gradient<double>(q, [](const Term& t) { return t.c_d; }, row);
}

Rational QuadraticPolynomial::evaluate_exact(const std::vector<Rational>& q) const {
  return evaluate<Rational>(q.data(), [](const Term& t) { return t.c; });
}

bool operator==(const QuadraticPolynomial& a, const QuadraticPolynomial& b) {
  const std::vector<Term>&at = a.terms(), &bt = b.terms();
  if (at.size() != bt.size()) return false;
  for (std::size_t k = 0; k < at.size(); ++k) {
    const Term &s = at[k], &t = bt[k];
    if (s.i != t.i || s.j != t.j || s.c != t.c) return false;
  }
  return true;
}

namespace {
std::string var_name(int v) { return std::string(v % 2 == 0 ? "x" : "y") + std::to_string(v / 2); }
}  // namespace

std::string QuadraticPolynomial::to_string() const {
  std::string s;
  for (const Term& t : terms()) {
    std::string mono = t.i < 0 ? "" : (t.j < 0 ? var_name(t.i) : var_name(t.i) + "*" + var_name(t.j));
    Rational c = t.c;
    bool negative = sgn(c) < 0;
    if (negative) c = -c;
    std::string coef = (c == 1 && !mono.empty()) ? "" : to_exact_string(c) + (mono.empty() ? "" : "*");
    s += s.empty() ? (negative ? "-" : "") : (negative ? " - " : " + ");
    s += coef + mono;
  }
  return s.empty() ? "0" : s;
}

AffineForm AffineForm::operator+(const AffineForm& o) const {
  AffineForm r = *this;
  r.c += o.c;
  for (const auto& [v, k] : o.a) r.a[v] += k;
  return r;
}

AffineForm AffineForm::operator-(const AffineForm& o) const { return *this + o * Rational(-1); }

AffineForm AffineForm::operator*(const Rational& s) const {
  AffineForm r{c * s, {}};
  for (const auto& [v, k] : a) r.a[v] = k * s;
  return r;
}

QuadraticPolynomial to_polynomial(const AffineForm& f) {
  QuadraticPolynomial p;
  p.accumulate(-1, -1, f.c);
  for (const auto& [v, k] : f.a) p.accumulate(v, -1, k);
  p.convert_all();
  return p;
}

QuadraticPolynomial product(const AffineForm& f, const AffineForm& g) {
  QuadraticPolynomial p;
  p.accumulate(-1, -1, f.c * g.c);
  for (const auto& [v, k] : f.a) p.accumulate(v, -1, k * g.c);
  for (const auto& [v, k] : g.a) p.accumulate(v, -1, k * f.c);
  for (const auto& [v, k] : f.a)
    for (const auto& [w, m] : g.a) p.accumulate(std::min(v, w), std::max(v, w), k * m);
  p.convert_all();
  return p;
}

// (Terms are stored with i <= j: q's are added as they are.)
QuadraticPolynomial operator+(QuadraticPolynomial p, const QuadraticPolynomial& q) {
  for (const Term& t : q.terms()) p.accumulate(t.i, t.j, t.c);
  p.convert_all();
  return p;
}

QuadraticPolynomial operator-(QuadraticPolynomial p, const QuadraticPolynomial& q) {
  for (const Term& t : q.terms()) p.accumulate(t.i, t.j, -t.c);
  p.convert_all();
  return p;
}

QuadraticPolynomial scale(QuadraticPolynomial p, const Rational& s) {
  QuadraticPolynomial r;
  for (const Term& t : p.terms()) r.accumulate(t.i, t.j, t.c * s);
  r.convert_all();
  return r;
}

QuadraticPolynomial orientation_polynomial(const AffinePoint& p, const AffinePoint& q, const AffinePoint& r) {
  return product(q.x - p.x, r.y - p.y) - product(q.y - p.y, r.x - p.x);
}

QuadraticPolynomial dot_polynomial(const AffinePoint& apex, const AffinePoint& q, const AffinePoint& r) {
  return product(q.x - apex.x, r.x - apex.x) + product(q.y - apex.y, r.y - apex.y);
}

QuadraticPolynomial squared_distance_polynomial(const AffinePoint& p, const AffinePoint& q) {
  return dot_polynomial(p, q, q);
}

QuadraticPolynomial direction_cross_polynomial(const Rational& ux, const Rational& uy, std::size_t from, std::size_t to) {
  // ux (y_to - y_from) - uy (x_to - x_from); add() merges and drops zeros,
  // so the terms are the canonical ones whatever the order.
  QuadraticPolynomial p;
  p.add_linear(y_var(to), ux);
  p.add_linear(y_var(from), -ux);
  p.add_linear(x_var(to), -uy);
  p.add_linear(x_var(from), uy);
  return p;
}

}  // namespace csgen

#include "poly.h"

#include <algorithm>
#include <stdexcept>

namespace csgen::proofs {

Poly Poly::constant(const Rational& c) {
  Poly p;
  p.add_term(c, -1, -1);
  p.canonicalize();
  return p;
}

Poly Poly::variable(int i) {
  Poly p;
  p.add_term(Rational(1), i, -1);
  return p;
}

Poly Poly::from_terms(std::vector<Term> terms) {
  Poly p;
  for (const Term& t : terms) p.add_term(t.c, t.i, t.j);
  p.canonicalize();
  return p;
}

int Poly::max_variable() const {
  int m = -1;
  for (const Term& t : terms_) m = std::max({m, t.i, t.j});
  return m;
}

void Poly::add_term(const Rational& c, int i, int j) {
  // Canonical variable order within a term: -1 last, else ascending.
  if (i < 0 && j >= 0) std::swap(i, j);
  if (j >= 0 && j < i) std::swap(i, j);
  terms_.push_back({c, i, j});
}

void Poly::canonicalize() {
  std::sort(terms_.begin(), terms_.end(), [](const Term& a, const Term& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  });
  std::vector<Term> out;
  for (const Term& t : terms_) {
    if (!out.empty() && out.back().i == t.i && out.back().j == t.j) {
      out.back().c += t.c;
    } else {
      out.push_back(t);
    }
  }
  out.erase(std::remove_if(out.begin(), out.end(), [](const Term& t) { return t.c == 0; }), out.end());
  terms_ = std::move(out);
}

Poly& Poly::operator+=(const Poly& b) {
  for (const Term& t : b.terms_) add_term(t.c, t.i, t.j);
  canonicalize();
  return *this;
}

Poly& Poly::operator-=(const Poly& b) {
  for (const Term& t : b.terms_) add_term(-t.c, t.i, t.j);
  canonicalize();
  return *this;
}

Poly& Poly::operator*=(const Rational& c) {
  for (Term& t : terms_) t.c *= c;
  canonicalize();
  return *this;
}

Poly operator*(const Poly& a, const Poly& b) {
  Poly p;
  for (const Term& s : a.terms_) {
    for (const Term& t : b.terms_) {
      if (s.j >= 0 || t.j >= 0) throw std::logic_error("Poly: product of degree > 2");
      p.add_term(s.c * t.c, s.i, t.i);
    }
  }
  p.canonicalize();
  return p;
}

bool operator==(const Poly& a, const Poly& b) {
  if (a.terms_.size() != b.terms_.size()) return false;
  for (std::size_t k = 0; k < a.terms_.size(); ++k) {
    const Term &s = a.terms_[k], &t = b.terms_[k];
    if (s.i != t.i || s.j != t.j || s.c != t.c) return false;
  }
  return true;
}

Rational Poly::evaluate(const std::vector<Rational>& x) const {
  Rational v(0);
  for (const Term& t : terms_) {
    Rational m = t.c;
    if (t.i >= 0) m *= x.at(std::size_t(t.i));
    if (t.j >= 0) m *= x.at(std::size_t(t.j));
    v += m;
  }
  return v;
}

Poly Poly::substitute(const std::map<int, Rational>& fixed) const {
  Poly p;
  for (const Term& t : terms_) {
    Rational c = t.c;
    int i = t.i, j = t.j;
    if (i >= 0 && fixed.count(i)) {
      c *= fixed.at(i);
      i = -1;
    }
    if (j >= 0 && fixed.count(j)) {
      c *= fixed.at(j);
      j = -1;
    }
    p.add_term(c, i, j);
  }
  p.canonicalize();
  return p;
}

std::string variable_name(int v) { return std::string(v % 2 == 0 ? "x" : "y") + std::to_string(v / 2); }

std::string Poly::to_string() const {
  if (terms_.empty()) return "0";
  std::string s;
  for (const Term& t : terms_) {
    if (!s.empty()) s += " + ";
    s += to_exact_string(t.c);
    if (t.i >= 0) s += " " + variable_name(t.i);
    if (t.j >= 0) s += " " + variable_name(t.j);
  }
  return s;
}

bool proportional(const Poly& f, const Poly& g) {
  if (f.terms().size() != g.terms().size() || f.is_zero()) return false;
  const Rational lambda = f.terms()[0].c / g.terms()[0].c;
  for (std::size_t k = 0; k < f.terms().size(); ++k) {
    const Term &s = f.terms()[k], &t = g.terms()[k];
    if (s.i != t.i || s.j != t.j || s.c != lambda * t.c) return false;
  }
  return true;
}

}  // namespace csgen::proofs

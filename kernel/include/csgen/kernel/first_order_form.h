#pragma once
// First-order forms in one parameter: a quantity over a path piece,
// enclosed as c0 + c1 sigma + rest for every sigma in the piece's range S
// (sigma = s - s_mid), where c0, c1 and rest are intervals of the number
// type I (CGAL's Interval_nt in the generator, the checker's own MPFR
// interval there). A coordinate of a tube, centre + sigma tangent +- radius,
// is such a form exactly; sums keep the sigma term exact, and a product
// keeps its first-order term and puts the rest (c1 d1 sigma^2, the radii's
// products) into `rest`. So a predicate that moves linearly along the piece
// keeps its variation tied to sigma, where the piece's hull box treats every
// coordinate as independent: a link turning past A's vertex has an
// orientation falling from 0.1 to 0.01, enclosed as that, where its hull
// box reaches below zero.
//
// The enclosure is per configuration: for every sigma in S the value at
// sigma lies in c0 + c1 sigma + rest, so a certain sign of range() holds at
// every configuration of the piece, which is what a classification needs.
// Only + - * and comparisons through range() are offered: every predicate
// of csgen is a polynomial of degree <= 2 in the coordinates.
//
// Requirements on I: I(int), copy, + - * (inclusion monotone, outward
// rounded), unary -. The caller supplies S and an enclosure of sigma^2 over
// S (Parameter), each with its own number type's rounding.

#include <cassert>

namespace csgen {

template <class I>
struct FormParameter {
  I sigma;     // S
  I sigma_sq;  // an enclosure of { sigma^2 : sigma in S } (non-negative)
};

template <class I>
class FirstOrderForm {
 public:
  FirstOrderForm() : c0_(0), c1_(0), rest_(0) {}
  FirstOrderForm(int v) : c0_(v), c1_(0), rest_(0) {}  // NOLINT(google-explicit-constructor): templates write NT(0)
  // A constant (an exact number's enclosure: A's vertex, a velocity bound).
  static FirstOrderForm constant(const I& v) {
    FirstOrderForm f;
    f.c0_ = v;
    return f;
  }
  // c0 + c1 sigma + rest over `p` (which must outlive the form).
  FirstOrderForm(const I& c0, const I& c1, const I& rest, const FormParameter<I>& p)
      : c0_(c0), c1_(c1), rest_(rest), p_(&p) {}

  const I& c0() const { return c0_; }
  const I& c1() const { return c1_; }
  const I& rest() const { return rest_; }
  bool is_constant() const { return p_ == nullptr; }

  // Every value the form takes over S: c0 + c1 S + rest.
  I range() const { return p_ ? I(c0_ + c1_ * p_->sigma + rest_) : I(c0_ + rest_); }

  FirstOrderForm& operator+=(const FirstOrderForm& b) {
    c0_ += b.c0_;
    c1_ += b.c1_;
    rest_ += b.rest_;
    adopt(b);
    return *this;
  }
  FirstOrderForm& operator-=(const FirstOrderForm& b) {
    c0_ -= b.c0_;
    c1_ -= b.c1_;
    rest_ -= b.rest_;
    adopt(b);
    return *this;
  }
  friend FirstOrderForm operator+(FirstOrderForm a, const FirstOrderForm& b) { return a += b; }
  friend FirstOrderForm operator-(FirstOrderForm a, const FirstOrderForm& b) { return a -= b; }
  friend FirstOrderForm operator-(const FirstOrderForm& a) {
    FirstOrderForm r = a;
    r.c0_ = -a.c0_;
    r.c1_ = -a.c1_;
    r.rest_ = -a.rest_;
    return r;
  }
  // (a0 + a1 s + ra)(b0 + b1 s + rb) = a0 b0 + (a0 b1 + a1 b0) s
  //   + [a1 b1 s^2 + (a0 + a1 s) rb + (b0 + b1 s) ra + ra rb]:
  // each bracketed term enclosed over S (s^2 by the parameter's own bound).
  friend FirstOrderForm operator*(const FirstOrderForm& a, const FirstOrderForm& b) {
    if (a.is_constant() && b.is_constant()) return constant_product(a, b);
    assert(a.is_constant() || b.is_constant() || a.p_ == b.p_);  // (forms of one piece only)
    const FormParameter<I>& p = a.p_ ? *a.p_ : *b.p_;
    FirstOrderForm r;
    r.p_ = &p;
    r.c0_ = a.c0_ * b.c0_;
    r.c1_ = a.c0_ * b.c1_ + a.c1_ * b.c0_;
    const I a_lin = a.c0_ + a.c1_ * p.sigma, b_lin = b.c0_ + b.c1_ * p.sigma;
    r.rest_ = a.c1_ * b.c1_ * p.sigma_sq + a_lin * b.rest_ + b_lin * a.rest_ + a.rest_ * b.rest_;
    return r;
  }
  FirstOrderForm& operator*=(const FirstOrderForm& b) { return *this = *this * b; }

 private:
  static FirstOrderForm constant_product(const FirstOrderForm& a, const FirstOrderForm& b) {
    FirstOrderForm r;
    r.c0_ = a.c0_ * b.c0_;
    r.rest_ = a.c0_ * b.rest_ + b.c0_ * a.rest_ + a.rest_ * b.rest_;
    return r;
  }
  void adopt(const FirstOrderForm& b) {
    if (!p_) p_ = b.p_;
  }

  I c0_, c1_, rest_;
  const FormParameter<I>* p_ = nullptr;  // null: a constant (c1 = 0)
};

}  // namespace csgen

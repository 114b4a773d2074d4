#pragma once
// The checker's Krawczyk tests, in 127-bit MPFR intervals (ival.h): the point
// test for a state box, the parametric test for a path piece, and the
// enclosure of q'(s) next to a changing end. The preconditioner is the
// checker's own float inverse of the Jacobian (any matrix makes the tests
// sound; a good one makes them pass).

#include <optional>
#include <vector>

#include "arith.h"
#include "poly.h"

namespace csgen::proofs {

struct RBox {  // exact bounds
  std::vector<Rational> lo, hi;
  std::size_t size() const { return lo.size(); }
};

struct Row {  // a segment row: (1 - s) p0 + s p1
  Poly p0, p1;
};

struct Tube {  // a path piece: centre line c + (s - s_mid) t, half-widths r
  Rational s_lo, s_hi;
  std::vector<Rational> c, t, r;
  Rational s_mid() const { return (s_lo + s_hi) / 2; }
};

// A polynomial with its coefficients converted to intervals once (a
// segment's rows serve all its pieces).
struct CompiledPoly {
  struct T {
    Ival c;
    double cd;  // the coefficient rounded to a double (for float Jacobians)
    int i, j;
  };
  std::vector<T> terms;
  explicit CompiledPoly(const Poly& p);
};
struct CompiledRow {
  CompiledPoly p0, p1;
  bool constant;          // p0 == p1: the row does not depend on s (no blending)
  std::vector<int> vars;  // the variables p0 or p1 mention (the Jacobian row's nonzeros)
  explicit CompiledRow(const Row& r);
};
std::vector<CompiledRow> compile(const std::vector<Row>& rows);

Ival eval(const Poly& p, const std::vector<Ival>& x);
// Adds the gradient of p at x to g.
void add_gradient(const Poly& p, const std::vector<Ival>& x, std::vector<Ival>& g);

// The float inverse of a row-major n x n matrix (Gauss-Jordan, partial
// pivoting); nullopt when a pivot vanishes or a value is not finite.
std::optional<std::vector<double>> float_inverse(std::vector<double> a, std::size_t n);
// The float Jacobian of polynomials at a float point.
std::vector<double> float_jacobian(const std::vector<Poly>& f, const std::vector<double>& x);

// K(X) inside the interior of X for the square system F, about `centre`
// (which must lie in X): F has exactly one zero in X.
bool point_krawczyk(const std::vector<Poly>& F, const RBox& X, const std::vector<Rational>& centre);

// Every interval of v lies in the box b (exact comparisons).
bool encloses(const RBox& b, const std::vector<Ival>& v);

// Passes: for every s in the tube's interval, G(., s) has exactly one zero
// q(s) with q(s) - x~(s) in [-r, r], and q(s) - x~(s) lies in K (`image`),
// which lies in the stored image when the file gives one (nullptr: none; a
// claim, not needed: the checker goes on with its own K). Two forms of the test are tried, each
// sound: G_q expanded in powers of sigma about the point (c, t) (what
// csgen writes since 2026-12-20), then G_q over the tube's whole box (the
// earlier form; its K is wider, and files made with it must still verify).
enum class ParametricOutcome { Passes, Fails, NotInStoredImage };
ParametricOutcome parametric_krawczyk(const std::vector<Row>& G, const std::vector<CompiledRow>& compiled,
                                      const Tube& tube, const RBox* stored_image, std::vector<Ival>& image);

// An enclosure of q'(s) = -G_q^-1 G_s over the hull of the tube's part for
// s in [a, b] (the whole piece by default), preconditioned, like the
// parametric test, by the float inverse of G_q at the tube's centre, and
// narrowed by the fixed-point iteration x = Y b + (I - Y A) x; nullopt when
// the contraction does not prove it.
std::optional<std::vector<Ival>> velocity_enclosure(const std::vector<Row>& G, const std::vector<CompiledRow>& compiled,
                                                    const Tube& tube);
std::optional<std::vector<Ival>> velocity_enclosure(const std::vector<Row>& G, const std::vector<CompiledRow>& compiled,
                                                    const Tube& tube, const Rational& a, const Rational& b);

// The tube's box at s, and its hull over the whole piece (exact).
RBox tube_at(const Tube& tube, const Rational& s);
RBox tube_hull(const Tube& tube);
// The hull of the tube's part over s in [a, b] (within [s_lo, s_hi]).
RBox tube_hull(const Tube& tube, const Rational& a, const Rational& b);
// c + (s - s_mid) t + K (exact, K's bounds given exactly).
RBox enclosure_at(const Tube& tube, const RBox& k, const Rational& s);
bool inside(const RBox& inner, const RBox& outer);
// The intervals' box, each bound rounded outwards to a double (exact
// rationals), or exact where it lies beyond the doubles.
RBox outward_box(const std::vector<Ival>& v);

}  // namespace csgen::proofs

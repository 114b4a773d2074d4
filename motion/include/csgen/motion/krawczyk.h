#pragma once
// The Krawczyk test (DESIGN.md §5): for a square system F on a box X with
// centre x~ in X and any preconditioner Y,
//   K(X) = x~ - Y F(x~) + (I - Y F'(X)) (X - x~)  subset of  int X
// proves that F has exactly one zero in X. F'(X) is the interval Jacobian,
// which for our quadratic systems is affine in q, so its natural extension is
// its exact range. Y is a floating-point approximation of F'(x~)^-1; it need
// not be exact for the test to be sound.
//
// Double intervals first (CGAL::Interval_nt, one rounding-mode switch per
// test), MPFI at a given precision when they cannot decide.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "csgen/kernel/rational.h"
#include "csgen/motion/constraint_system.h"

namespace csgen {

// An axis-aligned box with exact rational endpoints.
struct Box {
  std::vector<Rational> lo, hi;
  std::size_t size() const { return lo.size(); }
  std::vector<Rational> midpoint() const;
  Rational max_radius() const;
  bool contains(const std::vector<Rational>& q) const;
  bool contains_in_interior(const Box& inner) const;
  // [c - r, c + r] rounded outward to doubles (exact rational endpoints).
  static Box around(const std::vector<double>& centre, const std::vector<double>& radius);
  // [c - r, c + r] in short decimals: r one significant digit, at least
  // `radius`; c (into *exact_centre) the decimal nearest `centre` on a grid
  // r / 1000 or finer. A certificate's box written in a third of the
  // characters of a double's exact value.
  static Box short_around(const std::vector<double>& centre, double radius, std::vector<Rational>* exact_centre);
};

// A box with double bounds, each exactly the rational it is (the hot loops'
// form; bounds computed into it are rounded outwards).
struct DoubleBox {
  std::vector<double> lo, hi;
  std::size_t size() const { return lo.size(); }
  Box exact() const;  // the same box with rational bounds
};

// A dense n x n matrix of exact rationals (row major). When every entry is a
// double (a preconditioner computed in floating point), `doubles` holds them
// and `a` is empty: each double is the entry's exact value, so no test
// needs the rationals (a state keeps its certificate's matrix for the whole
// run, and n^2 rationals were most of it).
struct RationalMatrix {
  std::size_t n = 0;
  std::vector<Rational> a;      // the entries, or empty when `doubles` holds them
  std::vector<double> doubles;  // empty, or exactly the entries
  Rational at(std::size_t i, std::size_t j) const { return a.empty() ? Rational(doubles[i * n + j]) : a[i * n + j]; }
};

struct KrawczykResult {
  bool passed = false;
  int failing_component = -1;  // first i with K_i not inside int X_i
  double contraction = 0;      // max_i width(K_i) / width(X_i), for diagnostics
  int precision_bits = 53;
};

// Double-interval Krawczyk test.
KrawczykResult krawczyk_test_double(const SquareSystem& system, const Box& X, const std::vector<Rational>& centre,
                                    const RationalMatrix& Y);
// The same test in MPFI at `bits` precision.
KrawczykResult krawczyk_test_mpfi(const SquareSystem& system, const Box& X, const std::vector<Rational>& centre,
                                  const RationalMatrix& Y, int bits);

// Floating-point helpers that guide the search (never decide anything).
std::vector<double> evaluate(const SquareSystem& system, const std::vector<double>& q);
std::vector<double> jacobian(const SquareSystem& system, const std::vector<double>& q);  // row major
// The inverse of a row-major n x n float matrix; nullopt when it is
// numerically singular (rcond < 1e-14) or not finite.
std::optional<std::vector<double>> float_inverse(const std::vector<double>& J, std::size_t n);
// Y ~ J(q)^-1 in double (its doubles only); nullopt when J is numerically
// singular.
std::optional<RationalMatrix> double_preconditioner(const SquareSystem& system, const std::vector<double>& q);
// Newton refinement of a centre and Y ~ J^-1 at `bits` precision (MPFR),
// iterated until the step is below 2^-(bits - 8) relative to the centre's
// scale (at most `iterations` steps; near-singular systems converge slowly).
struct HighPrecisionCentre {
  std::vector<Rational> centre;
  RationalMatrix Y;
  Rational residual_bound;  // max |F_i(centre)| enclosure upper end
};
std::optional<HighPrecisionCentre> refine_centre_mpfi(const SquareSystem& system, const std::vector<Rational>& start,
                                                      int bits, int iterations = 80);

struct KrawczykStats {
  std::uint64_t double_tests = 0, double_passes = 0;
  std::uint64_t mpfi_tests = 0, mpfi_passes = 0;
  std::uint64_t escalations = 0;  // certifications that needed MPFI
  void merge(const KrawczykStats& o);
};
KrawczykStats& krawczyk_stats();  // this thread's counters

}  // namespace csgen

#pragma once
// Parametric Krawczyk tests on pieces of a segment (DESIGN.md §5).
//
// A piece covers s in S = [s_lo, s_hi] with a moving centre along the
// tangent, x~(s) = c + (s - s_mid) t, and a tube of half-widths R around it.
// In the moving frame q = x~(s) + r the test is
//   K = -Y H(0, S) + (I - Y H_r(R, S)) R  subset of  int [-R, R],
// H(r, s) = G(x~(s) + r, s); it proves that for every s in S the segment
// system has exactly one zero q(s) with q(s) - x~(s) in [-R, R], and that
// zero lies in x~(s) + K. H(0, s) is a cubic polynomial in sigma = s - s_mid
// whose coefficients are evaluated at the point (c, t) first, so the linear
// term that the tangent cancels is not blown up by interval dependency.

#include <optional>
#include <vector>

#include "csgen/motion/krawczyk.h"
#include "csgen/motion/path_system.h"

namespace csgen {

struct TubePiece {
  Rational s_lo, s_hi;  // the piece's s-interval
  Rational s_mid;       // where the centre c is taken
  std::vector<Rational> centre, tangent, radius;
  RationalMatrix Y;
  int precision_bits = 53;
  std::vector<Rational> k_lo, k_hi;  // the Krawczyk image (set when the test passes)
};

struct ParametricResult {
  bool passed = false;
  int failing_component = -1;
  double contraction = 0;  // max_i |K_i| / R_i
  std::vector<Rational> k_lo, k_hi;
};

ParametricResult parametric_krawczyk_double(const PathSegment& segment, const TubePiece& piece);
ParametricResult parametric_krawczyk_mpfi(const PathSegment& segment, const TubePiece& piece, int bits);

// The box holding the piece's whole tube: c + [s_lo - s_mid, s_hi - s_mid] t + [-R, R]
// (exact rational endpoints, rounded outwards).
Box tube_hull(const TubePiece& piece);
// The tube's box at one s: c + (s - s_mid) t + [-R, R].
Box tube_at(const TubePiece& piece, const Rational& s);
// Where the zero lies at s: c + (s - s_mid) t + K.
Box enclosure_at(const TubePiece& piece, const Rational& s);

// An enclosure of q'(s) = -G_q^-1 G_s over a box and an s-interval (interval
// linear system solved by the Krawczyk contraction with preconditioner Y);
// nullopt when ||I - Y G_q|| >= 1 there.
std::optional<Box> derivative_enclosure(const PathSegment& segment, const Box& box, const Rational& s_lo,
                                        const Rational& s_hi, const RationalMatrix& Y);

}  // namespace csgen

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
// and H_r a quadratic in sigma plus a term linear in R, their coefficients
// evaluated at the point (c, t) first (and Y H(0, s) summed power by power),
// so the linear term that the tangent cancels is not blown up by interval
// dependency.
//
// Every number of a tube is a double and stands for exactly the rational it
// is, or (a centre or tangent coordinate with its places given) for the
// short decimal it is the double nearest to: the certificate's values are
// these rationals, written exactly. Bounds
// computed from a tube are rounded outwards (or inwards where a containment
// must be proven). The preconditioner Y is not part of a tube: any Y makes
// the test sound, and generator and checker each take the float inverse of
// G_q at (c, s_mid).

#include <optional>
#include <vector>

#include "csgen/motion/krawczyk.h"
#include "csgen/motion/path_system.h"

namespace csgen {

struct Tube {
  double s_lo = 0, s_hi = 0;  // dyadic rationals in [0, 1]
  std::vector<double> centre, tangent, radius;
  // Where not empty, centre[i] (tangent[i]) stands for the decimal with
  // centre_places[i] places it is the double nearest to (kernel's
  // round_to_decimal), which is then its exact value: "3.3589261870"
  // written instead of "14426478123/4294967296". -1, or empty: the double
  // itself.
  std::vector<signed char> centre_places, tangent_places;
  double s_mid() const { return 0.5 * (s_lo + s_hi); }  // exact: halving a dyadic in [0, 1]
  std::size_t size() const { return centre.size(); }
};

// A centre-line number's places (-1: the double itself).
inline int places_of(const std::vector<signed char>& places, std::size_t i) { return i < places.size() ? places[i] : -1; }
// The exact value of centre[i] / tangent[i] (`v` one of them, `places`
// its places), and a double enclosure of it.
Rational line_number_exact(const std::vector<double>& v, const std::vector<signed char>& places, std::size_t i);
void line_number_bounds(const std::vector<double>& v, const std::vector<signed char>& places, std::size_t i, double& lo,
                        double& hi);

struct ParametricResult {
  bool passed = false;
  int failing_component = -1;
  double contraction = 0;  // max_i |K_i| / R_i
  int precision_bits = 53;
  DoubleBox image;         // K, outward (relative to the centre line)
};

// The float inverse of G_q(c, s_mid); nullopt when it is singular or not finite.
std::optional<std::vector<double>> tube_preconditioner(const PathSegment& segment, const Tube& tube);

// The test in double intervals (bits = 53) or MPFI at `bits`.
ParametricResult parametric_krawczyk(const PathSegment& segment, const Tube& tube, const std::vector<double>& Y,
                                     int bits = 53);

// The box holding the whole tube, outward.
DoubleBox tube_hull(const Tube& tube);
// The box holding the tube's part over s in [a, b] (within [s_lo, s_hi]), outward.
DoubleBox tube_hull(const Tube& tube, double a, double b);
// Where the zero lies at s, c + (s - s_mid) t + K, outward.
DoubleBox enclosure_at(const Tube& tube, const DoubleBox& image, double s);
// The tube's box at s, exactly.
Box tube_at_exact(const Tube& tube, const Rational& s);
// inner (outward bounds) lies in the tube's box at s (inward bounds).
bool inside_tube_at(const DoubleBox& inner, const Tube& tube, double s);
// The rational box `inner` inside the tube's box at s (a dyadic double),
// exactly: decided in double intervals where they can (inner's bounds
// rounded outwards, the tube's box inwards), else in rationals.
bool box_inside_tube_at(const Box& inner, const Tube& tube, double s);

// An enclosure of q'(s) = -G_q^-1 G_s over a box and an s-interval (interval
// linear system solved by the Krawczyk contraction with preconditioner Y,
// then narrowed by its fixed-point iteration); nullopt when
// ||I - Y G_q|| >= 1 there.
std::optional<DoubleBox> derivative_enclosure(const PathSegment& segment, const DoubleBox& box, double s_lo, double s_hi,
                                              const std::vector<double>& Y);

}  // namespace csgen

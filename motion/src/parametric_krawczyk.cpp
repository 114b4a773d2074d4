#include "csgen/motion/parametric_krawczyk.h"

#include <cmath>

#include "csgen/kernel/interval.h"
#include "csgen/kernel/mpfi_interval.h"

namespace csgen {
namespace {

template <class NT>
struct Ops;
template <>
struct Ops<Interval> {
  static Interval make(const Rational& q, int) { return to_interval(q); }
  static Interval hull(const Rational& lo, const Rational& hi, int) {
    return Interval(to_interval(lo).inf(), to_interval(hi).sup());
  }
  static Interval coef(const Term& t, int) { return Interval(t.c_lo, t.c_hi); }
  // Strictly inside (-R, R), R an exact rational.
  static bool strictly_inside(const Interval& k, const Rational& R) {
    Interval r = to_interval(R);
    return k.inf() > -r.inf() && k.sup() < r.inf();
  }
  static Rational lo(const Interval& v) { return rational_from_double(v.inf()); }
  static Rational hi(const Interval& v) { return rational_from_double(v.sup()); }
  static double magnitude(const Interval& v) { return std::max(std::fabs(v.inf()), std::fabs(v.sup())); }
};
template <>
struct Ops<MpfiInterval> {
  static MpfiInterval make(const Rational& q, int bits) { return MpfiInterval(q, bits); }
  static MpfiInterval hull(const Rational& lo, const Rational& hi, int bits) { return MpfiInterval(lo, hi, bits); }
  static MpfiInterval coef(const Term& t, int bits) { return MpfiInterval(t.c, bits); }
  static bool strictly_inside(const MpfiInterval& k, const Rational& R) {
    return k.lower_exact() > -R && k.upper_exact() < R;
  }
  static Rational lo(const MpfiInterval& v) { return v.lower_exact(); }
  static Rational hi(const MpfiInterval& v) { return v.upper_exact(); }
  static double magnitude(const MpfiInterval& v) { return std::max(std::fabs(v.lower()), std::fabs(v.upper())); }
};

// p(c + sigma t) = alpha + beta sigma + gamma sigma^2 at the point (c, t).
template <class NT>
void expand_along(const QuadraticPolynomial& p, const std::vector<NT>& c, const std::vector<NT>& t, int bits, NT& alpha,
                  NT& beta, NT& gamma) {
  alpha = NT(0);
  beta = NT(0);
  gamma = NT(0);
  for (const Term& term : p.terms()) {
    NT k = Ops<NT>::coef(term, bits);
    if (term.i < 0) {
      alpha += k;
    } else if (term.j < 0) {
      alpha += k * c[std::size_t(term.i)];
      beta += k * t[std::size_t(term.i)];
    } else {
      const std::size_t i = std::size_t(term.i), j = std::size_t(term.j);
      alpha += k * c[i] * c[j];
      beta += k * (c[i] * t[j] + t[i] * c[j]);
      gamma += k * t[i] * t[j];
    }
  }
}

template <class NT>
ParametricResult parametric_core(const PathSegment& seg, const TubePiece& piece, int bits) {
  const std::size_t n = seg.size();
  std::vector<NT> c, t, R, Y;
  for (std::size_t i = 0; i < n; ++i) {
    c.push_back(Ops<NT>::make(piece.centre[i], bits));
    t.push_back(Ops<NT>::make(piece.tangent[i], bits));
    R.push_back(Ops<NT>::hull(-piece.radius[i], piece.radius[i], bits));
  }
  if (!piece.Y.doubles.empty() && bits == 53) {
    for (double y : piece.Y.doubles) Y.push_back(NT(y));
  } else {
    for (const auto& y : piece.Y.a) Y.push_back(Ops<NT>::make(y, bits));
  }
  const NT sm = Ops<NT>::make(piece.s_mid, bits);
  const NT one(1);
  const NT sigma = Ops<NT>::hull(piece.s_lo - piece.s_mid, piece.s_hi - piece.s_mid, bits);
  const NT S = Ops<NT>::hull(piece.s_lo, piece.s_hi, bits);
  // H(0, S): cubic in sigma per row.
  std::vector<NT> H0(n);
  for (std::size_t i = 0; i < n; ++i) {
    NT a0, b0, g0, a1, b1, g1;
    expand_along(seg.rows[i].p0, c, t, bits, a0, b0, g0);
    expand_along(seg.rows[i].p1, c, t, bits, a1, b1, g1);
    NT k0 = (one - sm) * a0 + sm * a1;
    NT k1 = (one - sm) * b0 - a0 + sm * b1 + a1;
    NT k2 = (one - sm) * g0 - b0 + sm * g1 + b1;
    NT k3 = g1 - g0;
    H0[i] = k0 + sigma * (k1 + sigma * (k2 + sigma * k3));
  }
  // H_r(R, S) = (1 - S) grad p0(X) + S grad p1(X), X = c + sigma t + R.
  std::vector<NT> X(n), J(n * n, NT(0));
  for (std::size_t i = 0; i < n; ++i) X[i] = c[i] + sigma * t[i] + R[i];
  std::vector<NT> g0(n), g1(n);
  auto coef = [bits](const Term& term) { return Ops<NT>::coef(term, bits); };
  for (std::size_t i = 0; i < n; ++i) {
    std::fill(g0.begin(), g0.end(), NT(0));
    std::fill(g1.begin(), g1.end(), NT(0));
    seg.rows[i].p0.add_gradient(X.data(), coef, g0.data());
    seg.rows[i].p1.add_gradient(X.data(), coef, g1.data());
    for (std::size_t j = 0; j < n; ++j) J[i * n + j] = (one - S) * g0[j] + S * g1[j];
  }
  ParametricResult r;
  for (std::size_t i = 0; i < n; ++i) {
    NT k(0);
    for (std::size_t j = 0; j < n; ++j) k -= Y[i * n + j] * H0[j];
    for (std::size_t j = 0; j < n; ++j) {
      NT m(i == j ? 1 : 0);
      for (std::size_t l = 0; l < n; ++l) m -= Y[i * n + l] * J[l * n + j];
      k += m * R[j];
    }
    const double rad = to_double(piece.radius[i]);
    r.contraction = std::max(r.contraction, rad > 0 ? Ops<NT>::magnitude(k) / rad : INFINITY);
    if (!Ops<NT>::strictly_inside(k, piece.radius[i]) && r.failing_component < 0) r.failing_component = int(i);
    r.k_lo.push_back(Ops<NT>::lo(k));
    r.k_hi.push_back(Ops<NT>::hi(k));
  }
  r.passed = r.failing_component < 0;
  return r;
}

}  // namespace

ParametricResult parametric_krawczyk_double(const PathSegment& seg, const TubePiece& piece) {
  RoundingGuard guard;
  ParametricResult r = parametric_core<Interval>(seg, piece, 53);
  ++krawczyk_stats().double_tests;
  if (r.passed) ++krawczyk_stats().double_passes;
  return r;
}

ParametricResult parametric_krawczyk_mpfi(const PathSegment& seg, const TubePiece& piece, int bits) {
  MpfiPrecisionScope scope(bits);
  ParametricResult r = parametric_core<MpfiInterval>(seg, piece, bits);
  ++krawczyk_stats().mpfi_tests;
  if (r.passed) ++krawczyk_stats().mpfi_passes;
  return r;
}

namespace {
Box shifted(const TubePiece& p, const Rational& sig_lo, const Rational& sig_hi, const std::vector<Rational>& lo,
            const std::vector<Rational>& hi) {
  Box b;
  for (std::size_t i = 0; i < p.centre.size(); ++i) {
    const Rational& t = p.tangent[i];
    Rational a = t * sig_lo, z = t * sig_hi;
    b.lo.push_back(p.centre[i] + std::min(a, z) + lo[i]);
    b.hi.push_back(p.centre[i] + std::max(a, z) + hi[i]);
  }
  return b;
}
std::vector<Rational> negated(const std::vector<Rational>& v) {
  std::vector<Rational> out;
  for (const auto& x : v) out.push_back(-x);
  return out;
}
}  // namespace

Box tube_hull(const TubePiece& p) {
  return shifted(p, p.s_lo - p.s_mid, p.s_hi - p.s_mid, negated(p.radius), p.radius);
}

Box tube_at(const TubePiece& p, const Rational& s) {
  return shifted(p, s - p.s_mid, s - p.s_mid, negated(p.radius), p.radius);
}

Box enclosure_at(const TubePiece& p, const Rational& s) { return shifted(p, s - p.s_mid, s - p.s_mid, p.k_lo, p.k_hi); }

std::optional<Box> derivative_enclosure(const PathSegment& seg, const Box& box, const Rational& s_lo, const Rational& s_hi,
                                        const RationalMatrix& Ym) {
  const std::size_t n = seg.size();
  RoundingGuard guard;
  std::vector<Interval> X(n), Y(n * n), A(n * n, Interval(0)), b(n);
  for (std::size_t i = 0; i < n; ++i) X[i] = Interval(to_interval(box.lo[i]).inf(), to_interval(box.hi[i]).sup());
  for (std::size_t k = 0; k < n * n; ++k) Y[k] = Ym.doubles.empty() ? to_interval(Ym.a[k]) : Interval(Ym.doubles[k]);
  const Interval S(to_interval(s_lo).inf(), to_interval(s_hi).sup()), one(1);
  auto coef = [](const Term& t) { return Interval(t.c_lo, t.c_hi); };
  std::vector<Interval> g0(n), g1(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::fill(g0.begin(), g0.end(), Interval(0));
    std::fill(g1.begin(), g1.end(), Interval(0));
    seg.rows[i].p0.add_gradient(X.data(), coef, g0.data());
    seg.rows[i].p1.add_gradient(X.data(), coef, g1.data());
    for (std::size_t j = 0; j < n; ++j) A[i * n + j] = (one - S) * g0[j] + S * g1[j];
    b[i] = -(seg.rows[i].p1.evaluate(X.data(), coef) - seg.rows[i].p0.evaluate(X.data(), coef));
  }
  // x = Y b + (I - Y A) x for every solution; ||I - Y A|| = rho < 1 bounds |x| by |Y b| / (1 - rho).
  std::vector<Interval> C(n * n), z(n, Interval(0));
  double rho = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double row = 0;
    for (std::size_t j = 0; j < n; ++j) {
      Interval m(i == j ? 1 : 0);
      for (std::size_t l = 0; l < n; ++l) m -= Y[i * n + l] * A[l * n + j];
      C[i * n + j] = m;
      row += std::max(std::fabs(m.inf()), std::fabs(m.sup()));  // rounded up: sums of upper bounds in round-up mode
    }
    for (std::size_t l = 0; l < n; ++l) z[i] += Y[i * n + l] * b[l];
    rho = std::max(rho, row);
  }
  if (!(rho < 1)) return std::nullopt;
  double zmax = 0;
  for (const auto& v : z) zmax = std::max(zmax, std::max(std::fabs(v.inf()), std::fabs(v.sup())));
  const Interval one_minus_rho = Interval(1) - Interval(rho);
  const double beta = (Interval(zmax) / one_minus_rho).sup();
  Box out;
  for (std::size_t i = 0; i < n; ++i) {
    Interval q = z[i];
    for (std::size_t j = 0; j < n; ++j) q += C[i * n + j] * Interval(-beta, beta);
    double lo = std::max(q.inf(), -beta), hi = std::min(q.sup(), beta);
    out.lo.push_back(rational_from_double(lo));
    out.hi.push_back(rational_from_double(hi));
  }
  return out;
}

}  // namespace csgen

#include "csgen/motion/parametric_krawczyk.h"

#include <cmath>
#include <type_traits>

#include "csgen/kernel/interval.h"
#include "csgen/kernel/mpfi_interval.h"

namespace csgen {
namespace {

template <class NT>
struct Ops;
template <>
struct Ops<Interval> {
  static Interval make(double v, int) { return Interval(v); }
  static Interval hull(double lo, double hi, int) { return Interval(lo, hi); }
  static Interval coef(const Term& t, int) { return Interval(t.c_lo, t.c_hi); }
  static double lo(const Interval& v) { return v.inf(); }
  static double hi(const Interval& v) { return v.sup(); }
};
template <>
struct Ops<MpfiInterval> {
  static MpfiInterval make(double v, int bits) { return MpfiInterval(v, v, bits); }  // exact: bits >= 53
  static MpfiInterval hull(double lo, double hi, int bits) { return MpfiInterval(lo, hi, bits); }
  static MpfiInterval coef(const Term& t, int bits) { return MpfiInterval(t.c, bits); }
  static double lo(const MpfiInterval& v) { return v.lower(); }
  static double hi(const MpfiInterval& v) { return v.upper(); }
};

// A centre-line number as NT: the double, or an enclosure of the decimal
// it stands for (MPFI: the decimal itself, rounded outwards at `bits`).
template <class NT>
NT line_number(const std::vector<double>& v, const std::vector<signed char>& places, std::size_t i, int bits) {
  if (places_of(places, i) < 0) return Ops<NT>::make(v[i], bits);
  if constexpr (std::is_same_v<NT, MpfiInterval>) {
    return MpfiInterval(line_number_exact(v, places, i), bits);
  } else {
    double lo = 0, hi = 0;
    line_number_bounds(v, places, i, lo, hi);
    return Ops<NT>::hull(lo, hi, bits);
  }
}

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

// Adds the gradient of p's quadratic part at v to g: d/dv of p along v
// (the Hessian, constant for a quadratic, times v).
template <class NT>
void add_hessian_times(const QuadraticPolynomial& p, const std::vector<NT>& v, int bits, NT* g) {
  for (const Term& term : p.terms()) {
    if (term.j < 0) continue;
    const NT k = Ops<NT>::coef(term, bits);
    g[term.i] += k * v[std::size_t(term.j)];
    g[term.j] += k * v[std::size_t(term.i)];
  }
}

// With x = c + sigma t + r and s = s_mid + sigma (the moving frame), the
// residual on the centre line and G_q are exactly
//   H(0, s) = k0 + sigma k1 + sigma^2 k2 + sigma^3 k3   (per row),
//   G_q = A0 + sigma A1 + sigma^2 A2 + B(r, s),
// A0 = G_q(c, s_mid), A1 = (1 - s_mid) H0 t + s_mid H1 t + grad p1(c) - grad p0(c),
// A2 = (H1 - H0) t, B = (1 - s) H0 r + s H1 r (Hk the rows' Hessians). The
// coefficients come from the point (c, t), so the interval sigma enters only
// through its powers, and Y H(0, s) is summed power by power before sigma
// comes in: the tangent's cancellation in k1 and the rows' cancellations in
// Y k survive. (Evaluating G_q over the whole box c + sigma t + R, and H(0, s)
// row by row before multiplying by Y, gave K about twice as wide: pieces
// were cut by the contraction, 40 % more of them; docs/performance.md.)
template <class NT>
ParametricResult parametric_core(const PathSegment& seg, const Tube& tube, const std::vector<double>& Yd, int bits) {
  const std::size_t n = seg.size();
  const NT one(1);
  std::vector<NT> c, t, R, Y;
  for (std::size_t i = 0; i < n; ++i) {
    c.push_back(line_number<NT>(tube.centre, tube.centre_places, i, bits));
    t.push_back(line_number<NT>(tube.tangent, tube.tangent_places, i, bits));
    R.push_back(Ops<NT>::hull(-tube.radius[i], tube.radius[i], bits));
  }
  for (double y : Yd) Y.push_back(Ops<NT>::make(y, bits));
  const NT sm = Ops<NT>::make(tube.s_mid(), bits);
  const NT S = Ops<NT>::hull(tube.s_lo, tube.s_hi, bits);
  const NT sigma = S - sm;
  auto coef = [bits](const Term& term) { return Ops<NT>::coef(term, bits); };
  // The k's per row, and G_q over the tube as A0 + sigma (A1 + sigma A2) + B.
  std::vector<NT> k(4 * n), J(n * n);
  std::vector<NT> g0(n), g1(n), h0(n), h1(n), r0(n), r1(n);
  for (std::size_t i = 0; i < n; ++i) {
    NT a0, b0, c0, a1, b1, c1;
    const QuadraticPolynomial &p0 = seg.rows[i].p0, &p1 = seg.rows[i].p1;
    expand_along(p0, c, t, bits, a0, b0, c0);
    expand_along(p1, c, t, bits, a1, b1, c1);
    k[4 * i] = (one - sm) * a0 + sm * a1;
    k[4 * i + 1] = (one - sm) * b0 - a0 + sm * b1 + a1;
    k[4 * i + 2] = (one - sm) * c0 - b0 + sm * c1 + b1;
    k[4 * i + 3] = c1 - c0;
    for (std::vector<NT>* v : {&g0, &g1, &h0, &h1, &r0, &r1}) std::fill(v->begin(), v->end(), NT(0));
    p0.add_gradient(c.data(), coef, g0.data());
    p1.add_gradient(c.data(), coef, g1.data());
    add_hessian_times(p0, t, bits, h0.data());
    add_hessian_times(p1, t, bits, h1.data());
    add_hessian_times(p0, R, bits, r0.data());
    add_hessian_times(p1, R, bits, r1.data());
    for (std::size_t j = 0; j < n; ++j) {
      const NT A0 = (one - sm) * g0[j] + sm * g1[j];
      const NT A1 = (one - sm) * h0[j] + sm * h1[j] + g1[j] - g0[j];
      const NT A2 = h1[j] - h0[j];
      J[i * n + j] = A0 + sigma * (A1 + sigma * A2) + ((one - S) * r0[j] + S * r1[j]);
    }
  }
  ParametricResult r;
  r.precision_bits = bits;
  for (std::size_t i = 0; i < n; ++i) {
    NT e0(0), e1(0), e2(0), e3(0);
    for (std::size_t l = 0; l < n; ++l) {
      const NT& y = Y[i * n + l];
      e0 += y * k[4 * l];
      e1 += y * k[4 * l + 1];
      e2 += y * k[4 * l + 2];
      e3 += y * k[4 * l + 3];
    }
    NT ki = -(e0 + sigma * (e1 + sigma * (e2 + sigma * e3)));
    for (std::size_t j = 0; j < n; ++j) {
      NT m(i == j ? 1 : 0);
      for (std::size_t l = 0; l < n; ++l) m -= Y[i * n + l] * J[l * n + j];
      ki += m * R[j];
    }
    const double rad = tube.radius[i], klo = Ops<NT>::lo(ki), khi = Ops<NT>::hi(ki);
    r.contraction = std::max(r.contraction, rad > 0 ? std::max(-klo, khi) / rad : INFINITY);
    if (!(klo > -rad && khi < rad) && r.failing_component < 0) r.failing_component = int(i);
    r.image.lo.push_back(klo);
    r.image.hi.push_back(khi);
  }
  r.passed = r.failing_component < 0;
  return r;
}

}  // namespace

Rational line_number_exact(const std::vector<double>& v, const std::vector<signed char>& places, std::size_t i) {
  const int p = places_of(places, i);
  return p < 0 ? rational_from_double(v[i]) : decimal_value(v[i], p);
}

void line_number_bounds(const std::vector<double>& v, const std::vector<signed char>& places, std::size_t i, double& lo,
                        double& hi) {
  const int p = places_of(places, i);
  if (p < 0) {
    lo = hi = v[i];
    return;
  }
  decimal_bounds(v[i], p, lo, hi);
}

std::optional<std::vector<double>> tube_preconditioner(const PathSegment& seg, const Tube& tube) {
  return float_inverse(jacobian_q(seg, tube.centre, tube.s_mid()), seg.size());
}

ParametricResult parametric_krawczyk(const PathSegment& seg, const Tube& tube, const std::vector<double>& Y, int bits) {
  if (tube.size() != seg.size() || tube.tangent.size() != seg.size() || tube.radius.size() != seg.size() ||
      Y.size() != seg.size() * seg.size()) {
    return {};  // sizes that do not match the system prove nothing
  }
  if (bits <= 53) {
    RoundingGuard guard;
    ParametricResult r = parametric_core<Interval>(seg, tube, Y, 53);
    ++krawczyk_stats().double_tests;
    if (r.passed) ++krawczyk_stats().double_passes;
    return r;
  }
  MpfiPrecisionScope scope(bits);
  ParametricResult r = parametric_core<MpfiInterval>(seg, tube, Y, bits);
  ++krawczyk_stats().mpfi_tests;
  if (r.passed) ++krawczyk_stats().mpfi_passes;
  return r;
}

namespace {
// c + [slo, shi] t + [lo, hi] in intervals: outward bounds.
DoubleBox affine(const Tube& tb, double slo, double shi, const std::vector<double>& lo, const std::vector<double>& hi) {
  RoundingGuard guard;
  DoubleBox b;
  const Interval sig = Interval(slo, shi) - Interval(tb.s_mid());
  for (std::size_t i = 0; i < tb.size(); ++i) {
    Interval v = line_number<Interval>(tb.centre, tb.centre_places, i, 53) + sig * line_number<Interval>(tb.tangent, tb.tangent_places, i, 53) +
                 Interval(lo[i], hi[i]);
    b.lo.push_back(v.inf());
    b.hi.push_back(v.sup());
  }
  return b;
}
}  // namespace

DoubleBox tube_hull(const Tube& tb) { return tube_hull(tb, tb.s_lo, tb.s_hi); }

DoubleBox tube_hull(const Tube& tb, double s_a, double s_b) {
  std::vector<double> lo;
  for (double r : tb.radius) lo.push_back(-r);
  return affine(tb, s_a, s_b, lo, tb.radius);
}

DoubleBox enclosure_at(const Tube& tb, const DoubleBox& image, double s) { return affine(tb, s, s, image.lo, image.hi); }

Box tube_at_exact(const Tube& tb, const Rational& s) {
  Box b;
  const Rational sig = s - rational_from_double(tb.s_mid());
  for (std::size_t i = 0; i < tb.size(); ++i) {
    const Rational line = line_number_exact(tb.centre, tb.centre_places, i) + sig * line_number_exact(tb.tangent, tb.tangent_places, i);
    const Rational r = rational_from_double(tb.radius[i]);
    b.lo.push_back(line - r);
    b.hi.push_back(line + r);
  }
  return b;
}

bool inside_tube_at(const DoubleBox& inner, const Tube& tb, double s) {
  // The tube's box at s, [c + (s - s_mid) t - r, c + (s - s_mid) t + r]:
  // its lower bound taken from above and its upper bound from below.
  if (inner.size() != tb.size()) return false;
  RoundingGuard guard;
  const Interval sig = Interval(s) - Interval(tb.s_mid());
  for (std::size_t i = 0; i < tb.size(); ++i) {
    const Interval line = line_number<Interval>(tb.centre, tb.centre_places, i, 53) + sig * line_number<Interval>(tb.tangent, tb.tangent_places, i, 53);
    const Interval lo = line - Interval(tb.radius[i]), hi = line + Interval(tb.radius[i]);
    if (!(inner.lo[i] >= lo.sup() && inner.hi[i] <= hi.inf())) return false;
  }
  return true;
}

bool box_inside_tube_at(const Box& inner, const Tube& tb, double s) {
  if (inner.size() != tb.size()) return false;
  DoubleBox outward;
  for (std::size_t i = 0; i < inner.size(); ++i) {
    outward.lo.push_back(to_interval(inner.lo[i]).inf());
    outward.hi.push_back(to_interval(inner.hi[i]).sup());
  }
  if (inside_tube_at(outward, tb, s)) return true;  // (inner lies in `outward`)
  const Box exact = tube_at_exact(tb, rational_from_double(s));
  for (std::size_t i = 0; i < inner.size(); ++i)
    if (inner.lo[i] < exact.lo[i] || inner.hi[i] > exact.hi[i]) return false;
  return true;
}

// Rounds of the velocity enclosure's fixed-point iteration (the checker
// runs its own, as many or more: a narrower enclosure only decides more).
constexpr int kVelocityRounds = 8;

std::optional<DoubleBox> derivative_enclosure(const PathSegment& seg, const DoubleBox& box, double s_lo, double s_hi,
                                              const std::vector<double>& Yd) {
  const std::size_t n = seg.size();
  if (box.size() != n || Yd.size() != n * n) return std::nullopt;
  RoundingGuard guard;
  std::vector<Interval> X(n), Y(n * n), A(n * n, Interval(0)), b(n);
  for (std::size_t i = 0; i < n; ++i) X[i] = Interval(box.lo[i], box.hi[i]);
  for (std::size_t k = 0; k < n * n; ++k) Y[k] = Interval(Yd[k]);
  const Interval S(s_lo, s_hi), one(1);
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
  std::vector<Interval> V(n, Interval(-beta, beta));
  // Each solution x has x = z + C x (C = I - Y A, z = Y b): with x in V, x
  // lies in (z + C V) n V. The first round bounds each component by the
  // common beta; the next ones use each component's own bound, which is
  // what makes a small component of q'(s) (a contact's slow separation)
  // certainly signed. Gauss-Seidel (a component narrowed is used at once),
  // until no width falls by more than 2^-10 of itself.
  for (int round = 0; round < kVelocityRounds; ++round) {
    bool narrowed = false;
    for (std::size_t i = 0; i < n; ++i) {
      Interval q = z[i];
      for (std::size_t j = 0; j < n; ++j) q += C[i * n + j] * V[j];
      const double lo = std::max(q.inf(), V[i].inf()), hi = std::min(q.sup(), V[i].sup());
      if (!(lo <= hi)) return std::nullopt;  // (no solution in V: not for a true path)
      const double width = V[i].sup() - V[i].inf();
      narrowed = narrowed || hi - lo < width - std::ldexp(width, -10);
      V[i] = Interval(lo, hi);
    }
    if (!narrowed) break;
  }
  DoubleBox out;
  for (const Interval& v : V) {
    out.lo.push_back(v.inf());
    out.hi.push_back(v.sup());
  }
  return out;
}

}  // namespace csgen
